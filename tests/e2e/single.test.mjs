// The offline single file (make single: dist/wheelrail-offline.html, scripts/single.mjs) opened
// from file:// with the network off, in Chromium (playwright-core: an offline context, and every
// request that is not file:, blob: or data: aborted) and in Firefox (firefox-esr: its network
// sent to a closed port, firefox-lib.mjs): it runs studies with the native CLI's numbers
// (target/web-fixtures, as the served page's suites), shows the model page, moves between its
// pages, and runs a lesson's setup and claims with `wheelrail lesson check`'s values. And dist/'s
// own pages, opened from disk, say at once why they cannot run and name it.
// Run: make web-test-e2e (builds dist and the single file), or after make single web-fixtures:
//   cd tests/e2e && WHEELRAIL_WWW=$PWD/../../dist node --test single.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { spawnSync } from 'node:child_process';
import { pathToFileURL } from 'node:url';
import { start, openPage, here, www } from './lib.mjs';
import * as firefox from './firefox-lib.mjs';
import { buildSingle } from '../../scripts/single.mjs';

const SINGLE = path.join(www, 'wheelrail-offline.html');
const single = pathToFileURL(SINGLE).href;
const FIXTURES = path.resolve(here, '../../target/web-fixtures');
const skip = !fs.existsSync(SINGLE) && `${SINGLE} is missing: run make single (WHEELRAIL_WWW=dist)`;
const ROOT = path.resolve(here, '../..');
// the lessons: the fixture of lessons.test.mjs (cheap claims: three short deterministic runs)
const FIXTURE_FILE = '99-test-peaks.md';
const FIXTURE = path.join(here, 'fixtures/lessons', FIXTURE_FILE);
const hasLessons = fs.existsSync(path.join(www, 'lessons.html'));

function fixture(name) {
  const file = path.join(FIXTURES, name);
  assert.ok(fs.existsSync(file), `${file} is missing: run make web-fixtures`);
  return JSON.parse(fs.readFileSync(file, 'utf8'));
}

// the tolerance of tests/wasm/engine.rs for the Beta(2, 2) preset (the linear algebra's rounding);
// uniform marr is bit for bit (firefox.test.mjs)
const TOL_STATS = 1e-10;
const relTo = (got, want, series) => Math.abs(got - want) / Math.max(...series.map(Math.abs));
const LOCAL = /^(file|blob|data|about):/;

let env;
before(async () => {
  if (skip) return;
  env = await start();
  await env.context.setOffline(true);
  await env.context.route('**', (route) => (LOCAL.test(route.request().url()) ? route.continue() : route.abort()));
});
after(async () => {
  if (env) await env.close();
});

/** A Chromium page of the offline context that records every request that is not local. */
async function offlinePage(url) {
  const page = await openPage(env.context);
  page.offsite = [];
  page.on('request', (r) => LOCAL.test(r.url()) || page.offsite.push(r.url()));
  if (url) await page.goto(url);
  return page;
}

async function loaded(page) {
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000 });
  return page.evaluate(() => window.wheelrail.firstRun);
}

/** The load's own study (the link's: the marr preset, the paper's method) against the CLI's, and
 *  uniform marr's (run by `run`) bit for bit. */
async function assertCliNumbers(s, run) {
  const fx = fixture('pce_marr.json');
  const fu = fixture('pce_marr_uniform.json');
  assert.deepEqual([s.S, s.Q, s.output], [fx.collocation.S, fx.collocation.Q, fx.output]);
  assert.ok(relTo(s.mean_last, fx.mean.at(-1), fx.mean) <= TOL_STATS, `mean at the last sample: ${s.mean_last} vs ${fx.mean.at(-1)}`);
  assert.ok(relTo(s.std_last, fx.std.at(-1), fx.std) <= TOL_STATS, `std at the last sample: ${s.std_last} vs ${fx.std.at(-1)}`);
  const u = await run({ uncertain: ['marr'], alpha: 0, beta: 0, adaptive: false });
  assert.deepEqual([u.S, u.Q, u.cond, u.mean_last, u.std_last], [fu.collocation.S, fu.collocation.Q, fu.collocation.cond, fu.mean.at(-1), fu.std.at(-1)], 'uniform marr: bit for bit');
}

const T = { timeout: 120000, skip };

// Firefox first: its content processes take a while to go after it closes, while Chromium's tests run
test('Firefox: the single file from file://, offline, gives the CLI\'s numbers, shows the model page, runs a lesson; dist/ says why it cannot', T, async () => {
  const fx = await firefox.start();
  try {
    const page = await firefox.openPage(fx);
    const offsite = [];
    page.on('request', (r) => LOCAL.test(r.url()) || offsite.push(r.url()));
    await page.goto(`${single}?preset=marr&adaptive=0`);
    const first = await firefox.loaded(page);
    assert.ok(first && Number.isFinite(first.mean_last), JSON.stringify(first));
    await assertCliNumbers(first, (c) => page.evaluate((c) => window.wheelrail.run(c), c));
    await page.goto(`${single}?page=model#s9`);
    await firefox.waitFor(page, 'the model page', () => document.body.dataset.model === 'shown');
    assert.ok((await page.$$eval('#model math', (m) => m.length)) > 20);
    assert.deepEqual(offsite, [], 'nothing but the file is asked for');
    assert.deepEqual(page.errors, []);
    if (hasLessons) {
      await page.goto((await singleWithFixture()).url);
      await firefox.waitFor(page, 'the lessons', () => !!window.wheelrailLessons);
      assertLesson(await page.evaluate(doLesson));
    }
    // dist/'s simulator from disk: Firefox runs its modules there, but not its fetch: the notice says why
    await page.goto(pathToFileURL(path.join(www, 'index.html')).href);
    await firefox.waitFor(page, 'the file:// notice', () => !!document.getElementById('file-notice'));
    assert.equal(await page.$eval('#file-notice[role=alert] a', (a) => a.href), single);
  } finally {
    await fx.close();
  }
});

test('Chromium: the single file from file://, offline, gives the CLI\'s numbers', T, async () => {
  // a link's study (the paper's method on marr) is the load's own: it must draw from the file alone
  const page = await offlinePage(`${single}?preset=marr&adaptive=0`);
  const first = await loaded(page);
  assert.ok(first && first.Q >= first.S && Number.isFinite(first.mean_last), JSON.stringify(first));
  // the engine it runs is dist/'s wasm, byte for byte (the file holds it gzipped)
  const sha = await page.evaluate(async () => {
    const buf = await (await fetch('pkg/wheelrail_bg.wasm')).arrayBuffer();
    return [...new Uint8Array(await crypto.subtle.digest('SHA-256', buf))].map((b) => b.toString(16).padStart(2, '0')).join('');
  });
  assert.equal(sha, crypto.createHash('sha256').update(fs.readFileSync(path.join(www, 'pkg/wheelrail_bg.wasm'))).digest('hex'));
  await assertCliNumbers(first, (c) => page.evaluate((c) => window.wheelrail.run(c), c));
  // an adaptive study (the fit worker's refinement and fresh runs) reaches the CLI's runs
  const fa = fixture('pce_marr_adaptive.json');
  const a = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: true, set: { t_end: 1 } }));
  assert.deepEqual([a.complete, a.runs], [true, fa.runs], 'the adaptive study: the CLI\'s runs');
  // the preview's worker, started from its blob: as the others
  const r = await page.evaluate(() => window.wheelrail.preview({ set: { train_speed: 30 } }));
  assert.ok(r.steps > 100, JSON.stringify(r));
  assert.equal(new URL(page.url()).protocol, 'file:');
  assert.deepEqual(page.offsite, [], 'nothing but the file (and its blob: and data: URLs) is asked for');
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('Chromium: the model page and the links between the pages work inside the single file', T, async () => {
  const page = await offlinePage(`${single}?page=model#s9`);
  await page.waitForFunction(() => document.body.dataset.model === 'shown', null, { timeout: 30000 });
  assert.ok((await page.locator('#model math').count()) > 20, 'the math is rendered');
  assert.ok(await page.evaluate(() => document.fonts.check('16px Temml')), 'the math font is inlined');
  assert.ok(await page.evaluate(() => document.getElementById('s9').getBoundingClientRect().top < 100), 'the hash scrolled to §9');
  // ← back to the simulator, then its link to the model description: each a page of the file
  await page.click('text=back to the simulator');
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready, null, { timeout: 30000 });
  assert.equal(page.url(), single);
  const links = await page.evaluate(() => ({
    model: document.getElementById('model-link').href,
    s12: document.querySelector('a[href$="#s12"]').href,
  }));
  assert.deepEqual(links, { model: `${single}?page=model`, s12: `${single}?page=model#s12` });
  await page.goto(`${single}?page=gallery`);
  await page.waitForFunction(() => /^Ready/.test(document.getElementById('gallery-status').textContent), null, { timeout: 30000 });
  const open = await page.evaluate(() => document.querySelector('a.open').href);
  assert.ok(open.startsWith(`${single}?`) && !open.includes('page='), `a figure opens in the simulator of the file: ${open}`);
  assert.deepEqual(page.offsite, []);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('dist/\'s pages opened from disk say at once why they cannot run and name the single file', T, async () => {
  const pages = fs.readdirSync(www).filter((f) => f.endsWith('.html') && f !== 'wheelrail-offline.html');
  assert.ok(pages.includes('index.html') && pages.includes('model.html'));
  for (const p of pages) {
    const page = await offlinePage(pathToFileURL(path.join(www, p)).href);
    const notice = page.getByRole('alert').filter({ hasText: 'cannot run from a file' });
    await notice.waitFor({ timeout: 10000 });
    const link = await notice.locator('a').evaluate((a) => a.href);
    assert.equal(link, single, `${p}: the notice links to the single file beside it`);
    await page.close();
  }
});

// The lessons (once dist/ has them): the file's own index lists and opens each; a copy of the file
// built with the cheap fixture lesson of lessons.test.mjs added runs that lesson's setup in its
// embedded simulator (an iframe of the file) and checks its claims in the worker, with the CLI's
// numbers (`wheelrail lesson check`, $WHEELRAIL_CLI).
const TL = { ...T, skip: skip || (!hasLessons && 'dist/ has no lessons.html') };

/** The single file of a copy of dist/ whose lessons end with the fixture lesson (built once). */
let fixtureCopy = null;
function singleWithFixture() {
  fixtureCopy ||= (async () => {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-single-'));
    fs.cpSync(www, dir, { recursive: true });
    fs.copyFileSync(FIXTURE, path.join(dir, 'lessons', FIXTURE_FILE));
    const index = path.join(dir, 'lessons/index.json');
    fs.writeFileSync(index, JSON.stringify([...JSON.parse(fs.readFileSync(index, 'utf8')), FIXTURE_FILE]));
    const { out } = await buildSingle(dir);
    return { dir, url: `${pathToFileURL(out).href}?page=lessons&lesson=test-peaks` };
  })();
  return fixtureCopy;
}
after(async () => {
  if (fixtureCopy) fs.rmSync((await fixtureCopy).dir, { recursive: true, force: true });
});

function cliCheck(file) {
  const cli = process.env.WHEELRAIL_CLI || path.join(ROOT, 'target/debug/wheelrail');
  const r = spawnSync(cli, ['lesson', 'check', '--format', 'json', file], { cwd: ROOT, encoding: 'utf8' });
  assert.ok(r.status === 0 || r.status === 1, `the CLI failed on ${file}: ${r.stderr}`);
  return JSON.parse(r.stdout)[0];
}

/** In the lesson's page (either browser): commits every prediction, runs the first setup in the
 *  embedded simulator and checks the claims; returns what the test compares. */
async function doLesson() {
  const wait = async (ok, what) => {
    for (const t0 = performance.now(); !ok(); await new Promise((r) => setTimeout(r, 50))) {
      if (performance.now() - t0 > 60000) throw new Error(`waited a minute for ${what}`);
    }
  };
  await window.wheelrailLessons.ready;
  for (const form of document.querySelectorAll('form.predict')) {
    const radio = form.querySelector('input[type=radio]');
    if (radio) radio.click();
    else {
      const n = form.querySelector('input[type=number]');
      n.value = '1';
      n.dispatchEvent(new Event('input', { bubbles: true }));
    }
    form.querySelector('button[type=submit]').click();
  }
  await wait(() => !document.getElementById('reveal').hidden, 'the reveal');
  const box = document.querySelector('.setup');
  box.querySelector('button').click();
  await wait(() => [...box.querySelectorAll('.note')].some((n) => /^Done: the simulator below shows/.test(n.textContent)), 'the setup to run');
  const frame = document.querySelector('iframe.simulator-frame');
  return {
    want: box.setup.state,
    got: await frame.contentWindow.wheelrail.getState(),
    status: frame.contentDocument.getElementById('status').textContent,
    claims: (await window.wheelrailLessons.check('test-peaks')).map((c) => [c.id, c.value, c.holds]),
  };
}

function assertLesson(r) {
  for (const [k, v] of Object.entries(r.want.set || {})) assert.equal(r.got.set[k], v, `the embedded simulator's ${k}`);
  assert.match(r.status, /^Done/, 'the embedded simulator ran the setup');
  const cli = cliCheck(FIXTURE);
  assert.deepEqual(r.claims, cli.claims.map((c) => [c.id, c.value, c.holds]), 'the claims: the CLI\'s values, bit for bit');
  assert.ok(r.claims.length > 0 && r.claims.every((c) => c[2]), 'every claim holds');
}

test('Chromium: the lessons inside the single file: each opens; a lesson\'s setup and claims run, with the CLI\'s numbers', TL, async () => {
  const page = await offlinePage(`${single}?page=lessons`);
  await page.waitForFunction(() => window.wheelrailLessons, null, { timeout: 30000 });
  await page.evaluate(() => window.wheelrailLessons.ready);
  const all = await page.evaluate(() => window.wheelrailLessons.lessons());
  const site = fs.readdirSync(path.join(ROOT, 'lessons')).filter((f) => f.endsWith('.md'));
  assert.equal(all.length, site.length, `every lesson of lessons/: ${all.map((l) => l.id)}`);
  for (const l of all) {
    await page.evaluate((id) => window.wheelrailLessons.open(id), l.id);
    assert.equal(await page.locator('#lesson-title').textContent(), l.title);
  }
  // a lesson's link to the model page points into the file
  const model = await page.locator('.model-links a').first().evaluate((a) => a.href);
  assert.match(model, new RegExp(`^${single.replace(/[.?]/g, '\\$&')}\\?page=model#s\\d+$`));
  await page.close();

  const p = await offlinePage((await singleWithFixture()).url);
  await p.waitForFunction(() => window.wheelrailLessons, null, { timeout: 30000 });
  assertLesson(await p.evaluate(doLesson));
  assert.deepEqual(p.offsite, []);
  assert.deepEqual(p.errors, []);
  await p.close();
});
