// Accessibility: no serious or critical axe-core violation (WCAG 2 A/AA) on the
// page after a run (light and dark, every control shown) and on the model page;
// each chart's text alternative says what it shows and its key numbers, and
// follows the chart when it is redrawn.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { start, openPage, CHART_IDS } from './lib.mjs';

const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'];

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

async function waitDone(page, timeout = 60000) {
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout });
}

/** The serious and critical violations axe-core finds in the page as it is now. */
async function violations(page) {
  await page.addScriptTag({ path: AXE });
  const all = await page.evaluate(async (tags) => {
    const r = await window.axe.run(document, { runOnly: { type: 'tag', values: tags }, resultTypes: ['violations'] });
    return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.length, first: v.nodes.slice(0, 4).map((n) => n.target.join(' ')) }));
  }, TAGS);
  return all.filter((v) => v.impact === 'serious' || v.impact === 'critical');
}

function report(v) {
  return v.map((x) => `${x.impact} ${x.id} (${x.nodes}×): ${x.help}; e.g. ${x.first.join(', ')}`).join('\n');
}

// the default (the adaptive study) in both schemes, and the paper's method, whose warning holds a button
for (const [scheme, query] of [['light', ''], ['dark', ''], ['light', '?adaptive=0']]) {
  test(`the page after a run has no serious axe-core violation (WCAG 2 A/AA, ${scheme}${query})`, async () => {
    const page = await openPage(env.context);
    await page.emulateMedia({ colorScheme: scheme });
    await page.goto(env.url + query);
    await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
    await waitDone(page);
    // every control on show: the other model parameters' inactive δ and α fields too
    await page.evaluate(() => document.querySelectorAll('details').forEach((d) => (d.open = true)));
    const v = await violations(page);
    assert.deepEqual(v, [], report(v));
    assert.deepEqual(page.errors, []);
    await page.close();
  });
}

test('the model page has no serious axe-core violation (WCAG 2 A/AA)', async () => {
  const page = await openPage(env.context, env.url + 'model.html');
  await page.waitForFunction(() => document.body.dataset.model === 'shown');
  const v = await violations(page);
  assert.deepEqual(v, [], report(v));
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** Each chart's text alternative: the paragraph its aria-describedby names. */
async function texts(page) {
  return page.evaluate((ids) => Object.fromEntries(ids.map((id) => {
    const ref = document.getElementById(id).getAttribute('aria-describedby');
    const p = ref && document.getElementById(ref);
    return [id, p ? p.textContent : null];
  })), CHART_IDS.concat(['loo-plot']));
}

test('each chart has a text alternative with its key numbers, kept in step with the chart', async () => {
  const page = await openPage(env.context, env.url);
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  // the paper's method: its refit for another output follows
  const summary = await page.evaluate(() => window.wheelrail.run({ preset: 'marr+lateral', output: 'mu_total', samples: 1000, adaptive: false }));
  let t = await texts(page);
  assert.match(t['pdf-heatmap'], /^Probability of each value of μ_total at each time over 0–4 s, 10 bins from /);
  // the summary's last mean, as the page rounds it, is in the heatmap's and the series' text
  const mean = Number(summary.mean_last.toPrecision(4)).toString();
  assert.ok(t['pdf-heatmap'].includes(`mean is ${mean}`), `${t['pdf-heatmap']} (mean ${mean})`);
  assert.ok(t['time-series'].includes(`mean is ${mean}`), t['time-series']);
  // the spectrum's peaks are those of the summary
  assert.ok(summary.peaks_hz.length > 0);
  for (const f of summary.peaks_hz) assert.ok(t['fft-plot'].includes(`${Number(f.toPrecision(4))} Hz`), `${f} Hz in ${t['fft-plot']}`);
  assert.match(t['fft-plot'], /^Amplitude spectrum of z_r, deterministic, and the stochastic mean with its 5–95 % band; peaks at \d/);
  assert.match(t['fft-plot'], /\b(39|40)(\.\d+)? Hz/, 'the roughness line near 40 Hz is among the peaks');
  assert.match(t['sobol-plot'], /of lateral, marr|of marr, lateral/);
  assert.match(t['sobol-plot'], /The largest first-order index is (marr|lateral)'s, 0\.\d+|The largest first-order index is (marr|lateral)'s, 1 /);
  assert.match(t['loo-plot'], /^Relative leave-one-out error of the surrogate over 0–4 s: largest /);
  // another output of the same runs: the texts follow the redrawn charts
  await page.selectOption('#output', 'F_n');
  await page.waitForFunction(() => /^Done: refitted for F_n/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  t = await texts(page);
  assert.match(t['pdf-heatmap'], /^Probability of each value of F_n at each time/);
  assert.match(t['time-series'], /^F_n over 0–4 s/);
  assert.match(t['time-series'], / N\b/, 'with its unit');
  assert.deepEqual(page.errors, []);
  await page.close();
});
