// embed-loader.js on a host page of another origin (a second server): the recipe page of
// docs/embedding.md (tests/e2e/embedding/host.html) with a broken embed added, its later section
// pushed below the fold. The visible embeds size themselves to their content; the off-screen ones
// have no frame (so no worker) until scrolled to; an embed scrolled away while computing stops;
// at most the loader's budget of embeds compute at once (each frame's pool counts its computing
// workers: wheelrail.poolWorkers); a broken value, or a link the page refuses, shows its error
// alone; a height message from any other frame is ignored.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { start, openPage, inkedPixels, here } from './lib.mjs';
import { serve } from '../../scripts/serve.mjs';

let env, host, dir, page;
const samples = []; // [{at, computing: [per frame]}]
let sampling = true;

/** The host page: the recipe, its loader from the page's server, a broken embed after the first
 *  two, the later section far below the fold. The host claims two cores: a budget of one. */
function hostPage(pageUrl) {
  return fs
    .readFileSync(path.join(here, 'embedding', 'host.html'), 'utf8')
    .replace('https://HOST/PATH/', pageUrl)
    .replace('</head>', '<style>#more { margin-top: 6000px }</style>\n</head>')
    .replace('<section id="more">', '<div id="broken" data-wheelrail="preset=marr&chart=bogus"></div>\n<section id="more">');
}

const status = () => page.evaluate(() => JSON.parse(JSON.stringify(window.wheelrailEmbeds)));
const pageFrames = () => page.frames().filter((f) => f.url().startsWith(env.url) && f.url().includes('embed=1'));
// the embeds in the order the loader found them (status().embeds), by a piece of their value
const VALUES = ['chart=pdf-heatmap', 'chart=time-series', 'chart=bogus', 'chart=sobol-plot', 'chart=fft-plot'];
const frameOf = async (k) => (await page.$(`[data-wheelrail*="samples=1000&${VALUES[k]}"], [data-wheelrail$="&${VALUES[k]}"], [data-wheelrail*="&${VALUES[k]}&"]`).then((d) => d.$('iframe'))).contentFrame();
const waitState = (k, state, timeout = 40000) => page.waitForFunction(([k, s]) => window.wheelrailEmbeds.embeds[k]?.state === s, [k, state], { timeout, polling: 50 });

async function sample() {
  while (sampling) {
    const computing = await Promise.all(pageFrames().map((f) => f.evaluate(() => (window.wheelrail && window.wheelrail.poolWorkers ? window.wheelrail.poolWorkers.computing : 0)).catch(() => 0)));
    samples.push({ at: Date.now(), computing });
    await new Promise((r) => setTimeout(r, 40));
  }
}

before(async () => {
  env = await start({ viewport: { width: 1000, height: 900 } });
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-host-'));
  fs.writeFileSync(path.join(dir, 'index.html'), hostPage(env.url));
  fs.writeFileSync(path.join(dir, 'favicon.ico'), '');
  host = await serve({ root: dir, port: 0 });
  assert.notEqual(new URL(host.url).origin, new URL(env.url).origin);
  page = await openPage(env.context);
  await page.addInitScript(() => Object.defineProperty(Navigator.prototype, 'hardwareConcurrency', { get: () => 2 }));
  await page.goto(host.url);
  sample();
});
after(async () => {
  sampling = false;
  if (env) await env.close();
  if (host) await host.close();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

test('the visible embeds draw and size themselves; the broken one shows its error; the off-screen ones have no frame', async () => {
  await waitState(0, 'drawn');
  await waitState(1, 'drawn');
  const s = await status();
  assert.equal(s.budget, 1);
  assert.equal(s.embeds[2].state, 'error');
  assert.match(await page.textContent('#broken'), /chart: 'bogus' is none of pdf-heatmap/);
  for (const k of [0, 1]) {
    const frame = await frameOf(k);
    const chart = ['pdf-heatmap', 'time-series'][k];
    const px = await inkedPixels(frame, chart);
    assert.ok(px.inked > 0.01 * px.w * px.h, `embed ${k} drew #${chart} (${JSON.stringify(px)})`);
    const box = await (await frame.frameElement()).evaluate((f) => f.getBoundingClientRect().height);
    const inner = await frame.evaluate(() => Math.ceil(document.documentElement.getBoundingClientRect().height));
    assert.ok(s.embeds[k].height > 200, `embed ${k} told its height (${s.embeds[k].height})`);
    assert.ok(Math.abs(box - inner) <= 1, `embed ${k}'s iframe fits its content (${box} vs ${inner})`);
    assert.equal(await frame.evaluate(() => window.wheelrail.poolWorkers.size), 1, 'one simulation worker each');
  }
  assert.equal(await (await (await frameOf(1)).frameElement()).getAttribute('title'), 'Friction coefficient of the nominal run');
  // the nominal run alone, and its text alternative says so
  assert.match(await (await frameOf(1)).getAttribute('#time-series', 'aria-label'), /^The nominal run's mu_total over 0–\S+ s .*, from \S+ to \S+$/);
  // below the fold: no iframe, so no page and no worker
  assert.equal(s.embeds[3].state, 'waiting');
  assert.equal(s.embeds[4].state, 'waiting');
  assert.equal(pageFrames().length, 2);
});

test('a link the page refuses shows the page\'s error in that element alone', async () => {
  await page.evaluate(() => {
    const d = document.createElement('div');
    d.id = 'refused';
    d.dataset.wheelrail = 'preset=nosuch&chart=pdf-heatmap';
    document.querySelector('h1').after(d);
  });
  await page.waitForFunction(() => /preset: 'nosuch' is not one of the paper's cases/.test(document.getElementById('refused').textContent), null, { timeout: 30000 });
  const s = await status();
  assert.equal(s.embeds[0].state, 'drawn');
  assert.equal(s.embeds[1].state, 'drawn');
});

test('a height message from another frame is ignored', async () => {
  const before = (await status()).embeds[0].height;
  await page.evaluate(() => {
    window.__seen = 0;
    addEventListener('message', (e) => e.data && e.data.height === 9999 && (window.__seen += 1));
    const spoof = document.createElement('iframe');
    spoof.srcdoc = "<script>parent.postMessage({type: 'wheelrail:height', height: 9999, chart: 'pdf-heatmap'}, '*')</script>";
    document.body.append(spoof);
  });
  // and one from the page's own origin (any of its files in a frame) that is no embed
  const handle = await page.evaluateHandle((src) => {
    const other = document.createElement('iframe');
    const loaded = new Promise((r) => (other.onload = r));
    other.src = src;
    document.body.append(other);
    return loaded.then(() => other);
  }, `${env.url}style.css`);
  const other = await handle.contentFrame();
  await other.evaluate(() => parent.postMessage({ type: 'wheelrail:height', height: 9999, chart: 'pdf-heatmap' }, '*'));
  await page.waitForFunction(() => window.__seen === 2);
  const heights = await page.evaluate(() => [...document.querySelectorAll('[data-wheelrail] iframe')].map((f) => f.getBoundingClientRect().height));
  assert.ok(heights.every((h) => h < 9999), `no iframe took the spoofed height (${heights})`);
  assert.equal((await status()).embeds[0].height, before);
});

test('scrolled to, an embed starts; scrolled away while computing, it stops; back, it draws', async () => {
  const sobol = 3;
  await page.evaluate(() => document.querySelectorAll('#more [data-wheelrail]')[0].scrollIntoView());
  await waitState(sobol, 'computing');
  const frame = await frameOf(sobol);
  await frame.waitForFunction(() => window.wheelrail && window.wheelrail.poolWorkers && window.wheelrail.poolWorkers.computing > 0, null, { timeout: 30000, polling: 20 });
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.waitForFunction((k) => window.wheelrailEmbeds.embeds[k].state === 'ready' && !window.wheelrailEmbeds.embeds[k].near, sobol, { timeout: 20000 });
  assert.equal(await frame.evaluate(() => window.wheelrail.poolWorkers.computing), 0, 'its workers stopped');
  assert.match(await frame.textContent('#status'), /Cancelled/);
  await page.evaluate(() => document.querySelectorAll('#more [data-wheelrail]')[1].scrollIntoView({ block: 'end' }));
  await waitState(sobol, 'drawn', 50000);
  await waitState(4, 'drawn');
  const px = await inkedPixels(frame, 'sobol-plot');
  assert.ok(px.inked > 0.01 * px.w * px.h, `the Sobol chart is drawn (${JSON.stringify(px)})`);
});

test('at most the budget of embeds computed at once, and no page errors', async () => {
  sampling = false;
  const most = Math.max(...samples.map((s) => s.computing.filter((n) => n > 0).length));
  const workers = Math.max(...samples.map((s) => s.computing.reduce((a, b) => a + b, 0)));
  assert.ok(samples.length > 20, `sampled (${samples.length})`);
  assert.ok(most >= 1, 'something was computing while sampled');
  assert.ok(most <= 1 && workers <= 1, `at most one embed (${most}) and one worker (${workers}) computing at once`);
  const errors = page.errors.filter((e) => !/nosuch|bogus/.test(e));
  assert.deepEqual(errors, []);
});
