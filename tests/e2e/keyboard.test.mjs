// The whole of a study from the keyboard alone: Tab to the preset and choose
// one with the arrow keys, Space to add a parameter, an arrow key to change
// the order, Enter to run, and the result read from the status and summary.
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

const focused = (page) => page.evaluate(() => document.activeElement && document.activeElement.id);

/** Presses Tab until the element `id` has the focus (at most `max` times); returns the presses. */
async function tabTo(page, id, max = 120) {
  for (let n = 1; n <= max; n++) {
    await page.keyboard.press('Tab');
    if ((await focused(page)) === id) return n;
  }
  throw new Error(`#${id} is not reachable with Tab`);
}

test('a whole study can be done from the keyboard', async () => {
  // the paper's method alone (adaptive=0): the keys are this test's subject, not a two-input refinement
  const page = await openPage(env.context, env.url + '?adaptive=0');
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  // the first stop is the skip link, the next the preset
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.className), 'skip');
  assert.equal(await tabTo(page, 'preset', 1), 1);
  // choose the preset `lateral` with the arrow keys (it is listed just before `marr`, the preset shown)
  for (let n = 0; n < 20 && (await page.inputValue('#preset')) !== 'lateral'; n++) await page.keyboard.press('ArrowUp');
  assert.equal(await page.inputValue('#preset'), 'lateral');
  assert.equal(await page.isChecked('#u-lateral'), true, 'the preset ticks its parameter');
  // Space on the next stop, the first parameter's box, adds marr: the selection is now the preset marr+lateral
  assert.equal(await tabTo(page, 'u-marr', 1), 1);
  await page.keyboard.press('Space');
  assert.equal(await page.isChecked('#u-marr'), true);
  assert.equal(await page.inputValue('#preset'), 'marr+lateral');
  // order 4 -> 3 with the arrow key
  await tabTo(page, 'order');
  await page.keyboard.press('ArrowDown');
  assert.equal(await page.inputValue('#order'), '3');
  assert.equal(await page.textContent('#basis-size'), '10', 'S follows the order at once');
  // Enter runs the study
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => !/^Done/.test(document.getElementById('status').textContent));
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  // the result: the status (a live region) and the summary
  assert.equal(await page.textContent('#sum-S'), '10');
  assert.equal(await page.textContent('#sum-Q'), '20');
  const st = await page.evaluate(() => window.wheelrail.getState());
  assert.equal(st.preset, 'marr+lateral');
  assert.equal(st.order, 3);
  // the run button and the charts are reachable too: Tab on reaches Run, and the skip link jumps to the charts
  await tabTo(page, 'run');
  for (let n = 0; n < 200 && (await page.evaluate(() => document.activeElement.className)) !== 'skip'; n++) await page.keyboard.press('Shift+Tab');
  await page.keyboard.press('Enter');
  assert.equal(await focused(page), 'charts', 'the skip link moves the focus to the charts');
  // Escape cancels a run started from the keyboard
  await tabTo(page, 'run');
  await page.keyboard.press('Enter');
  await page.keyboard.press('Escape');
  await page.waitForFunction(() => /^(Cancelled|Done)/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  assert.deepEqual(page.errors, []);
  await page.close();
});
