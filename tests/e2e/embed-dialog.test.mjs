// The Embed dialog and the charts' SVG downloads (issue 23): each card's SVG
// is drawn in wasm by the code `wheelrail plot` draws with, so it parses, says
// what the chart shows (<title>, <desc>, the axis titles as text) and is the
// CLI's byte for byte for the same view state and size; the dialog opens and
// closes by keyboard, passes axe-core, and the iframe code it copies, pasted
// into a blank page, shows the same study and chart, sized by its own script.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { start, openPage, here } from './lib.mjs';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
// the paper's method alone (the CLI's `plot` draws it), on few samples: seconds on both sides
const VIEW = '?preset=marr&u=marr:0.5:1&samples=1000&adaptive=0';
const CHARTS = { 'pdf-heatmap': 'pdf', 'time-series': 'series', 'fft-plot': 'fft', 'sobol-plot': 'sobol', 'loo-plot': 'loo' };

let env;
let page;
before(async () => {
  env = await start();
  page = await openPage(env.context, env.url + VIEW);
  await waitDone(page);
});
after(async () => {
  if (env) await env.close();
});

async function waitDone(p, timeout = 60000) {
  await p.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await p.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout });
}

/** `wheelrail plot` of the view state `state` (a study file, as the CLI reads it). */
function cliSvg(state, chart, { width, height }) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-embed-dialog-'));
  const config = path.join(dir, 'state.json');
  const out = path.join(dir, `${chart}.svg`);
  fs.writeFileSync(config, JSON.stringify(state));
  const argv = ['plot', '--config', config, '--chart', chart, '--width', String(width), '--height', String(height), '--quiet', '--out', out];
  const cli = process.env.WHEELRAIL_CLI;
  const root = path.resolve(here, '../..');
  const r = cli
    ? spawnSync(cli, argv, { cwd: root, encoding: 'utf8' })
    : spawnSync('cargo', ['run', '--release', '--quiet', '--', ...argv], { cwd: root, encoding: 'utf8' });
  assert.equal(r.status, 0, `the CLI failed: ${r.stderr}`);
  const svg = fs.readFileSync(out, 'utf8');
  fs.rmSync(dir, { recursive: true, force: true });
  return svg;
}

/** The SVG parsed by the browser's XML parser: its error, title, desc and texts. */
function parseSvg(p, svg) {
  return p.evaluate((text) => {
    const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
    const error = doc.querySelector('parsererror');
    const root = doc.documentElement;
    const child = (name) => [...root.children].find((c) => c.localName === name)?.textContent ?? null;
    return {
      error: error ? error.textContent : null,
      root: root.localName,
      size: [root.getAttribute('width'), root.getAttribute('height')].map(Number),
      title: child('title'),
      desc: child('desc'),
      texts: [...doc.querySelectorAll('text')].map((t) => t.textContent.trim()),
    };
  }, svg);
}

/** The text alternative the page writes for chart `id` (the paragraph its aria-describedby names). */
function textAlternative(p, id) {
  return p.evaluate((id) => document.getElementById(document.getElementById(id).getAttribute('aria-describedby')).textContent, id);
}

test('each card downloads its chart as SVG: parsed, described, and the same as `wheelrail plot`', { timeout: 60000 }, async () => {
  const state = await page.evaluate(() => window.wheelrail.getState());
  for (const [id, chart] of Object.entries(CHARTS)) {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click(`[data-download=svg][data-chart=${id}]`)]);
    assert.match(dl.suggestedFilename(), new RegExp(`-${id}\\.svg$`));
    const svg = fs.readFileSync(await dl.path(), 'utf8');
    const got = await parseSvg(page, svg);
    assert.equal(got.error, null, `${id}: the SVG parses`);
    assert.equal(got.root, 'svg');
    const box = await page.evaluate((id) => [document.getElementById(id).clientWidth, document.getElementById(id).clientHeight], id);
    assert.deepEqual(got.size, box, `${id}: the SVG has the chart's size on screen`);
    assert.equal(got.desc, await textAlternative(page, id), `${id}: <desc> is the page's text alternative`);
    assert.ok(got.title && got.title.length > 3, `${id}: a <title> (${got.title})`);
    assert.ok(got.texts.some((t) => t.startsWith('time') || t.startsWith('frequency')), `${id}: the x axis title as text: ${got.texts}`);
    const cli = cliSvg(state, chart, { width: box[0], height: box[1] });
    assert.ok(svg === cli, `${id}: the page's SVG is \`wheelrail plot --chart ${chart}\`'s (${svg.length} vs ${cli.length} bytes)`);
  }
  assert.deepEqual(page.errors, []);
});

test('Charts (PNG) redraws each chart at twice the CSS size for print (on a 1× screen)', async () => {
  const downloads = [];
  const seen = new Promise((resolve) => page.on('download', function on(d) {
    downloads.push(d);
    if (downloads.length === 5) resolve(page.off('download', on));
  }));
  await page.click('[data-download=png]');
  await seen;
  for (const d of downloads) {
    const id = d.suggestedFilename().match(/-([a-z]+-[a-z]+)\.png$/)[1];
    const png = fs.readFileSync(await d.path());
    // the IHDR chunk: width and height, big-endian, at bytes 16 and 20
    const size = [png.readUInt32BE(16), png.readUInt32BE(20)];
    const box = await page.evaluate((id) => [document.getElementById(id).clientWidth, document.getElementById(id).clientHeight], id);
    assert.deepEqual(size, box.map((v) => 2 * v), `${id}: 2 px per CSS px`);
  }
});

/** The serious and critical violations axe-core finds in the page as it is now. */
async function violations(p) {
  await p.addScriptTag({ path: AXE });
  const all = await p.evaluate(async () => {
    const r = await window.axe.run(document, { runOnly: { type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'] }, resultTypes: ['violations'] });
    return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, first: v.nodes.slice(0, 3).map((n) => n.target.join(' ')) }));
  });
  return all.filter((v) => v.impact === 'serious' || v.impact === 'critical');
}

test('the Embed dialog opens and closes by keyboard, focus back on its button, with no serious axe-core violation', async () => {
  await page.focus('#embed-open');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.getElementById('embed-dialog').open);
  assert.equal(await page.evaluate(() => document.getElementById('embed-dialog').contains(document.activeElement)), true, 'focus moves into the dialog');
  // the options drive the code: one chart, a dark theme, a width in pixels
  await page.selectOption('#embed-chart', 'fft-plot');
  await page.selectOption('#embed-theme', 'dark');
  await page.fill('#embed-width', '640');
  const code = await page.inputValue('#embed-iframe-code');
  assert.match(code, /chart=fft-plot&theme=dark&embed=1" title="[^"]+: Spectrum" width="640" height="420"/);
  assert.match(await page.inputValue('#embed-loader-code'), /^<div data-wheelrail="preset=marr&u=marr:0\.5:1&[^"]*&chart=fft-plot&theme=dark&width=640px"><\/div>\n<script type="module" src="http:[^"]+\/embed-loader\.js"><\/script>$/);
  // a width that is none says so by its field, and the codes wait for a good one
  await page.fill('#embed-width', 'wide');
  assert.equal(await page.getAttribute('#embed-width', 'aria-invalid'), 'true');
  assert.match(await page.textContent('#embed-width-error'), /Width: “wide” is not a width/);
  await page.fill('#embed-width', '100%');
  const v = await violations(page);
  assert.deepEqual(v, [], v.map((x) => `${x.impact} ${x.id}: ${x.help} (${x.first})`).join('\n'));
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => !document.getElementById('embed-dialog').open);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'embed-open', 'focus returns to the Embed button');
  // Esc in the dialog during a run closes the dialog alone: the page's Esc (cancel the run) is not
  // reached. A run of 400 points (and the nominal one) lasts seconds; it is cancelled after, and the view restored.
  const view = await page.evaluate(() => window.wheelrail.getState());
  const long = page.evaluate(() => window.wheelrail.run({ preset: 'marr', samples: 1000, adaptive: false, points: 400 }).catch(() => null));
  await page.waitForFunction(() => / of 401 simulations/.test(document.getElementById('status').textContent));
  await page.focus('#embed-open');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.getElementById('embed-dialog').open);
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => !document.getElementById('embed-dialog').open);
  await page.waitForTimeout(300);
  assert.match(await page.textContent('#status'), /^\d+ of 401 simulations/, 'the run goes on');
  await page.evaluate(() => window.wheelrail.cancel());
  await long;
  await page.evaluate((s) => window.wheelrail.setState(s), view);
  await waitDone(page);
});

test('the copied iframe code, pasted into a blank page, shows the same study and chart, its theme and controls, and sizes itself', { timeout: 60000 }, async () => {
  await page.click('#embed-open');
  await page.selectOption('#embed-chart', 'pdf-heatmap');
  await page.selectOption('#embed-theme', 'dark');
  await page.check('#embed-controls');
  // the clipboard as the page writes it (headless Chromium's own needs a permission prompt)
  await page.evaluate(() => (navigator.clipboard.writeText = async (text) => void (window.copied = text)));
  await page.click('#embed-copy-iframe');
  const code = await page.evaluate(() => window.copied);
  assert.match(await page.textContent('#embed-status'), /Iframe code copied/);
  await page.keyboard.press('Escape');
  const host = await openPage(env.context);
  await host.setContent(`<!doctype html><html lang="en"><head><title>host</title></head><body style="margin:0">${code}</body></html>`);
  const frame = await (await host.waitForSelector('iframe')).contentFrame();
  await waitDone(frame);
  const want = await page.evaluate(() => window.wheelrail.getState());
  const got = await frame.evaluate(() => window.wheelrail.getState());
  assert.deepEqual({ ...got, embed: false }, want, 'the same view state');
  assert.equal(got.embed, true);
  assert.equal(await textAlternative(frame, 'pdf-heatmap'), await textAlternative(page, 'pdf-heatmap'), 'the same chart, by its text alternative');
  assert.equal(await frame.isVisible('#pdf-heatmap'), true);
  assert.equal(await frame.isVisible('#time-series'), false, 'that chart alone');
  assert.equal(await frame.evaluate(() => document.documentElement.dataset.theme), 'dark');
  assert.equal(await frame.isVisible('#controls'), true, 'controls=1 shows the settings');
  // the frame's parameters stay in the URL the run rewrote (a reload shows the same frame)
  const search = new URLSearchParams(await frame.evaluate(() => location.search));
  assert.deepEqual(['chart', 'theme', 'controls'].map((k) => search.get(k)), ['pdf-heatmap', 'dark', '1']);
  // its script took the frame's posted height (the iframe's 420 px fitted to the chart)
  await host.waitForFunction(() => document.querySelector('iframe').style.height !== '');
  const fit = await frame.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
  assert.equal(await host.evaluate(() => document.querySelector('iframe').style.height), `${fit}px`);
  // a height message from another frame is ignored
  await host.evaluate(() => {
    const other = document.createElement('iframe');
    other.srcdoc = "<script>parent.postMessage({ type: 'wheelrail:height', height: 5 }, '*')<\/script>";
    document.body.append(other);
    return new Promise((r) => (other.onload = r));
  });
  assert.equal(await host.evaluate(() => document.querySelector('iframe').style.height), `${fit}px`, 'a spoofed height is ignored');
  assert.deepEqual(host.errors, []);
  assert.deepEqual(page.errors, []);
  await host.close();
});
