// The box "total Sobol indices (pick-freeze, within the run budget)" (docs/adaptive.md, "Total Sobol
// indices"): ticked on a small study of the eight inputs (`all`, t_end = 0.2 s), the page runs the
// pick-freeze design after the refinement on its pool, as `pce --adaptive --sobol-total` does:
// the link carries sobol_total=1, the summary counts the design's runs and where every index comes
// from, the whole result holds the CLI's total indices and intervals, and the Sobol chart's text
// says so; without the box the same study's chart text names the times without a total index.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { start, openPage, inkedPixels, here } from './lib.mjs';

// the study of tests/integration/study_adaptive.rs's pick-freeze case: some times no surrogate covers
const QUERY = '?preset=all&set=t_end:0.2&t0=0&t1=0.2&target_error=0.13&max_runs=1300&samples=1000';
const CLI_ARGS = ['--preset', 'all', '--set', 't_end=0.2', '--target-error', '0.13', '--max-runs', '1300', '--samples', '1000'];

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

/** The CLI's adaptive report with `extra` flags. */
function cliReport(extra) {
  const root = path.resolve(here, '../..');
  const out = path.join(os.tmpdir(), `wheelrail-sobol-${process.pid}-${Date.now()}.json`);
  const cli = process.env.WHEELRAIL_CLI;
  const argv = ['pce', ...CLI_ARGS, '--adaptive', ...extra, '--format', 'json', '--quiet', '--out', out];
  const r = cli
    ? spawnSync(cli, argv, { cwd: root, encoding: 'utf8' })
    : spawnSync('cargo', ['run', '--release', '--quiet', '--', ...argv], { cwd: root, encoding: 'utf8' });
  assert.equal(r.status, 0, `the CLI failed: ${r.stderr}`);
  const report = JSON.parse(fs.readFileSync(out, 'utf8'));
  fs.rmSync(out, { force: true });
  return report;
}

/** The page's whole result (the JSON download): {state, config, summary, pce, fft}. */
async function wholeResult(page) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('[data-download=json]')]);
  return JSON.parse(fs.readFileSync(await dl.path(), 'utf8'));
}

const done = (page) => page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 180000 });
const sobolText = (page) => page.evaluate(() => document.getElementById('sobol-plot-text').textContent);

test('the box runs the pick-freeze design: total indices with intervals in the summary, the report and the chart', { timeout: 300000 }, async () => {
  const page = await openPage(env.context, env.url + QUERY);
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await page.evaluate(() => window.wheelrail.ready);
  // the load's study, without the box: first order only where no surrogate explains the variance
  await page.evaluate(() => window.wheelrail.firstRefined);
  await done(page);
  assert.equal(await page.isChecked('#sobol-total'), false);
  const plain = await wholeResult(page);
  assert.ok(plain.pce.sobol_source.includes('given_data'), 'the case needs times no surrogate covers');
  assert.ok(plain.summary.sobol_total_missing > 0 && plain.summary.sobol_runs === 0);
  assert.match(await sobolText(page), /The total index is not available at \d+ of the \d+ times \(shaded\): no total index: no surrogate has validation Q² ≥ 0\.9/);

  await page.check('#sobol-total');
  await page.click('#run');
  await page.waitForFunction(() => new URLSearchParams(location.search).get('sobol_total') === '1', null, { timeout: 180000 });
  await done(page);
  assert.equal((await page.evaluate(() => window.wheelrail.getState())).sobol_total, true);
  const got = await wholeResult(page);
  const fx = cliReport(['--sobol-total']);
  const s = got.summary;
  assert.equal(got.config.sobol_total, true);
  assert.equal(s.sobol_runs, fx.sobol_runs, 'the design of the CLI');
  assert.ok(s.sobol_runs > 0 && s.runs === fx.runs && s.runs <= 1300, `${s.runs} runs, ${s.sobol_runs} of the design`);
  assert.equal(s.sobol_total_missing, 0, 'every time has its total indices');
  assert.ok(s.sobol_sources.pick_freeze > 0, JSON.stringify(s.sobol_sources));
  assert.equal(s.sobol_clipped, fx.sobol_clipped);
  // the report: the CLI's sources exactly, its indices and intervals to the fits' rounding
  assert.deepEqual(got.pce.sobol_source, fx.sobol_source);
  for (const id of fx.collocation.parameters) {
    for (let k = 0; k < fx.t.length; k++) {
      const [g, w] = [got.pce.sobol_total[id][k], fx.sobol_total[id][k]];
      assert.ok(g !== null && Math.abs(g - w) <= 1e-6, `sobol_total.${id}[${k}]: ${g} vs ${w}`);
      const [gi, wi] = [got.pce.sobol_total_ci[id][k], fx.sobol_total_ci[id][k]];
      assert.ok(gi[0] <= g && g <= gi[1], `${id}[${k}]: ${g} outside [${gi}]`);
      assert.ok(Math.abs(gi[0] - wi[0]) <= 1e-6 && Math.abs(gi[1] - wi[1]) <= 1e-6, `sobol_total_ci.${id}[${k}]: ${gi} vs ${wi}`);
    }
  }
  // the chart: where the indices come from, with intervals, nothing shaded
  const text = await sobolText(page);
  assert.match(text, /a pick-freeze design \(first and total\) at \d+ of the \d+ times/);
  assert.match(text, /Bands and whiskers: 95 % intervals\./);
  assert.doesNotMatch(text, /not available/);
  assert.ok((await inkedPixels(page, 'sobol-plot')).inked > 0, 'the Sobol chart is drawn');
  assert.deepEqual(page.errors, []);
  await page.close();
});
