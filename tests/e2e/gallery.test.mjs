// The gallery: one card per figure of the catalogue, drawn when scrolled into view, each case's
// study run once, links that open the case in the simulator, and a print stylesheet.
// Run: make web-test-e2e  (or, after make web-build: cd tests/e2e && node --test gallery.test.mjs)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage } from './lib.mjs';
import { FIGURES } from '../../www/catalogue.js';

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

async function gallery() {
  const page = await openPage(env.context, env.url + 'gallery.html');
  await page.waitForFunction(() => window.wheelrailGallery);
  await page.evaluate(() => window.wheelrailGallery.ready);
  return page;
}

/** Each canvas of a card: its size and how many pixels differ from its background colour. */
const cardInk = (page, id) =>
  page.evaluate((id) => {
    return [...document.querySelector(`[data-figure="${id}"]`).querySelectorAll('canvas')].map((c) => {
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const bg = (d[0] << 16) | (d[1] << 8) | d[2];
      let inked = 0;
      for (let i = 0; i < d.length; i += 4) if (((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]) !== bg) inked++;
      return { panel: c.dataset.panel, w: c.width, h: c.height, inked };
    });
  }, id);

function assertDrawn(panels, id, count) {
  assert.equal(panels.length, count, `${id}: ${count} panels`);
  for (const p of panels) assert.ok(p.w > 100 && p.inked > 0.02 * p.w * p.h, `${id} ${p.panel}: drawn (${p.inked} of ${p.w}x${p.h})`);
}

test('every catalogue figure has a card, listed by case in the contents', async () => {
  const page = await gallery();
  const ids = await page.evaluate(() => [...document.querySelectorAll('[data-figure]')].map((c) => c.dataset.figure));
  assert.deepEqual(ids, FIGURES.map((f) => f.id));
  const listed = await page.evaluate(() => window.wheelrailGallery.figures());
  assert.deepEqual(listed.map((f) => f.id), ids);
  assert.deepEqual(Object.keys(listed[25]).sort(), ['caption', 'id', 'outputs', 'preset', 'zoom']);
  const toc = await page.evaluate(() => [...document.querySelectorAll('#toc a')].map((a) => a.getAttribute('href')));
  assert.deepEqual(toc.sort(), ids.map((id) => `#fig-${id}`).sort());
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('a deterministic, a PDF (with its zoom) and a spectrum card draw; a case’s study serves all its figures', async () => {
  const page = await gallery();
  await page.evaluate(() => window.wheelrailGallery.render('4.2'));
  assertDrawn(await cardInk(page, '4.2'), '4.2', 3);
  assert.match(await page.textContent('[data-figure="4.2"] [data-ours="0"]'), /e-|\d/);
  await page.evaluate(() => window.wheelrailGallery.render('4.21'));
  assertDrawn(await cardInk(page, '4.21'), '4.21', 2); // h_o and its 2.5–3 s zoom
  const [whole, zoom] = await cardInk(page, '4.21');
  assert.notEqual(whole.inked, zoom.inked, 'the zoom is another picture');
  await page.evaluate(() => window.wheelrailGallery.render('4.26'));
  assertDrawn(await cardInk(page, '4.26'), '4.26', 1);
  assert.equal(await page.evaluate(() => window.wheelrailGallery.studiesRun), 1, 'marr ran once for 4.21 and 4.26');
  await page.evaluate(() => window.wheelrailGallery.render('4.28'));
  assertDrawn(await cardInk(page, '4.28'), '4.28', 3); // F_n, its 2.5–3 s zoom and its first 0.05 s
  await page.evaluate(() => window.wheelrailGallery.render('4.76'));
  assertDrawn(await cardInk(page, '4.76'), '4.76', 3);
  assert.match(await page.textContent('[data-figure="4.76"] [data-ours="0"]'), /40/, 'the 40 Hz roughness line');
  await assert.rejects(page.evaluate(() => window.wheelrailGallery.render('4.11')), /4\.11/);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('once the pool is idle a case is refined by the adaptive study, output by output, and its cards state the error', { timeout: 300000 }, async () => {
  const page = await gallery();
  await page.evaluate(() => window.wheelrailGallery.render('4.26')); // marr, μ_total: the paper's picture first
  assertDrawn(await cardInk(page, '4.26'), '4.26', 1);
  assert.equal(await page.evaluate(() => window.wheelrailGallery.refined), 0, 'the paper’s picture does not wait for it');
  const stated = '[data-figure="4.26"] .stated';
  assert.match(await page.textContent(stated), /refining/);
  await page.waitForFunction(() => window.wheelrailGallery.refined === 1, null, { timeout: 120000 });
  await page.waitForFunction((sel) => /stated error/.test(document.querySelector(sel).textContent), stated, { timeout: 10000 });
  const text = await page.textContent(stated);
  const m = text.match(/^Adaptive study: total CoF μ_total: stated error ≤ ([\d.]+) \((\d+) runs\)\.$/);
  assert.ok(m, text);
  assert.ok(Number(m[1]) > 0 && Number(m[1]) <= 0.05, `marr is certified within the target: ${text}`);
  assert.ok(Number(m[2]) > 16 && Number(m[2]) <= 1000, text);
  assertDrawn(await cardInk(page, '4.26'), '4.26', 1);
  // a card of another output of the case: its own output is refined next, in the background
  await page.evaluate(() => window.wheelrailGallery.render('4.21'));
  const hO = '[data-figure="4.21"] .stated';
  assert.match(await page.textContent(hO), /^Adaptive study: relative wheel–rail displacement h_o: (refining…|stated error)/);
  await page.waitForFunction(() => window.wheelrailGallery.refined === 2, null, { timeout: 150000 });
  await page.waitForFunction((sel) => /stated error/.test(document.querySelector(sel).textContent), hO, { timeout: 10000 });
  const h = (await page.textContent(hO)).match(/^Adaptive study: relative wheel–rail displacement h_o: stated error ≤ ([\d.]+) \((\d+) runs\)\.$/);
  assert.ok(h && Number(h[1]) > 0 && Number(h[1]) <= 1 && Number(h[2]) > 16, await page.textContent(hO));
  assertDrawn(await cardInk(page, '4.21'), '4.21', 2);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('a card draws when it scrolls into view', async () => {
  const page = await gallery();
  assert.equal(await page.getAttribute('[data-figure="4.9"]', 'data-drawn'), null);
  await page.locator('[data-figure="4.9"]').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => document.querySelector('[data-figure="4.9"]').dataset.drawn === 'true', null, { timeout: 30000 });
  assertDrawn(await cardInk(page, '4.9'), '4.9', 3);
  await page.close();
});

test('a card’s link opens its case and output in the simulator', async () => {
  const page = await gallery();
  const href = await page.getAttribute('[data-figure="4.53"] a.open', 'href');
  assert.match(href, /^index\.html\?/);
  await page.goto(new URL(href, env.url + 'gallery.html').href);
  // the case's first picture is drawn (its refinement, two inputs, may go on: not this test's)
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun);
  await page.evaluate(() => window.wheelrail.firstRun);
  const st = await page.evaluate(() => window.wheelrail.getState());
  assert.equal(st.preset, 'a+b');
  assert.deepEqual(st.uncertain.map((u) => [u.id, u.delta, u.alpha]), [['a', 0.5, 1], ['b', 0.5, 1]]);
  assert.equal(st.output, 'mu_slip');
  assert.equal(await page.inputValue('#preset'), 'a+b');
  await page.close();
});

test('the print stylesheet hides the controls and keeps each card whole', async () => {
  const page = await gallery();
  const visible = () => page.evaluate(() => ['#draw-all', '.gallery-controls', '[data-figure="4.26"] a.open', '#toc'].map((s) => getComputedStyle(document.querySelector(s)).display !== 'none'));
  assert.deepEqual(await visible(), [true, true, true, true]);
  await page.emulateMedia({ media: 'print' });
  assert.deepEqual(await visible(), [false, false, false, true], 'the contents stay: a handout needs them');
  assert.equal(await page.evaluate(() => getComputedStyle(document.querySelector('[data-figure="4.26"]')).breakInside), 'avoid');
  await page.close();
});
