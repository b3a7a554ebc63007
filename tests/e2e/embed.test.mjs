// Embedding: a parent page holds the simulator in an iframe with
// ?embed=1&chart=ID; the frame shows that one chart, draws it, and posts its
// height ({type: 'wheelrail:height', height, chart}) so the parent can size
// the iframe, again whenever the frame's width changes its height.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage, inkedPixels } from './lib.mjs';

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

const STUDY = 'preset=marr&u=marr:0.5:1&samples=1000';

/** A parent page (its own origin: about:blank) with the README's snippet around one iframe. */
function parent(src, width) {
  return `<!doctype html><html lang="en"><head><title>parent</title></head><body style="margin:0">
<iframe id="f" title="embedded chart" src="${src}" style="width:${width}px;border:0;display:block" height="150"></iframe>
<script>
  window.heights = [];
  addEventListener('message', (e) => {
    if (e.data && e.data.type === 'wheelrail:height') {
      window.heights.push(e.data);
      document.getElementById('f').style.height = e.data.height + 'px';
    }
  });
</script></body></html>`;
}

async function frameOf(page) {
  const handle = await page.waitForSelector('#f');
  const frame = await handle.contentFrame();
  await frame.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await frame.evaluate(() => window.wheelrail.ready);
  await frame.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  return frame;
}

test('an iframe with ?embed=1&chart=pdf-heatmap shows that chart and sizes itself to it', async () => {
  const page = await openPage(env.context);
  await page.setViewportSize({ width: 1200, height: 900 });
  await page.setContent(parent(`${env.url}?embed=1&chart=pdf-heatmap&${STUDY}`, 900));
  const frame = await frameOf(page);
  // the one chart, drawn; the others and the controls hidden
  assert.equal(await frame.isVisible('#pdf-heatmap'), true);
  for (const id of ['time-series', 'fft-plot', 'sobol-plot', 'loo-plot', 'controls']) assert.equal(await frame.isVisible(`#${id}`), false, `#${id} hidden`);
  const px = await inkedPixels(frame, 'pdf-heatmap');
  assert.ok(px.inked > 0.05 * px.w * px.h && px.colours > 2, `the heatmap is drawn (${JSON.stringify(px)})`);
  // the run rewrote the frame's URL with its view state, and kept the chart it embeds (a reload shows the same)
  const search = new URLSearchParams(await frame.evaluate(() => location.search));
  assert.equal(search.get('chart'), 'pdf-heatmap', `chart= kept in ${search}`);
  assert.equal(search.get('embed'), '1');
  // the parent was told the height, and the iframe now fits the chart without scrolling
  await page.waitForFunction(() => window.heights.length > 0);
  const fit = async () => {
    const last = await page.evaluate(() => window.heights[window.heights.length - 1]);
    const box = await page.evaluate(() => document.getElementById('f').getBoundingClientRect().height);
    const inner = await frame.evaluate(() => ({ scroll: document.documentElement.scrollHeight, view: window.innerHeight }));
    return { last, box, inner };
  };
  let f = await fit();
  assert.equal(f.last.chart, 'pdf-heatmap');
  assert.ok(f.last.height > 150, `taller than the iframe's initial 150 px (${f.last.height})`);
  assert.ok(Math.abs(f.box - f.last.height) <= 1, `the iframe took the posted height (${f.box} vs ${f.last.height})`);
  assert.ok(f.inner.scroll <= f.inner.view + 1, `no scrolling inside the frame (${f.inner.scroll} > ${f.inner.view})`);
  // a narrower iframe (still above the phone layout's 600 px): the 21:9 chart is less tall, and the frame says so
  const before = f.last.height;
  await page.evaluate(() => (document.getElementById('f').style.width = '700px'));
  await page.waitForFunction((h) => window.heights[window.heights.length - 1].height < h - 50, before, { timeout: 10000 });
  f = await fit();
  assert.ok(Math.abs(f.box - f.last.height) <= 1, `resized again (${f.box} vs ${f.last.height})`);
  assert.ok(f.inner.scroll <= f.inner.view + 1, 'still no scrolling inside the frame');
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('every chart id can be embedded alone', async () => {
  for (const id of ['time-series', 'fft-plot', 'sobol-plot', 'loo-plot']) {
    const page = await openPage(env.context);
    await page.setContent(parent(`${env.url}?embed=1&chart=${id}&${STUDY}`, 700));
    const frame = await frameOf(page);
    const shown = [];
    for (const c of ['pdf-heatmap', 'time-series', 'fft-plot', 'sobol-plot', 'loo-plot']) if (await frame.isVisible(`#${c}`)) shown.push(c);
    assert.deepEqual(shown, [id], `only #${id} is shown`);
    const px = await inkedPixels(frame, id);
    assert.ok(px.inked > 0.01 * px.w * px.h, `#${id} is drawn`);
    await page.waitForFunction((chart) => window.heights.some((h) => h.chart === chart), id);
    await page.close();
  }
});
