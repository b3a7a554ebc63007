// The adaptive study in the page (docs/adaptive.md): window.wheelrail.run({adaptive: true, ...}) and
// the form's controls run the paper's picture first, then the refinement on the workers; the result
// must equal the native CLI's (`pce --preset marr --adaptive --set t_end=1`, the fixture
// target/web-fixtures/pce_marr_adaptive.json that `make web-fixtures` writes) within the tolerance
// tests/wasm/adaptive.rs uses; Cancel while refining keeps the best so far; bad settings are named.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { start, openPage, inkedPixels, here } from './lib.mjs';

const FIXTURE = path.resolve(here, '../../target/web-fixtures/pce_marr_adaptive.json');
const MARR_1S = { preset: 'marr', adaptive: true, set: { t_end: 1 } };

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

async function ready(page) {
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await page.evaluate(() => window.wheelrail.ready);
  // the first picture without a click, so that a run below is the only one
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
}

/** Records every text the status line shows from now on. */
async function recordStatus(page) {
  await page.evaluate(() => {
    window.__status = [];
    new MutationObserver(() => window.__status.push(document.getElementById('status').textContent)).observe(document.getElementById('status'), { childList: true, characterData: true, subtree: true });
  });
}

const maxRel = (got, want) => {
  assert.equal(got.length, want.length);
  const scale = Math.max(1e-300, ...want.map(Math.abs));
  return Math.max(...got.map((g, i) => Math.abs(g - want[i]) / scale));
};

test('an adaptive run equals the native CLI and shows its runs and largest stated error', { timeout: 180000 }, async () => {
  assert.ok(fs.existsSync(FIXTURE), `${FIXTURE} is missing: run make web-fixtures`);
  const fx = JSON.parse(fs.readFileSync(FIXTURE, 'utf8'));
  const page = await openPage(env.context, env.url);
  await ready(page);
  await recordStatus(page);
  const summary = await page.evaluate((c) => window.wheelrail.run(c), MARR_1S);
  const statuses = await page.evaluate(() => window.__status);
  assert.ok(statuses.some((s) => /^refining: \d+ of ≤ 1000 runs/.test(s)), `progress while refining: ${statuses.join(' | ')}`);
  assert.equal(summary.adaptive, true);
  assert.equal(summary.complete, true);
  assert.equal(summary.runs, fx.runs, 'the same runs as the CLI');
  assert.deepEqual(summary.rounds, fx.rounds);
  const worst = Math.max(...fx.pdf_error);
  assert.ok(Math.abs(summary.pdf_error_max - worst) <= 1e-4, `largest stated error ${summary.pdf_error_max} vs ${worst}`);
  assert.equal(await page.textContent('#sum-runs'), String(fx.runs));
  assert.ok(!(await page.isHidden('#sum-err')));
  assert.ok(Math.abs(Number(await page.textContent('#sum-err')) - worst) <= 1e-3, 'the summary shows the largest stated error');
  assert.match(await page.textContent('#status'), /^Done: adaptive study/);
  // the adaptive study at its default settings is the page's default: its URL says nothing of it
  const url = new URL(page.url());
  for (const k of ['adaptive', 'target_error', 'max_runs']) assert.equal(url.searchParams.get(k), null, `${k} in ${url.search}`);
  assert.equal(await page.isChecked('#adaptive'), true);
  // the whole result (the JSON download) is the adaptive report, the CLI's numbers
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('[data-download=json]')]);
  const got = JSON.parse(fs.readFileSync(await dl.path(), 'utf8')).pce;
  assert.equal(got.runs, fx.runs);
  assert.deepEqual(got.pdf_method, fx.pdf_method);
  assert.deepEqual(got.t, fx.t);
  assert.deepEqual(got.deterministic, fx.deterministic, 'the nominal run bit for bit');
  for (const [what, g, w] of [
    ['mean', got.mean, fx.mean],
    ['std', got.std, fx.std],
    ['p05', got.quantiles.p05, fx.quantiles.p05],
    ['p50', got.quantiles.p50, fx.quantiles.p50],
    ['p95', got.quantiles.p95, fx.quantiles.p95],
    ['pdf.edges', got.pdf.edges, fx.pdf.edges],
  ]) {
    const d = maxRel(g, w);
    assert.ok(d <= 1e-10, `${what}: ${d} beyond the linear algebra's rounding`);
  }
  // a stated error counts surrogate samples in a band: the fits' rounding may move a sample on a
  // bucket's edge, one count in N (1e-4 on one input's grid of 10 000); three are allowed
  const d = Math.max(...got.pdf_error.map((e, i) => Math.abs(e - fx.pdf_error[i])));
  assert.ok(d <= 3e-4, `pdf_error differs by ${d}`);
  const px = await inkedPixels(page, 'pdf-heatmap');
  assert.ok(px.inked > 0.01 * px.w * px.h && px.colours > 2, 'the heatmap is drawn');
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('Cancel while refining keeps a picture and the report of the best so far', { timeout: 180000 }, async () => {
  const page = await openPage(env.context, env.url);
  await ready(page);
  // a target no batch reaches soon: the study refines for long
  const run = page.evaluate((c) => window.wheelrail.run(c), { ...MARR_1S, target_error: 0.01, max_runs: 5000 });
  await page.waitForFunction(() => /^refining: \d+/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  await page.waitForFunction(() => Number(document.getElementById('status').textContent.match(/^refining: (\d+)/)?.[1]) > 40, null, { timeout: 60000 });
  await page.click('#cancel');
  const summary = await run;
  assert.equal(summary.adaptive, true);
  assert.equal(summary.complete, false, 'stopped, not finished');
  assert.ok(summary.runs > 17 && summary.runs < 5000, `runs ${summary.runs}`);
  assert.ok(summary.pdf_error_max > 0.01 && summary.pdf_error_max <= 1, `largest stated error ${summary.pdf_error_max}`);
  assert.match(await page.textContent('#status'), /^Cancelled while refining/);
  assert.equal(await page.textContent('#sum-runs'), String(summary.runs));
  assert.ok(summary.over_target > 0, 'times above the target');
  assert.match(await page.textContent('#heatmap-note'), /marked along the top/);
  assert.match(await page.textContent('#quality'), /misses the target/, 'the warnings speak of what is shown');
  const px = await inkedPixels(page, 'pdf-heatmap');
  assert.ok(px.inked > 0.01 * px.w * px.h, 'a picture stays');
  const loo = await inkedPixels(page, 'loo-plot');
  assert.ok(loo.inked > 0.01 * loo.w * loo.h, 'the LOO chart stays');
  // its report is there to download
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('[data-download=json]')]);
  const pce = JSON.parse(fs.readFileSync(await dl.path(), 'utf8')).pce;
  assert.equal(pce.runs, summary.runs);
  assert.equal(pce.pdf_error.length, pce.t.length);
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** The CLI's report of an adaptive study (`pce … --adaptive --format json`), computed here. */
function cliReport(args) {
  const root = path.resolve(here, '../..');
  const out = path.join(os.tmpdir(), `wheelrail-adaptive-${process.pid}-${Date.now()}.json`);
  // WHEELRAIL_CLI: a built binary (make test passes its test build's), else a release build.
  const cli = process.env.WHEELRAIL_CLI;
  const argv = ['pce', ...args, '--adaptive', '--format', 'json', '--quiet', '--out', out];
  const r = cli
    ? spawnSync(cli, argv, { cwd: root, encoding: 'utf8' })
    : spawnSync('cargo', ['run', '--release', '--quiet', '--', ...argv], { cwd: root, encoding: 'utf8' });
  assert.equal(r.status, 0, `the CLI failed: ${r.stderr}`);
  const report = JSON.parse(fs.readFileSync(out, 'utf8'));
  fs.rmSync(out, { force: true });
  return report;
}

/** The page's whole result (the JSON download) against the CLI's report: the same runs, rounds and
 *  sources exactly, the statistics to the linear algebra's rounding. */
async function sameAsCli(page, fx) {
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('[data-download=json]')]);
  const got = JSON.parse(fs.readFileSync(await dl.path(), 'utf8')).pce;
  assert.equal(got.runs, fx.runs);
  assert.deepEqual(got.rounds, fx.rounds);
  assert.deepEqual(got.rounds_atol, fx.rounds_atol);
  assert.deepEqual(got.pdf_method, fx.pdf_method);
  for (const [what, g, w] of [
    ['mean', got.mean, fx.mean],
    ['std', got.std, fx.std],
    ['p50', got.quantiles.p50, fx.quantiles.p50],
  ]) {
    const d = maxRel(g, w);
    assert.ok(d <= 1e-10, `${what}: ${d} beyond the linear algebra's rounding`);
  }
  const d = Math.max(...got.pdf_error.map((e, i) => Math.abs(e - fx.pdf_error[i])));
  assert.ok(d <= 1e-4, `pdf_error differs by ${d}`);
}

// While the fit worker feeds a batch, one pool worker runs the next batch's points ahead
// (runner.js's runAhead): the fit worker must still see exactly the CLI's runs, over several
// rounds and with a last batch cut by the budget.
test('runs ahead over several rounds give the CLI report', { timeout: 240000 }, async () => {
  // 50 000 surrogate samples (the one-input grid's default is 10 000): feeds long enough that
  // points run ahead during them, as the test was written against
  const args = ['--preset', 'sleeper_distance', '--set', 't_end=0.5', '--max-runs', '520', '--samples', '50000'];
  const fx = cliReport(args);
  assert.ok(fx.rounds.length >= 3 && fx.runs === 520, `a case with several rounds, the last cut: ${fx.rounds}`);
  // the first batch is the one input's grid (30 runs); from the fifth round on the loop's runs
  // are settled and run at the integrator's default tolerance: the runs ahead of the fourth
  // feed, at the design's, must be dropped, never mixed in
  assert.ok(fx.rounds_atol.slice(4).every((a) => a > fx.rounds_atol[0]), `rounds_atol ${fx.rounds_atol}`);
  const page = await openPage(env.context, env.url);
  await ready(page);
  const summary = await page.evaluate((c) => window.wheelrail.run(c), { preset: 'sleeper_distance', adaptive: true, set: { t_end: 0.5 }, max_runs: 520, samples: 50000 });
  assert.equal(summary.runs, fx.runs);
  assert.deepEqual(summary.rounds, fx.rounds);
  assert.ok(summary.ahead_used > 0, `batches took runs run ahead (${summary.ahead_used} of ${summary.ahead_runs})`);
  assert.ok(summary.ahead_used <= summary.ahead_runs);
  await sameAsCli(page, fx);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('Cancel while the feed runs and points run ahead keeps exactly the batches fed', { timeout: 240000 }, async () => {
  // sleeper_distance to 0.5 s: the grid's 30 runs, then batches of 129; Cancel during the third
  // feed, while the pool runs the next batch ahead, must leave the report of three batches: the
  // CLI's with the budget ending there.
  // 50 000 surrogate samples, not the one-input grid's default 10 000: a feed five times as long, so
  // that the click can land in it (at 10 000 the feed's status came and went between two frames)
  const slow = ['--samples', '50000'];
  const fx = cliReport(['--preset', 'sleeper_distance', '--set', 't_end=0.5', '--max-runs', '304', ...slow]);
  assert.deepEqual(fx.rounds, [30, 129, 129]);
  const page = await openPage(env.context, env.url);
  await ready(page);
  // Once every run of the third batch is in and the fit worker is checking (feeding) it, the page
  // itself clicks Cancel, in the status change's own task: a click from here, a round trip later,
  // could land batches afterwards on a loaded machine (it once landed after the study had ended).
  await page.evaluate(() => {
    const status = document.getElementById('status');
    const feeding = /^refining: 304 of ≤ 5000 runs, error .*; checking the batch$/;
    new MutationObserver((_, observer) => {
      if (!feeding.test(status.textContent)) return;
      observer.disconnect();
      document.getElementById('cancel').click();
    }).observe(status, { childList: true, characterData: true, subtree: true });
  });
  const summary = await page.evaluate((c) => window.wheelrail.run(c), { preset: 'sleeper_distance', adaptive: true, set: { t_end: 0.5 }, max_runs: 5000, samples: 50000 });
  assert.equal(summary.complete, false, 'stopped, not finished');
  // The click lands during the third feed, or, when that feed ends first (a race the test cannot
  // close), early in the fourth batch, whose leading runs are then fed as a batch cut short. Either
  // way exactly the batches fed are counted, none of the runs ahead beyond them, and the report
  // is the CLI's with the budget ending there.
  assert.deepEqual(summary.rounds.slice(0, 3), [30, 129, 129]);
  // (a late click may even land in the fifth)
  assert.ok(summary.rounds.length <= 5, `rounds ${summary.rounds}`);
  const extra = summary.rounds.slice(3).reduce((a, b) => a + b, 0);
  assert.equal(summary.runs, fx.runs + extra, 'the runs run ahead are not counted');
  assert.ok(summary.ahead_runs > 0, 'points ran ahead');
  assert.match(await page.textContent('#status'), /^Cancelled while refining/);
  const cut = extra === 0 ? fx : cliReport(['--preset', 'sleeper_distance', '--set', 't_end=0.5', '--max-runs', String(summary.runs), ...slow]);
  await sameAsCli(page, cut);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('bad adaptive settings are refused naming the field', { timeout: 120000 }, async () => {
  const page = await openPage(env.context, env.url);
  await ready(page);
  for (const [bad, field] of [
    [{ target_error: 1.5 }, 'target_error'],
    [{ target_error: 0 }, 'target_error'],
    [{ max_runs: 5 }, 'max_runs'],
    [{ max_runs: 200000 }, 'max_runs'],
  ]) {
    const msg = await page.evaluate((c) => window.wheelrail.run(c).then(() => 'ran', (e) => e.message), { ...MARR_1S, ...bad });
    assert.ok(msg.startsWith(`${field}:`), `${JSON.stringify(bad)}: ${msg}`);
  }
  // from the form: the control at fault is marked
  await page.check('#adaptive');
  await page.fill('#target-error', '1');
  await page.click('#run');
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.match(await page.textContent('#error'), /^target_error:/);
  assert.equal(await page.getAttribute('#target-error', 'aria-invalid'), 'true');
  await page.close();
});

// ---------------------------------------------------------------- the page's default (issue: trust)

/** Before the page loads: records, when wheelrail.firstRun and wheelrail.firstRefined resolve, what
 *  the page then shows (its status, the summary's stated error, the quality line), and runs
 *  `atFirst` (a function's source) right as the first picture is reported. */
async function watchFirst(page, atFirst = null) {
  await page.addInitScript((atFirst) => {
    window.__seen = {};
    const seen = (key) => (s) => {
      const $ = (id) => document.getElementById(id);
      window.__seen[key] = { summary: s, status: $('status').textContent, err: $('sum-err').textContent, quality: $('quality').textContent, at: performance.now() };
      return s;
    };
    const poll = setInterval(() => {
      const w = window.wheelrail;
      if (!w || !w.firstRun) return;
      clearInterval(poll);
      w.firstRun.then(seen('first')).then((s) => atFirst && (0, eval)(`(${atFirst})`)(s));
      w.firstRefined.then(seen('refined'));
    }, 1);
  }, atFirst);
}

const seenAll = (page) =>
  page.waitForFunction(() => window.__seen && window.__seen.first && 'refined' in window.__seen, null, { timeout: 120000 }).then(() => page.evaluate(() => window.__seen));

test('the default load draws the paper\'s picture first, then refines and states its error', { timeout: 180000 }, async () => {
  const page = await openPage(env.context);
  await watchFirst(page);
  await page.goto(env.url);
  const { first, refined } = await seenAll(page);
  // firstRun: the paper's surrogate, drawn while the refinement starts, and says so
  assert.equal(first.summary.picture, 'paper');
  assert.equal(first.summary.refining, true);
  assert.equal(first.summary.pdf_error_max, null, 'the paper\'s surrogate states no error');
  assert.equal(first.summary.boot_runs, first.summary.Q + 1, 'its simulations started at boot');
  assert.match(first.status, /^refining: the paper's picture is drawn; the adaptive study's 16 design runs follow/);
  assert.equal(first.err, 'none yet');
  assert.match(first.quality, /fresh runs are checking its PDF/);
  // firstRefined: the refined picture, after it, with its largest stated error on screen
  assert.ok(refined.at >= first.at);
  assert.equal(refined.summary.picture, 'adaptive');
  assert.equal(refined.summary.complete, true);
  assert.ok(refined.summary.pdf_error_max > 0 && refined.summary.pdf_error_max <= 0.05, `stated error ${refined.summary.pdf_error_max}`);
  assert.match(refined.status, /^Done: adaptive study, \d+ simulations .* largest stated error /);
  assert.equal(Number(await page.textContent('#sum-err')), Number(refined.summary.pdf_error_max.toPrecision(4)));
  assert.equal(await page.isChecked('#adaptive'), true);
  // the default view keeps its short link
  assert.equal(new URL(page.url()).search, '?preset=marr&u=marr:0.5:1&order=4&scheme=hammersley&seed=1&bins=10&samples=5000&output=mu_total&fft=z_r&t0=1.7&t1=4&window=hann');
  const px = await inkedPixels(page, 'pdf-heatmap');
  assert.ok(px.inked > 0.01 * px.w * px.h && px.colours > 2, 'the heatmap is drawn');
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('adaptive=0 gives the paper\'s method alone, and its warning\'s button runs the adaptive study', { timeout: 180000 }, async () => {
  const page = await openPage(env.context);
  await watchFirst(page);
  await page.goto(env.url + '?adaptive=0');
  const { first, refined } = await seenAll(page);
  assert.equal(first.summary.picture, 'paper');
  assert.equal(first.summary.refining, false);
  assert.equal(first.summary.pdf_error_max, null);
  assert.equal(refined.summary, null, 'nothing refines');
  assert.match(first.status, /^Done: 16 simulations and the fit/);
  assert.equal(await page.isChecked('#adaptive'), false);
  assert.equal(await page.textContent('#sum-err'), 'none');
  // the warning says the picture states no error and offers the remedy that works
  const quality = await page.textContent('#quality');
  assert.match(quality, /states no error of its PDF/);
  assert.doesNotMatch(quality, /raise the order/);
  assert.equal(await page.getAttribute('#quality', 'class'), 'quality bad');
  await page.click('#quality button#run-adaptive');
  await page.waitForFunction(() => /^Done: adaptive study/.test(document.getElementById('status').textContent), null, { timeout: 120000 });
  assert.equal(await page.isChecked('#adaptive'), true);
  assert.ok(Number(await page.textContent('#sum-err')) <= 0.05);
  assert.equal(await page.locator('#run-adaptive').count(), 0, 'a stated error: no button');
  assert.equal(new URL(page.url()).searchParams.get('adaptive'), null, 'the link is the default again');
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('a new setting the moment the paper\'s picture is drawn stops the refinement before any fresh run: the paper\'s picture stays, no error stated', { timeout: 180000 }, async () => {
  const page = await openPage(env.context);
  // right as firstRun resolves (no fresh run can have arrived yet): a change of the bins field
  await watchFirst(page, `() => document.getElementById('bins').dispatchEvent(new Event('input', { bubbles: true }))`);
  await page.goto(env.url);
  const { first, refined } = await seenAll(page);
  assert.equal(first.summary.refining, true);
  assert.equal(refined.summary.cancelled, true);
  assert.equal(refined.summary.picture, 'paper');
  assert.equal(refined.summary.pdf_error_max, null);
  assert.match(refined.status, /^Refinement stopped by a new setting, before any fresh run: the paper's surrogate/);
  assert.equal(await page.textContent('#sum-err'), 'none');
  assert.equal(await page.locator('#quality button#run-adaptive').count(), 1, 'the warning offers the adaptive study');
  const px = await inkedPixels(page, 'pdf-heatmap');
  assert.ok(px.inked > 0.01 * px.w * px.h, 'the paper\'s picture stays');
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** A load whose refinement runs long (target 0.01 on marr to 1 s), once some fresh runs are in. */
async function refiningLoad() {
  const page = await openPage(env.context);
  await watchFirst(page);
  await page.goto(env.url + '?set=t_end:1&t0=0.2&t1=0.9&target_error=0.01&max_runs=5000');
  await page.waitForFunction(() => Number(document.getElementById('status').textContent.match(/^refining: (\d+)/)?.[1]) > 40, null, { timeout: 60000, polling: 'raf' });
  return page;
}

for (const [what, stop, status] of [
  ['a drag', (page) => page.evaluate(() => {
    const s = document.getElementById('s-train_speed');
    s.value = String(Number(s.value) + 10);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }), /^Refinement stopped by the preview: the best so far, \d+ simulations, largest stated error /],
  ['a new setting', (page) => page.fill('#samples', '4000'), /^Refinement stopped by a new setting: the best so far/],
]) {
  test(`${what} stops the refinement at once and keeps the best so far, with its stated error`, { timeout: 180000 }, async () => {
    const page = await refiningLoad();
    await stop(page);
    const { refined } = await seenAll(page);
    assert.equal(refined.summary.picture, 'adaptive');
    assert.equal(refined.summary.complete, false, 'stopped, not finished');
    assert.ok(refined.summary.runs < 5000);
    assert.ok(refined.summary.pdf_error_max > 0.01 && refined.summary.pdf_error_max <= 1);
    assert.match(refined.status, status);
    assert.equal(await page.textContent('#sum-err'), String(Number(refined.summary.pdf_error_max.toPrecision(4))));
    // nothing runs on: the pool is idle, and Cancel is off
    assert.equal(await page.isDisabled('#cancel'), true);
    if (what === 'a drag') {
      // the preview that stopped it is drawn, and stays on the time series
      await page.waitForFunction(() => window.wheelrail.previewShown && window.wheelrail.previewShown.idle);
      assert.ok((await page.evaluate(() => window.wheelrail.previewShown.set.train_speed)) > 0);
      assert.equal(await page.isVisible('#stale'), true, 'the study shown is stale');
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  });
}

test('a Run while refining stops the refinement at once and runs the new study', { timeout: 180000 }, async () => {
  const page = await refiningLoad();
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
  assert.equal(s.picture, 'paper');
  assert.equal(s.Q, 15);
  const { first, refined } = await seenAll(page);
  // the load's refinement reports its stop: the paper's picture it showed, cancelled
  assert.equal(refined.summary.cancelled, true);
  assert.equal(refined.summary.Q, first.summary.Q);
  assert.match(await page.textContent('#status'), /^Done: 16 simulations/);
  assert.equal(await page.isChecked('#adaptive'), false);
  assert.deepEqual(page.errors, []);
  await page.close();
});
