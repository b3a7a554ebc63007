// End-to-end tests of the page in a real browser (Debian chromium, playwright-core).
// Run: make web-test-e2e  (or, after make web-build: cd tests/e2e && node --test e2e.test.mjs)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { start, openPage, inkedPixels, CHART_IDS, artifacts } from './lib.mjs';

let env;
before(async () => {
  env = await start();
});
after(async () => {
  if (env) await env.close();
});

const READY = () => window.wheelrail && window.wheelrail.ready;
async function ready(page) {
  await page.waitForFunction(READY);
  await page.evaluate(() => window.wheelrail.ready);
}
async function waitDone(page, timeout = 60000) {
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout });
}
async function assertChartsDrawn(page, ids = CHART_IDS) {
  for (const id of ids) {
    const px = await inkedPixels(page, id);
    assert.ok(px.w > 50 && px.h > 50, `${id}: canvas has a size (${px.w}x${px.h})`);
    // axes, labels and data: at least 1 % of the pixels, in more than 2 colours
    assert.ok(px.inked > 0.01 * px.w * px.h, `${id}: drawn (${px.inked} non-background pixels of ${px.w * px.h})`);
    assert.ok(px.colours > 2, `${id}: more than axes (${px.colours} colours)`);
  }
}
function noErrors(page) {
  assert.deepEqual(page.errors, [], 'no console errors');
}
// The tests of the paper's method (its design, surrogate, refit, Monte Carlo check) ask for it:
// the page's default is the adaptive study (adaptive.test.mjs).
const PAPER = '?adaptive=0';

test('the page loads, exposes window.wheelrail and labels every control', async () => {
  const page = await openPage(env.context, env.url);
  await ready(page);
  const api = await page.evaluate(() => ['ready', 'run', 'getState', 'setState'].map((k) => k in window.wheelrail));
  assert.deepEqual(api, [true, true, true, true]);
  for (const id of CHART_IDS) assert.equal(await page.locator(`canvas#${id}`).count(), 1, `canvas #${id}`);
  const unlabelled = await page.evaluate(() =>
    [...document.querySelectorAll('input, select')]
      .filter((e) => !(e.labels && e.labels.length) && !e.getAttribute('aria-label'))
      .map((e) => e.id || e.name),
  );
  assert.deepEqual(unlabelled, [], 'every control has a label');
  await waitDone(page); // the first picture without a click
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

test('a preset runs through the UI and every chart draws', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  await page.selectOption('#preset', 'marr+lateral');
  await page.selectOption('#output', 'F_n');
  await page.click('#run');
  await page.waitForFunction(() => !/^Done/.test(document.getElementById('status').textContent));
  await waitDone(page);
  await assertChartsDrawn(page, CHART_IDS.concat(['loo-plot']));
  const st = await page.evaluate(() => window.wheelrail.getState());
  assert.equal(st.preset, 'marr+lateral');
  assert.deepEqual(st.uncertain.map((u) => u.id).sort(), ['lateral', 'marr']);
  assert.equal(st.output, 'F_n');
  assert.equal(await page.textContent('#sum-S'), '15');
  assert.equal(await page.textContent('#sum-Q'), '30');
  // settings beside the charts, with Run on screen at the bottom of the settings column
  const run = await page.evaluate(() => document.getElementById('run').getBoundingClientRect().toJSON());
  const [controls, charts] = await page.evaluate(() => ['controls', 'charts'].map((id) => document.getElementById(id).getBoundingClientRect().toJSON()));
  assert.ok(controls.right <= charts.left, 'settings beside the charts');
  assert.ok(run.top >= 0 && run.bottom <= 1000, `Run is on screen (${run.top}..${run.bottom})`);
  await page.screenshot({ path: path.join(artifacts, 'desktop.png'), fullPage: true });
  noErrors(page);
  await page.close();
});

test('window.wheelrail.run resolves to the summary of docs/MODEL.md §15', async () => {
  const page = await openPage(env.context, env.url);
  await ready(page);
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', output: 'mu_total', adaptive: false }));
  for (const k of ['S', 'Q', 'cond', 'elapsed_ms', 'output', 'mean_last', 'std_last', 'picture', 'pdf_error_max']) assert.ok(k in s, `summary has ${k}`);
  // the paper's surrogate alone: the summary says its picture states no error
  assert.equal(s.picture, 'paper');
  assert.equal(s.pdf_error_max, null);
  assert.equal(s.S, 5);
  assert.equal(s.Q, 15);
  assert.equal(s.output, 'mu_total');
  assert.ok(Number.isFinite(s.cond) && s.cond >= 1, `cond ${s.cond}`);
  assert.ok(Number.isFinite(s.mean_last) && Number.isFinite(s.std_last) && s.std_last >= 0);
  assert.ok(s.elapsed_ms > 0);
  await assertChartsDrawn(page);
  const st = await page.evaluate(() => window.wheelrail.getState());
  assert.equal(st.preset, 'marr');
  noErrors(page);
  await page.close();
});

test('the summary counts where the nominal run loses contact, as the CLI locates it', async () => {
  // the nominal run of marr is the default run, which `make web-fixtures` writes with the CLI
  const fixture = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../target/web-fixtures/simulate.json');
  const want = JSON.parse(fs.readFileSync(fixture, 'utf8')).contact_lost;
  assert.ok(want.length >= 1, 'the default run loses contact at least once');
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
  assert.deepEqual(s.contact_lost, want, 'the same located intervals as the CLI');
  assert.equal(s.contact_lost_count, want.length);
  assert.ok(s.off_rail.length >= 1, 'the stretches near loss of contact are there to shade');
  const box = await page.evaluate(() => [document.getElementById('sum-contact').textContent, document.getElementById('sum-contact').title]);
  assert.equal(box[0], `${want.length}×`);
  assert.match(box[1], /off the rail over \d/);
  noErrors(page);
  await page.close();
});

test('the URL reproduces the view in a new page', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  const s1 = await page.evaluate(() =>
    window.wheelrail.setState({ preset: 'a+b', uncertain: [{ id: 'a', delta: 0.3, alpha: 2 }, { id: 'b', delta: 0.4, alpha: 0 }], order: 3, seed: 7, bins: 12, output: 'mu_stick', fft: { series: 'z_w', t0: 1, t1: 3.5, window: 'rect' } }),
  );
  const state1 = await page.evaluate(() => window.wheelrail.getState());
  const url = page.url();
  assert.match(url, /bins=12/);
  assert.match(url, /adaptive=0/);
  const page2 = await openPage(env.context, url);
  await ready(page2);
  await waitDone(page2);
  const state2 = await page2.evaluate(() => window.wheelrail.getState());
  assert.deepEqual(state2, state1);
  assert.equal(await page2.inputValue('#bins'), '12');
  assert.equal(await page2.inputValue('#d-b'), '0.4');
  assert.equal(await page2.textContent('#sum-S'), String(s1.S));
  await assertChartsDrawn(page2);
  noErrors(page);
  noErrors(page2);
  await page.close();
  await page2.close();
});

test('bad input shows a message naming the field and the page keeps working', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  await page.fill('#bins', '0');
  await page.click('#run');
  await page.waitForSelector('#error:not([hidden])');
  assert.match(await page.textContent('#error'), /bins/);
  assert.equal(await page.getAttribute('#bins', 'aria-invalid'), 'true');
  const msg = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', points: 2 }).then(() => 'resolved', (e) => `${e instanceof Error}:${e.message}`));
  assert.match(msg, /^true:points/);
  const msg2 = await page.evaluate(() => window.wheelrail.run({ uncertain: [{ id: 'no_such_param', delta: 0.5 }] }).then(() => 'resolved', (e) => e.message));
  assert.match(msg2, /no_such_param/);
  await page.fill('#bins', '10');
  await page.click('#run');
  await waitDone(page);
  assert.equal(await page.isHidden('#error'), true);
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

test('Cancel stops a run and the page stays usable', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  await page.selectOption('#preset', 'marr+track_stiffness+sleeper_distance');
  await page.fill('#order', '5'); // 112 runs: long enough to cancel
  await page.click('#run');
  await page.waitForFunction(() => Number(document.getElementById('progress').value) >= 2);
  await page.click('#cancel');
  await page.waitForFunction(() => /^Cancelled/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
  // stopped, not finished: fewer runs done than the study's (no clock: a loaded machine is slow)
  const [, done, total] = (await page.textContent('#status')).match(/^Cancelled after (\d+) of (\d+) simulations/);
  assert.ok(Number(done) < Number(total), `cancelled after ${done} of ${total} runs`);
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
  assert.equal(s.Q, 15);
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

test('Monte Carlo check overlays the comparison; downloads work', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  await page.fill('#mc-runs', '20');
  await page.click('#mc-run');
  await page.waitForFunction(() => /direct runs/.test(document.getElementById('mc-result').textContent), null, { timeout: 60000 });
  assert.match(await page.textContent('#mc-result'), /Wasserstein-1/);
  await assertChartsDrawn(page, ['mc-plot']);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('[data-download=stats-csv]')]);
  const csv = await (await import('node:fs')).promises.readFile(await dl.path(), 'utf8');
  assert.match(csv.split('\n')[0], /^t,deterministic,mean,std,p05,p50,p95,loo_error,sobol_first:marr,sobol_total:marr$/);
  assert.equal(csv.trim().split('\n').length, 2102);
  const [dj] = await Promise.all([page.waitForEvent('download'), page.click('[data-download=json]')]);
  const whole = JSON.parse(await (await import('node:fs')).promises.readFile(await dj.path(), 'utf8'));
  assert.ok(whole.pce.mean.length === 2101 && whole.fft.freq.length > 10 && whole.state.preset === 'marr');
  noErrors(page);
  await page.close();
});

test('?embed=1 shows the charts with minimal chrome; phone layout', async () => {
  const page = await openPage(env.context);
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto(env.url + '?embed=1&preset=marr&u=marr:0.5:1');
  await ready(page);
  await waitDone(page);
  assert.equal(await page.isVisible('#controls'), false);
  assert.equal(await page.isVisible('#pdf-heatmap'), true);
  await assertChartsDrawn(page);
  await page.screenshot({ path: path.join(artifacts, 'embed-phone.png'), fullPage: true });
  const page2 = await openPage(env.context);
  await page2.setViewportSize({ width: 390, height: 844 });
  await page2.goto(env.url);
  await ready(page2);
  await waitDone(page2);
  const overflow = await page2.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 0, `no horizontal scrolling on a phone (${overflow}px)`);
  // results first: the heatmap above the settings, and Run on screen without scrolling
  const box = (id) => page2.evaluate((id) => document.getElementById(id).getBoundingClientRect().toJSON(), id);
  const [heat, controls, run] = [await box('pdf-heatmap'), await box('controls'), await box('run')];
  assert.ok(heat.top < controls.top, `heatmap (${heat.top}) before the settings (${controls.top})`);
  assert.ok(heat.top < 844, 'the heatmap starts on the first screen');
  assert.ok(run.top >= 0 && run.bottom <= 844, `Run is on screen (${run.top}..${run.bottom})`);
  // Run from the settings brings the charts into view
  await page2.click('.to-settings');
  await page2.selectOption('#preset', 'lateral');
  await page2.click('#run');
  await page2.waitForFunction(() => document.getElementById('charts').getBoundingClientRect().top <= 50);
  await waitDone(page2);
  await page2.screenshot({ path: path.join(artifacts, 'phone.png'), fullPage: true });
  noErrors(page);
  noErrors(page2);
  await page.close();
  await page2.close();
});

/** Records the main thread's long tasks (> 50 ms) from page load on. */
async function watchLongTasks(page) {
  await page.addInitScript(() => {
    window.__longtasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) window.__longtasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  });
}

test('the fit runs off the main thread: no long task while the surrogate is fitted', async () => {
  const page = await openPage(env.context);
  await watchLongTasks(page);
  await page.goto(env.url + PAPER);
  await ready(page);
  await waitDone(page);
  // 400 000 samples per time: a fit long enough that a main thread blocked by it would show
  // long tasks (docs/page-speed.md has its time)
  const r = await page.evaluate(async () => {
    const t0 = performance.now();
    let ticks = 0;
    let worst = 0;
    let last = performance.now();
    const timer = setInterval(() => {
      const now = performance.now();
      worst = Math.max(worst, now - last);
      last = now;
      ticks++;
    }, 20);
    const s = await window.wheelrail.run({ preset: 'marr', samples: 400000, adaptive: false });
    clearInterval(timer);
    await new Promise((res) => setTimeout(res, 100));
    const lt = window.__longtasks.filter((e) => e.start >= t0);
    return { fit_ms: s.fit_ms, ticks, worst, longest: lt.reduce((m, e) => Math.max(m, e.duration), 0) };
  });
  assert.ok(r.fit_ms > 300, `a long fit (${r.fit_ms} ms)`);
  // drawing the five charts is the main thread's largest job (~30 ms); the fit is not there
  assert.ok(r.longest < Math.max(250, r.fit_ms / 3), `longest main-thread task ${r.longest} ms during a ${r.fit_ms} ms fit`);
  assert.ok(r.worst < Math.max(300, r.fit_ms / 2), `a 20 ms timer was held up at most ${r.worst} ms (${r.ticks} ticks)`);
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

test('Cancel during the fit stops it; refit on another output works after it', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  await page.fill('#samples', '100000');
  await page.click('#run');
  await page.waitForFunction(() => /^Fitting/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
  assert.equal(await page.isDisabled('#cancel'), false, 'Cancel is live during the fit');
  // Cancel pressed in the page; every status from there to "Cancelled" recorded there: the fit's
  // result must never land (no "Done" on the way). No clock: a loaded machine makes any bound flaky.
  const seen = await page.evaluate(
    () =>
      new Promise((resolve) => {
        const status = document.getElementById('status');
        const texts = [];
        const observer = new MutationObserver(() => {
          texts.push(status.textContent);
          if (!/^Cancelled/.test(status.textContent)) return;
          observer.disconnect();
          resolve(texts);
        });
        observer.observe(status, { childList: true, characterData: true, subtree: true });
        document.getElementById('cancel').click();
      }),
  );
  assert.deepEqual(seen.filter((t) => /^Done/.test(t)), [], `the statuses after Cancel: ${seen.join(' | ')}`);
  assert.match(await page.textContent('#status'), /during the fit/);
  // the previous run is still the page's: refit it for another output
  await page.selectOption('#output', 'F_n');
  await page.waitForFunction(() => /^Done: refitted for F_n/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
  assert.equal((await page.evaluate(() => window.wheelrail.getState())).output, 'F_n');
  assert.match(page.url(), /output=F_n/);
  await assertChartsDrawn(page, CHART_IDS.concat(['loo-plot']));
  await page.fill('#samples', '5000');
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', output: 'mu_slip', adaptive: false }));
  assert.equal(s.output, 'mu_slip');
  noErrors(page);
  await page.close();
});

test('a refit can be cancelled, or replaced by choosing another output, and the page stays consistent', async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  // many samples, so that a refit takes long enough to interrupt
  await page.evaluate(() => window.wheelrail.run({ preset: 'marr', samples: 200000, adaptive: false }));
  await page.selectOption('#output', 'F_n');
  await page.waitForFunction(() => /^Fitting F_n/.test(document.getElementById('status').textContent));
  assert.equal(await page.isDisabled('#cancel'), false, 'Cancel is live during a refit');
  assert.equal(await page.isDisabled('#mc-run'), true, 'no Monte Carlo check while a refit holds the workers');
  await page.click('#cancel');
  await page.waitForFunction(() => /^(Cancelled the refit|Done: refitted)/.test(document.getElementById('status').textContent));
  const st = await page.evaluate(() => window.wheelrail.getState());
  assert.equal(await page.inputValue('#output'), st.output, 'the control shows what the charts show');
  // a second choice while a refit runs replaces it; the last choice wins
  await page.selectOption('#output', 'a');
  await page.waitForFunction(() => /^Fitting a /.test(document.getElementById('status').textContent));
  await page.selectOption('#output', 'b');
  await page.waitForFunction(() => /^Done: refitted for b /.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  assert.equal((await page.evaluate(() => window.wheelrail.getState())).output, 'b');
  assert.equal(await page.isDisabled('#mc-run'), false);
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

test('the explanation panel links into the model page, which renders docs/MODEL.md with section anchors and math', async () => {
  const page = await openPage(env.context, env.url);
  await ready(page);
  assert.equal(await page.getAttribute('#model-link', 'href'), 'model.html');
  assert.equal(await page.locator('.about a[href="model.html#s15"]').count(), 1, 'a link to section 15, the interfaces');
  const p = await openPage(env.context, env.url + 'model.html#s12');
  await p.waitForFunction(() => document.body.dataset.model === 'shown');
  for (let n = 1; n <= 16; n++) assert.equal(await p.locator(`h2#s${n}`).count(), 1, `section ${n} has the anchor #s${n}`);
  assert.match(await p.textContent('#s12'), /Polynomial chaos/);
  // the hash scrolled to its section
  assert.ok(await p.evaluate(() => Math.abs(document.getElementById('s12').getBoundingClientRect().top) < 50));
  // the TeX became MathML (offline: no request leaves the site), and the parameter table is there
  assert.ok((await p.locator('#model math').count()) > 20, 'the equations are MathML');
  assert.equal(await p.locator('#model .merror, #model [data-temml-error]').count(), 0, 'no TeX errors');
  assert.ok((await p.locator('#s2 ~ .table td code', { hasText: 'm_rail' }).count()) >= 1, 'the parameter table');
  assert.ok((await p.locator('#toc a[href="#s9"]').count()) === 1, 'contents link to each section');
  noErrors(p);
  await p.close();
  // a copy of the site without MODEL.md says what is missing instead of failing
  const none = await openPage(env.context);
  await none.route('**/MODEL.md', (r) => r.fulfill({ status: 404, body: 'not found' }));
  await none.goto(env.url + 'model.html');
  await none.waitForFunction(() => document.body.dataset.model === 'missing');
  assert.match(await none.textContent('#model'), /docs\/MODEL\.md/);
  await none.close();
  noErrors(page);
  await page.close();
});

test('an engine failure in the fit worker is reported, and the next run gets a fresh worker', async () => {
  const fs = await import('node:fs');
  const { www } = await import('./lib.mjs');
  const page = await openPage(env.context);
  // a fit worker whose first fit traps, as a panic in the engine would (dist/'s is bundled: its
  // quotes are esbuild's)
  const src = fs.readFileSync(path.join(www, 'fit-worker.js'), 'utf8').replace(
    /(['"])pdf-inputs\1\(\{ job, output, parts \}\) \{/,
    (head) => `${head}\n    if (!self.__trapped) { self.__trapped = true; throw new WebAssembly.RuntimeError('unreachable'); }`,
  );
  assert.ok(src.includes('__trapped'), 'patched the fit worker');
  let served = 0; // the first fit worker gets the patched script, its replacement the real one
  await page.route('**/fit-worker.js', (r) =>
    served++ === 0 ? r.fulfill({ contentType: 'text/javascript', headers: { 'cache-control': 'no-store' }, body: src }) : r.continue(),
  );
  await page.goto(env.url);
  await ready(page);
  await page.waitForFunction(() => /failed/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  // a trap without a panic is an allocation that failed: named, never the bare "unreachable"
  const said = await page.textContent('#error');
  assert.match(said, /^the study needs more memory than this browser gives a page: the fit ran out of memory at /);
  assert.doesNotMatch(said, /unreachable/);
  page.errors.length = 0;
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
  assert.equal(s.Q, 15);
  assert.equal(served, 2, 'a second fit worker was started');
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

// A study too large for the page's memory (t_end 60 s at 20 kHz: 1.2 million samples of 41 outputs
// a run, ~390 MB; the fit worker holds every run) used to reject with the wasm trap's bare
// "unreachable". Either the engine refuses it before it starts (its memory estimate), or the
// trapped worker names the failure and is replaced; the next run works either way.
test('a study that needs more memory than the page has is refused or named, never "unreachable", and the next run works', { timeout: 300000 }, async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  const msg = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false, set: { t_end: 60, sample_rate: 20000 } }).then(() => 'resolved', (e) => `${e instanceof Error}:${e.message}`));
  assert.doesNotMatch(msg, /unreachable/);
  // the page's own name for it, or the engine's refusal (which names the settings and the memory)
  assert.match(msg, /^true:(the study needs more memory than this browser gives a page: .* ran out of memory at [\d.]+ GB|.*(memory|GB|GiB))/, msg);
  assert.match(await page.textContent('#error'), /memory|GB|GiB/);
  assert.doesNotMatch(await page.textContent('#error'), /unreachable/);
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
  assert.equal(s.Q, 15);
  await assertChartsDrawn(page);
  noErrors(page);
  await page.close();
});

// A study too big for a worker with every output kept runs keeping only its own output (and the
// spectrum's series); the output menu then names an output it did not keep instead of refitting.
test('a study that fits only with its own output kept runs, and the menu names an output it did not keep', { timeout: 300000 }, async () => {
  const page = await openPage(env.context, env.url + PAPER);
  await ready(page);
  await waitDone(page);
  const s = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false, set: { t_end: 10, sample_rate: 20000 } }));
  assert.equal(s.output, 'mu_total');
  assert.ok(Number.isFinite(s.mean_last));
  await assertChartsDrawn(page);
  await page.selectOption('#output', 'F_n');
  await page.waitForFunction(() => /kept only/.test(document.getElementById('error').textContent), null, { timeout: 60000 });
  assert.match(await page.textContent('#error'), /this study kept only z_r and mu_total to fit in the page's memory; run it again for F_n/);
  assert.equal((await page.evaluate(() => window.wheelrail.getState())).output, 'mu_total', 'the charts still show mu_total');
  noErrors(page);
  await page.close();
});

// boot.js starts the load's first study on the pool's workers while the page's modules load; the
// page's own first run takes those simulations instead of running them again, and must give what
// a run from scratch gives. A link with a broken study runs nothing ahead and is still named.
test('the load\'s first run takes the simulations started at boot and equals a fresh run', { timeout: 120000 }, async () => {
  const page = await openPage(env.context, env.url + '?preset=marr&u=marr:0.5:1&seed=3');
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000 });
  const first = await page.evaluate(() => window.wheelrail.firstRun);
  assert.equal(first.boot_runs, first.Q + 1, 'every simulation of the first run came from boot');
  // the load's first picture (the default: the adaptive study, whose first picture is the paper's
  // method itself) equals the paper's method run from scratch
  assert.equal(first.picture, 'paper');
  const again = await page.evaluate(() => window.wheelrail.run({ preset: 'marr', seed: 3, adaptive: false }));
  assert.equal(again.boot_runs, 0);
  for (const k of ['mean_last', 'std_last', 'loo_max', 'cond']) assert.equal(first[k], again[k], k);
  await assertChartsDrawn(page);
  assert.deepEqual(page.errors, []);
  await page.close();

  const bad = await openPage(env.context, env.url + '?preset=marr&u=marr:5:1');
  await bad.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000 });
  assert.equal(await bad.evaluate(() => window.wheelrail.firstRun), null);
  assert.match(await bad.textContent('#error'), /delta/);
  const ok = await bad.evaluate(() => window.wheelrail.run({ preset: 'marr', adaptive: false }));
  assert.equal(ok.boot_runs, 0);
  await bad.close();
});
