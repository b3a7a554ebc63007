// A smoke suite of the page in Firefox (Debian's firefox-esr over WebDriver BiDi, puppeteer-core):
// the load's own study, a preset, an adaptive study, a preview and a pointer drag, a gallery card,
// the model page's math and an embed. The engine is bit-identical in every browser, so the numbers
// are the native CLI's (target/web-fixtures, `make web-fixtures`), as in the Chromium suites.
// Run: make web-test-firefox  (or, after make dist web-fixtures:
//   cd tests/e2e && WHEELRAIL_WWW=$PWD/../../dist node --test firefox.test.mjs)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { inkedPixels, CHART_IDS, here } from './lib.mjs';
import { start, openPage, loaded, waitFor, WAIT_MS } from './firefox-lib.mjs';

const FIXTURES = path.resolve(here, '../../target/web-fixtures');
function fixture(name) {
  const file = path.join(FIXTURES, name);
  assert.ok(fs.existsSync(file), `${file} is missing: run make web-fixtures`);
  return JSON.parse(fs.readFileSync(file, 'utf8'));
}

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

/** Each test's page, closed even when the test fails. */
async function withPage(url, body) {
  const page = await openPage(env, url);
  try {
    await body(page);
  } finally {
    await page.close().catch(() => {});
  }
}

async function assertInked(target, ids) {
  for (const id of ids) {
    const px = await inkedPixels(target, id);
    assert.ok(px.w > 50 && px.h > 50, `${id}: canvas has a size (${px.w}x${px.h})`);
    assert.ok(px.inked > 0.01 * px.w * px.h && px.colours > 2, `${id}: drawn (${JSON.stringify(px)})`);
  }
}

function assertClean(page) {
  assert.deepEqual(page.errors, [], 'no console errors in Firefox');
  assert.deepEqual(page.offsite, [], 'no request leaves the site');
}

/** The time-series canvas's pixels as one hash (compared, not stored). */
const pixels = (page) =>
  page.evaluate(() => {
    const c = document.getElementById('time-series');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i++) h = (Math.imul(h, 31) + d[i]) | 0;
    return `${c.width}x${c.height}:${h}`;
  });

const T = { timeout: 3 * WAIT_MS };

test('Firefox: the page loads and its own study draws every chart', T, async () => {
  await withPage(env.url, async (page) => {
    const first = await loaded(page);
    assert.ok(first, 'wheelrail.firstRun resolved to a summary');
    assert.ok(first.S >= 1 && first.Q >= first.S, `S ${first.S}, Q ${first.Q}`);
    assert.ok(Number.isFinite(first.mean_last) && Number.isFinite(first.std_last), JSON.stringify(first));
    await assertInked(page, CHART_IDS);
    assertClean(page);
  });
});

// The paper's Beta(2, 2) marr preset agrees with native to the linear algebra's rounding (the
// tolerance of tests/wasm/engine.rs); with uniform marr the whole pipeline is bit for bit.
const TOL_STATS = 1e-10;
const relTo = (got, want, series) => Math.abs(got - want) / Math.max(...series.map(Math.abs));

test('Firefox: the marr preset gives the native CLI\'s numbers', T, async () => {
  const fx = fixture('pce_marr.json');
  const fu = fixture('pce_marr_uniform.json');
  await withPage(env.url, async (page) => {
    await loaded(page);
    const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
    assert.equal(s.S, fx.collocation.S);
    assert.equal(s.Q, fx.collocation.Q);
    assert.equal(s.output, fx.output);
    assert.ok(relTo(s.mean_last, fx.mean.at(-1), fx.mean) <= TOL_STATS, `mean at the last sample: ${s.mean_last} vs ${fx.mean.at(-1)}`);
    assert.ok(relTo(s.std_last, fx.std.at(-1), fx.std) <= TOL_STATS, `std at the last sample: ${s.std_last} vs ${fx.std.at(-1)}`);
    assert.equal(await page.evaluate(() => document.getElementById('sum-Q').textContent), String(fx.collocation.Q));
    await assertInked(page, CHART_IDS.concat(['loo-plot']));
    const u = await page.evaluate(() => window.wheelrail.run({ uncertain: ['marr'], alpha: 0, beta: 0, adaptive: false }));
    assert.deepEqual([u.S, u.Q], [fu.collocation.S, fu.collocation.Q]);
    assert.equal(u.cond, fu.collocation.cond, 'uniform marr: cond bit for bit');
    assert.equal(u.mean_last, fu.mean.at(-1), 'uniform marr: mean at the last sample bit for bit');
    assert.equal(u.std_last, fu.std.at(-1), 'uniform marr: std at the last sample bit for bit');
    assertClean(page);
  });
});

test('Firefox: an adaptive study reaches the native CLI\'s runs and stated error', T, async () => {
  const fx = fixture('pce_marr_adaptive.json');
  await withPage(env.url, async (page) => {
    await loaded(page);
    const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: true, set: { t_end: 1 } }));
    assert.equal(s.adaptive, true);
    assert.equal(s.complete, true);
    assert.equal(s.runs, fx.runs, 'the same runs as the CLI');
    assert.deepEqual(s.rounds, fx.rounds);
    // the tolerance of adaptive.test.mjs: a stated error counts samples in a band
    const worst = Math.max(...fx.pdf_error);
    assert.ok(Math.abs(s.pdf_error_max - worst) <= 1e-4, `largest stated error ${s.pdf_error_max} vs ${worst}`);
    await assertInked(page, ['pdf-heatmap', 'loo-plot']);
    assertClean(page);
  });
});

test('Firefox: a preview and a pointer drag on a slider redraw the time series', T, async () => {
  await withPage(env.url, async (page) => {
    await loaded(page);
    const study = await pixels(page);
    const r = await page.evaluate(() => window.wheelrail.preview({ set: { train_speed: 30 } }));
    assert.ok(r.elapsed_ms > 0 && r.steps > 100, JSON.stringify(r));
    const at30 = await pixels(page);
    assert.notEqual(at30, study, 'the preview changed the time series');
    assert.equal(await page.$eval('#v-train_speed', (e) => e.value), '30', 'the field follows');
    // a real drag on marr's slider (in view from the start): press on its thumb, move right, release
    const slider = await page.$('#s-marr');
    await slider.scrollIntoView();
    const box = await slider.boundingBox();
    assert.ok(box && box.width > 40 && box.y >= 0 && box.y + box.height <= 1000, `the slider is on screen (${JSON.stringify(box)})`);
    const pos = await page.$eval('#s-marr', (e) => Number(e.value) / Number(e.max));
    const v0 = await page.$eval('#v-marr', (e) => Number(e.value || e.placeholder));
    const y = box.y + box.height / 2;
    const x0 = box.x + 8 + pos * (box.width - 16);
    const x1 = Math.min(box.x + box.width - 2, x0 + 0.3 * box.width);
    await page.mouse.move(x0, y);
    await page.mouse.down();
    for (let i = 1; i <= 8; i++) await page.mouse.move(x0 + ((x1 - x0) * i) / 8, y);
    await page.mouse.up();
    const v = await page.$eval('#v-marr', (e) => Number(e.value));
    assert.ok(v > v0, `the drag moved marr up (${v0} to ${v})`);
    await waitFor(page, `the preview of marr=${v}`, (v) => {
      const s = window.wheelrail.previewShown;
      return !!s && s.idle && s.set.marr === v && s.set.train_speed === 30;
    }, v);
    const dragged = await pixels(page);
    assert.notEqual(dragged, at30, 'the drag redrew the time series');
    // the same values through the API draw the same picture
    await page.evaluate((v) => window.wheelrail.preview({ set: { marr: v } }), v);
    assert.equal(await pixels(page), dragged);
    assertClean(page);
  });
});

test('Firefox: a gallery card draws its panels', T, async () => {
  await withPage(env.url + 'gallery.html', async (page) => {
    await waitFor(page, 'window.wheelrailGallery', () => !!window.wheelrailGallery);
    await page.evaluate(() => window.wheelrailGallery.ready);
    await page.evaluate(() => window.wheelrailGallery.render('4.2'));
    const panels = await page.evaluate(() =>
      [...document.querySelectorAll('[data-figure="4.2"] canvas')].map((c) => {
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        const bg = (d[0] << 16) | (d[1] << 8) | d[2];
        let inked = 0;
        for (let i = 0; i < d.length; i += 4) if (((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]) !== bg) inked++;
        return { panel: c.dataset.panel, w: c.width, h: c.height, inked };
      }),
    );
    assert.equal(panels.length, 3, `figure 4.2: three panels (${JSON.stringify(panels)})`);
    for (const p of panels) assert.ok(p.w > 100 && p.inked > 0.02 * p.w * p.h, `4.2 ${p.panel}: drawn (${p.inked} of ${p.w}x${p.h})`);
    assertClean(page);
  });
});

test('Firefox: the model page renders its math as MathML', T, async () => {
  await withPage(env.url + 'model.html#s12', async (page) => {
    await waitFor(page, 'the model page', () => document.body.dataset.model === 'shown');
    const m = await page.evaluate(() => {
      const all = [...document.querySelectorAll('#model math')];
      const shown = all.filter((e) => e.getBoundingClientRect().width > 0).length;
      const errors = document.querySelectorAll('#model .merror, #model [data-temml-error]').length;
      return { count: all.length, shown, errors, s12: document.getElementById('s12')?.textContent || '' };
    });
    assert.ok(m.count > 20, `the equations are MathML (${m.count} <math>)`);
    assert.equal(m.shown, m.count, 'Firefox lays out every <math>');
    assert.equal(m.errors, 0, 'no TeX errors');
    assert.match(m.s12, /Polynomial chaos/);
    assertClean(page);
  });
});

/** A parent page with the README's snippet around one iframe of the simulator. */
const parent = (src) => `<!doctype html><html lang="en"><head><title>parent</title></head><body style="margin:0">
<iframe id="f" title="embedded chart" src="${src}" style="width:900px;border:0;display:block" height="150"></iframe>
<script>
  window.heights = [];
  addEventListener('message', (e) => {
    if (e.data && e.data.type === 'wheelrail:height') {
      window.heights.push(e.data);
      document.getElementById('f').style.height = e.data.height + 'px';
    }
  });
</script></body></html>`;

test('Firefox: an embedded chart draws and sizes its iframe', T, async () => {
  await withPage(null, async (page) => {
    await page.setContent(parent(`${env.url}?embed=1&chart=pdf-heatmap&preset=marr&u=marr:0.5:1&adaptive=0`));
    const frame = await (await page.waitForSelector('#f')).contentFrame();
    await loaded(frame);
    // the other cards are laid out (and drawn) off screen, hidden: visible means a box and visibility
    const shown = await frame.evaluate(() =>
      Object.fromEntries(
        ['pdf-heatmap', 'time-series', 'controls'].map((id) => {
          const e = document.getElementById(id);
          const r = e.getBoundingClientRect();
          return [id, r.width > 0 && r.height > 0 && r.right > 0 && getComputedStyle(e).visibility === 'visible'];
        }),
      ),
    );
    assert.deepEqual(shown, { 'pdf-heatmap': true, 'time-series': false, controls: false }, 'the one chart alone');
    await assertInked(frame, ['pdf-heatmap']);
    await waitFor(page, 'the height message', () => window.heights.some((h) => h.height > 150));
    const last = await page.evaluate(() => window.heights.at(-1));
    assert.equal(last.chart, 'pdf-heatmap');
    const box = await page.evaluate(() => document.getElementById('f').getBoundingClientRect().height);
    assert.ok(Math.abs(box - last.height) <= 1, `the iframe took the posted height (${box} vs ${last.height})`);
    assertClean(page);
  });
});
