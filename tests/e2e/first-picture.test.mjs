// The first picture computed at build time (scripts/first-picture.mjs, www/first-picture.js): the
// file is this engine's result, bit for bit (recomputed here in node from the served wasm); on a
// visit with the default view the page draws it, then checks it against the study it computes
// and says so; a tampered file is found out and the computed picture drawn; any other view, an
// embed, or a file of another view's study does not use it.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { start, openPage, www } from './lib.mjs';
import { FIRST_PICTURE, decode, encode, defaultFirstConfig, loadEngine, heatmapOf } from '../../scripts/first-picture.mjs';

const file = path.join(www, FIRST_PICTURE);
let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

test("the build-time picture is this engine's heatmap of the default view, bit for bit", async () => {
  assert.ok(fs.existsSync(file), `${FIRST_PICTURE} is in the site (make web-build writes it)`);
  const { header, data } = decode(fs.readFileSync(file));
  const wasm = fs.readFileSync(path.join(www, 'pkg', 'wheelrail_bg.wasm'));
  assert.equal(header.wasm_sha256, crypto.createHash('sha256').update(wasm).digest('hex'), 'computed by the wasm the site serves');
  const config = await defaultFirstConfig(www);
  assert.deepEqual(header.config, config, "the study of a visit without view state (boot.js's)");
  const { glue } = await loadEngine(www);
  const again = heatmapOf(glue, config);
  assert.equal(header.meta, again.meta);
  assert.equal(data.length, again.data.length);
  assert.ok(Buffer.from(data.buffer).equals(Buffer.from(again.data.buffer, again.data.byteOffset, again.data.byteLength)), 'the same bits');
  // and the page's reader takes it: a heatmap of every time's PDF
  const charts = glue.Charts.fromHeatmap(header.meta, data);
  assert.match(charts.describe(NaN)['pdf-heatmap'], /^Probability of each value of μ_total at each time over 0–4 s, 10 bins/);
  charts.free();
});

/** Opens `query` (the build-time file answered by `serveFile`, if given); resolves once the load's
 *  first picture and its study are in, with what the page says of them and the heatmap's pixels. */
async function visit(query, { serveFile = null } = {}) {
  const page = await openPage(env.context);
  const warnings = [];
  page.on('console', (m) => m.type() === 'warning' && warnings.push(m.text()));
  const fetched = [];
  page.on('request', (r) => r.url().includes(FIRST_PICTURE) && fetched.push(r.url()));
  if (serveFile) await page.route(`**/${FIRST_PICTURE}`, (route) => route.fulfill({ status: 200, contentType: 'application/octet-stream', body: serveFile }));
  await page.goto(env.url + query);
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun && window.wheelrail.firstPicture, null, { timeout: 60000 });
  const got = await page.evaluate(async () => {
    const picture = await window.wheelrail.firstPicture;
    const run = await window.wheelrail.firstRun;
    return {
      picture,
      run: { first_picture: run.first_picture, picture: run.picture },
      end: performance.getEntriesByName('wheelrail-first-run-end')[0].startTime,
      note: document.getElementById('heatmap-note').textContent,
      pixels: document.getElementById('pdf-heatmap').toDataURL(),
    };
  });
  await page.close();
  return { ...got, warnings, fetched, errors: page.errors };
}

// the default view's heatmap drawn from the engine alone (the file answered 404): what the page computes
let computed;
async function computedPixels() {
  if (!computed) {
    const page = await openPage(env.context);
    await page.route(`**/${FIRST_PICTURE}`, (route) => route.fulfill({ status: 404, body: 'not found' }));
    await page.goto(env.url);
    await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000 });
    computed = await page.evaluate(async () => {
      const run = await window.wheelrail.firstRun;
      return { first_picture: run.first_picture, pixels: document.getElementById('pdf-heatmap').toDataURL() };
    });
    await page.close();
    assert.equal(computed.first_picture, 'engine', 'without the file the engine draws the first picture');
  }
  return computed.pixels;
}

test('a first visit draws the build-time picture, then finds it equal to the computed study', async () => {
  for (const query of ['', '?preset=marr&u=marr:0.5:1']) {
    const v = await visit(query);
    assert.equal(v.picture.source, 'build', `${query || 'no query'}: the first heatmap is the build-time one`);
    assert.ok(v.picture.ms <= v.end, 'drawn before the computed study');
    assert.equal(v.run.first_picture, 'build, verified');
    assert.equal(v.run.picture, 'paper');
    assert.match(v.note, /computed at build time is this one, bit for bit/);
    assert.deepEqual(v.warnings.filter((w) => /first picture/.test(w)), []);
    assert.deepEqual(v.errors, []);
    assert.equal(v.pixels, await computedPixels(), 'the heatmap on screen is the computed one, pixel for pixel');
  }
});

/** The site's file with its density rows changed by `change(rows)` (each row a view of its bins). */
function tampered(change) {
  const { header, data } = decode(fs.readFileSync(file));
  // the layout of Charts.heatmapData(): t, the deterministic run, the edges, then the rows, each
  // a vector (its length, then its values)
  const n = data[0];
  let at = 2 * (1 + n);
  at += 1 + data[at] + 1;
  const rows = [];
  for (let k = 0; k < n; k++, at += 1 + data[at]) rows.push(data.subarray(at + 1, at + 1 + data[at]));
  change(rows);
  return encode({ ...header, data });
}

test('a tampered build-time picture is found out and the computed one drawn', async () => {
  // one bit of one density: not visible, but not the engine's
  const v = await visit('', { serveFile: tampered((rows) => (rows[100][rows[100].findIndex((p) => p > 0)] *= 1 + Number.EPSILON)) });
  assert.equal(v.picture.source, 'build');
  assert.equal(v.run.first_picture, 'build, mismatch: redrawn from the engine');
  assert.ok(v.warnings.some((w) => /first picture computed at build time differs/.test(w)), `a console warning: ${v.warnings}`);
  assert.match(v.note, /differed from this one: redrawn/);
  // a visible change: every density of the last half of the times zero; the computed one replaces it
  const w = await visit('', { serveFile: tampered((rows) => rows.slice(rows.length / 2).forEach((r) => r.fill(0))) });
  assert.equal(w.run.first_picture, 'build, mismatch: redrawn from the engine');
  assert.equal(w.pixels, await computedPixels());
});

test('another view, an embed, or a file of another study does not use the build-time picture', async () => {
  const other = await visit('?preset=marr&seed=2');
  assert.equal(other.picture.source, 'engine');
  assert.equal(other.run.first_picture, 'engine');
  assert.doesNotMatch(other.note, /build time/);
  const embed = await visit('?embed=1&chart=pdf-heatmap');
  assert.equal(embed.picture.source, 'engine');
  assert.deepEqual(embed.fetched, [], 'an embed does not fetch it');
  // a file written for another default view (its study's seed): not drawn
  const { header, data } = decode(fs.readFileSync(file));
  const v = await visit('', { serveFile: encode({ ...header, config: { ...header.config, seed: 2 }, data }) });
  assert.equal(v.picture.source, 'engine');
  assert.equal(v.run.first_picture, 'engine');
});
