// The live preview: sliders beside the parameter fields rerun the deterministic model in a worker
// and redraw the time series (chosen output and μ_total); wheelrail.preview({set}).
// Run: make web-test-e2e  (or, after make web-build: cd tests/e2e && node --test preview.test.mjs)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, openPage } from './lib.mjs';

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

async function loaded(page) {
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await page.evaluate(() => window.wheelrail.ready);
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
}

/** The time-series canvas's pixels as one string (compared, not stored). */
const pixels = (page) =>
  page.evaluate(() => {
    const c = document.getElementById('time-series');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i++) h = (Math.imul(h, 31) + d[i]) | 0;
    return `${c.width}x${c.height}:${h}`;
  });

/** How many pixels of the time series have exactly this colour. */
const colourCount = (page, [r, g, b]) =>
  page.evaluate(
    ([r, g, b]) => {
      const c = document.getElementById('time-series');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] === r && d[i + 1] === g && d[i + 2] === b) n++;
      return n;
    },
    [r, g, b],
  );
const GREY = [0x9a, 0x9a, 0x9a]; // src/charts/series.rs REFERENCE

test('every parameter has a slider beside its number field; preview redraws the time series and marks the study stale', async () => {
  // the paper's method alone (adaptive=0): the rerun from the notice need not refine
  const page = await openPage(env.context, env.url + '?adaptive=0');
  await loaded(page);
  const missing = await page.evaluate(() => {
    const ids = [...document.querySelectorAll('.uparam')].map((r) => r.dataset.param);
    const noSlider = ids.filter((id) => !document.getElementById(`s-${id}`) || !document.getElementById(`v-${id}`));
    return { count: ids.length, noSlider };
  });
  // the four quantities that are results of the contact model have no value of their own
  assert.deepEqual(missing.noSlider.sort(), ['a', 'a_over_b', 'b', 'lateral']);
  assert.ok(missing.count > 40, `${missing.count} rows`);
  assert.equal(await page.locator('#stale').isHidden(), true, 'the study is fresh after its run');
  const before = await pixels(page);
  const r = await page.evaluate(() => window.wheelrail.preview({ set: { train_speed: 30 } }));
  assert.ok(r.elapsed_ms > 0 && r.steps > 100, JSON.stringify(r));
  assert.notEqual(await pixels(page), before, 'the time series changed');
  assert.equal(await page.inputValue('#v-train_speed'), '30', 'the field follows');
  const st = await page.evaluate(() => window.wheelrail.getState());
  assert.deepEqual(st.set, { train_speed: 30 });
  assert.match(page.url(), /set=train_speed:30/);
  assert.equal(await page.locator('#stale').isVisible(), true, 'the study on screen is now stale');
  // Run from the notice: the study reruns with the value, and is fresh again
  await page.click('#stale-run');
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent) && document.getElementById('stale').hidden, null, { timeout: 60000 });
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('preview refuses a bad value by naming the id, and keeps working', async () => {
  const page = await openPage(env.context, env.url);
  await loaded(page);
  const err = (set) => page.evaluate((set) => window.wheelrail.preview({ set }).then(() => 'resolved', (e) => e.message), set);
  assert.match(await err({ marr: -1 }), /^marr: /);
  assert.equal(await page.inputValue('#v-marr'), '', 'the refused value was not written into the field');
  assert.match(await err({ no_such_thing: 1 }), /^no_such_thing: /);
  assert.match(await err({ train_speed: 'fast' }), /^train_speed: /);
  // typed into the field: the field is marked
  await page.fill('#v-sleeper_distance', '-5');
  await page.dispatchEvent('#v-sleeper_distance', 'change');
  await page.waitForFunction(() => document.getElementById('v-sleeper_distance').getAttribute('aria-invalid') === 'true');
  assert.match(await page.textContent('#error'), /^sleeper_distance: /);
  await page.fill('#v-sleeper_distance', '');
  const r = await page.evaluate(() => window.wheelrail.preview({ set: { marr: 4e-5 } }));
  assert.ok(r.steps > 0);
  assert.equal(await page.locator('#error').isHidden(), true, 'a good preview clears the error');
  await page.close();
});

test('after a fast scripted drag the last value is what is drawn: stale runs are dropped, not queued', async () => {
  const page = await openPage(env.context, env.url);
  await loaded(page);
  const drawsBefore = await page.evaluate(() => window.wheelrail.previewDraws);
  // 41 slider positions in one task: the first run starts, each later one replaces the waiting one
  const last = await page.evaluate(() => {
    const s = document.getElementById('s-train_speed');
    for (let pos = 0; pos <= 200; pos += 5) {
      s.value = String(pos);
      s.dispatchEvent(new Event('input', { bubbles: true }));
    }
    return Number(document.getElementById('v-train_speed').value);
  });
  await page.waitForFunction((v) => {
    const s = window.wheelrail.previewShown;
    return s && s.idle && s.set.train_speed === v;
  }, last);
  const draws = (await page.evaluate(() => window.wheelrail.previewDraws)) - drawsBefore;
  assert.equal(draws, 2, 'the first position and the last were run; the 39 between were dropped');
  const dragged = await pixels(page);
  // the same value previewed on its own draws the same picture
  await page.evaluate((v) => window.wheelrail.preview({ set: { train_speed: v } }), last);
  assert.equal(await pixels(page), dragged);
  // a value in the middle draws another picture
  await page.evaluate(() => window.wheelrail.preview({ set: { train_speed: 10 } }));
  assert.notEqual(await pixels(page), dragged);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('Pin keeps a grey reference curve while dragging; arrow keys step the slider', async () => {
  const page = await openPage(env.context, env.url);
  await loaded(page);
  const c0 = await colourCount(page, GREY); // antialiased text may hit the grey now and then
  await page.click('#pin');
  await page.waitForFunction(() => document.getElementById('pin').getAttribute('aria-pressed') === 'true');
  const pos0 = Number(await page.inputValue('#s-marr'));
  await page.focus('#s-marr');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  assert.equal(Number(await page.inputValue('#s-marr')), pos0 + 2, 'two steps');
  const v = Number(await page.inputValue('#v-marr'));
  assert.ok(v > 2e-5, `marr moved up (${v})`);
  await page.waitForFunction((v) => {
    const s = window.wheelrail.previewShown;
    return s && s.idle && s.set.marr === v;
  }, v);
  const c1 = await colourCount(page, GREY);
  assert.ok(c1 > c0 + 200, `the pinned curve is drawn in grey (${c1} grey pixels, ${c0} before)`);
  await page.click('#pin'); // unpin: the reference goes
  await page.waitForFunction(() => document.getElementById('pin').getAttribute('aria-pressed') === 'false');
  const c2 = await colourCount(page, GREY);
  assert.ok(c2 < c1 / 4, `the reference went (${c2} grey pixels)`);
  assert.deepEqual(page.errors, []);
  await page.close();
});
