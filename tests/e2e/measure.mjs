// Prints the page's speed and size figures (measured, not asserted):
//   node tests/e2e/measure.mjs      (after make web-build; or: make web-measure)
//   WHEELRAIL_WWW=/other/www node tests/e2e/measure.mjs   (another build, for before/after)
// - interactive: navigation start -> window.wheelrail.ready resolved
// - the first run after load: the study the page runs by itself (wheelrail.firstRun), its parts,
//   and when the pool's workers were ready
// - marr: wheelrail.run({preset: 'marr', adaptive: false}) elapsed_ms, the median of 7 warm runs (the machine is noisy)
// - three parameters: marr+track_stiffness+sleeper_distance (70 runs), elapsed and first heatmap
// - the main thread's longest task during each run (PerformanceObserver 'longtask': tasks > 50 ms)
// - live preview: one preview (run in its worker + draw), and redraws per second sustained while
//   the marr slider is dragged across and back twice in 4 s (a move every animation frame)
// - gallery: a one-parameter case's card (4.26, marr) drawn after it scrolls into view, and every
//   figure drawn (Draw every figure), each on a fresh page
// - adaptive: wheelrail.run({preset, adaptive: true}) for marr and sleeper_distance (the defaults:
//   target 0.05, budget 1000), its runs, where the time went, the longest main-thread task
// - the release .wasm, raw and gzipped
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { start, openPage, www } from './lib.mjs';

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const ms = (xs) => xs.map((x) => (x === undefined || x === null ? '–' : x.toFixed(0))).join(', ');
const wasm = fs.readFileSync(path.join(www, 'pkg', 'wheelrail_bg.wasm'));
const gz = zlib.gzipSync(wasm, { level: 9 }).length;
const env = await start();
try {
  const page = await openPage(env.context);
  await page.addInitScript(() => {
    window.__longtasks = [];
    try {
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) window.__longtasks.push({ start: e.startTime, duration: e.duration });
      }).observe({ type: 'longtask', buffered: true });
    } catch {
      window.__longtasks = null; // not supported
    }
  });
  // a browser just launched runs its own pages for a few seconds (a "WebUI Top Renderer", found
  // taking ~380 ms of CPU during the page's first run): measure the load as in a browser already open
  await new Promise((r) => setTimeout(r, 4000));
  await page.goto(env.url + '?preset=marr&u=marr:0.5:1');
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.interactive_at_ms);
  const interactive = await page.evaluate(() => window.wheelrail.ready.then(() => window.wheelrail.interactive_at_ms));
  // the load's own run (cold: workers just started, the engine's code not yet optimised), then warm
  // runs; with the adaptive default its first picture is wheelrail.firstRun, and its refinement
  // ends with "Done" too
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 120000 });
  const first = await page.evaluate(async () => {
    // a build before wheelrail.firstRun: the figure its status line gives (10 ms steps)
    const s = (await window.wheelrail.firstRun) || { elapsed_ms: 1000 * Number(/in ([0-9.]+) s/.exec(document.getElementById('status').textContent)[1]) };
    const at = (name) => performance.getEntriesByName(name)[0]?.startTime;
    const start = at('wheelrail-first-run-start');
    // each pool worker ready, ms after the run started (negative: before)
    const workers = (window.wheelrail.workerStartup || []).map((w) => w.ready - start);
    return { ...s, start_at_ms: start, end_at_ms: at('wheelrail-first-run-end'), workers_ready_ms: workers };
  });
  // the adaptive default's refinement of that first picture (a build before it: none)
  const refinedFirst = await page.evaluate(() => window.wheelrail.firstRefined || null);
  const run = (config) =>
    page.evaluate(async (config) => {
      const t0 = performance.now();
      const s = await window.wheelrail.run(config);
      const t1 = performance.now();
      await new Promise((r) => setTimeout(r, 100)); // long tasks are reported after they end
      const lt = window.__longtasks && window.__longtasks.filter((e) => e.start >= t0 - 1 && e.start <= t1);
      s.longest_task_ms = lt ? lt.reduce((m, e) => Math.max(m, e.duration), 0) : null;
      s.long_tasks = lt ? lt.length : null;
      return s;
    }, config);
  const marr = [];
  // the paper's method, said explicitly: the page's default is the adaptive study
  for (let k = 0; k < 7; k++) marr.push(await run({ preset: 'marr', adaptive: false }));
  const three = [];
  for (let k = 0; k < 3; k++) three.push(await run({ preset: 'marr+track_stiffness+sleeper_distance', adaptive: false }));
  const adaptive = [];
  for (const preset of ['marr', 'sleeper_distance']) adaptive.push({ preset, ...(await run({ preset, adaptive: true })) });
  const loadRun = await page.evaluate(() => performance.getEntriesByType('navigation')[0].duration);
  // live preview: single runs, then a scripted drag
  const previews = [];
  for (let k = 0; k < 7; k++) previews.push(await page.evaluate((k) => window.wheelrail.preview({ set: { marr: 2e-5 * (1 + k / 10) } }), k));
  // the drag is scripted inside the page (a slider position and its input event every animation
  // frame, as a hand moving the mouse gives): driving the mouse from here would measure the
  // driver's round trips instead
  const drag = await page.evaluate(async () => {
    const slider = document.getElementById('s-marr');
    const draws0 = window.wheelrail.previewDraws;
    const t0 = performance.now();
    let moves = 0;
    while (performance.now() - t0 < 4000) {
      await new Promise((r) => requestAnimationFrame(r));
      const f = 0.5 - 0.5 * Math.cos((2 * Math.PI * (performance.now() - t0)) / 2000); // across and back, twice
      slider.value = String(Math.round(f * Number(slider.max)));
      slider.dispatchEvent(new Event('input', { bubbles: true }));
      moves += 1;
    }
    const s = (performance.now() - t0) / 1000;
    return { s, moves, draws: window.wheelrail.previewDraws - draws0 };
  });
  const dragS = drag.s;
  const draws = drag.draws;
  const MOVES = drag.moves - 1;
  const w = three[0].workers;
  // the gallery, cold each time (a fresh page: no case computed yet)
  const gpage = await openPage(env.context, env.url + 'gallery.html');
  await gpage.evaluate(() => window.wheelrailGallery.ready);
  const cardMs = await gpage.evaluate(async () => {
    const c = document.querySelector('[data-figure="4.26"]');
    const t0 = performance.now();
    c.scrollIntoView();
    while (c.dataset.drawn !== 'true') await new Promise((r) => setTimeout(r, 5));
    return performance.now() - t0;
  });
  await gpage.close();
  const apage = await openPage(env.context, env.url + 'gallery.html');
  await apage.evaluate(() => window.wheelrailGallery.ready);
  const allMs = await apage.evaluate(async () => {
    const t0 = performance.now();
    for (const f of window.wheelrailGallery.figures()) await window.wheelrailGallery.render(f.id);
    return performance.now() - t0;
  });
  const galleryErrors = apage.errors;
  await apage.close();
  console.log(`wheelrail page figures (headless chromium, this machine: ${os.cpus().length} cores, load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')})`);
  console.log(`  serving ${www}`);
  console.log(`  page interactive (wheelrail.ready)        ${interactive.toFixed(0)} ms after navigation start   (target < 1000 ms)`);
  console.log(`  navigation (load event)                   ${loadRun.toFixed(0)} ms`);
  console.log(`  first run after load (marr)               ${first.elapsed_ms.toFixed(0)} ms   (target ≤ 400 ms; warm: the median below)`);
  if (first.simulations_ms !== undefined) {
  console.log(`    page ready at ${first.start_at_ms.toFixed(0)} ms, the run done at ${first.end_at_ms.toFixed(0)} ms after navigation start; pool workers ready ${ms(first.workers_ready_ms)} ms after the run began; ${first.boot_runs} of its ${first.Q + 1} simulations started at boot`);
  console.log(`    simulations all in after ${first.simulations_ms.toFixed(0)} ms (one run ${first.run_mean_ms.toFixed(0)} ms in its worker), fit ${first.fit_ms.toFixed(0)} ms (inputs ${first.inputs_ms.toFixed(0)}, PDF parts ${first.parts_ms.toFixed(0)}, finish ${first.finish_ms.toFixed(0)}), drawing ${first.draw_ms.toFixed(0)} ms`);
  }
  if (refinedFirst) console.log(`    then refined (the adaptive default): ${refinedFirst.runs} runs, done ${refinedFirst.elapsed_ms.toFixed(0)} ms after the run began, largest stated error ${refinedFirst.pdf_error_max}`);
  console.log(`  marr preset, 15 runs + fit                ${median(marr.map((s) => s.elapsed_ms)).toFixed(0)} ms median of ${marr.length} (${ms(marr.map((s) => s.elapsed_ms))})   (target < 300 ms)`);
  console.log(`  marr+track_stiffness+sleeper_distance, 70 runs + fit on ${w} workers: ${ms(three.map((s) => s.elapsed_ms))} ms   (target < 1500 ms)`);
  console.log(`    of which fit ${ms(three.map((s) => s.fit_ms))} ms, drawing ${ms(three.map((s) => s.draw_ms))} ms; marr fit ${ms(marr.map((s) => s.fit_ms))} ms`);
  console.log(`    marr fit: inputs ${ms(marr.map((s) => s.inputs_ms))} ms, PDF parts on the pool ${ms(marr.map((s) => s.parts_ms))} ms, finish ${ms(marr.map((s) => s.finish_ms))} ms; drawing ${ms(marr.map((s) => s.draw_ms))} ms`);
  console.log(`    simulations all in after ${ms(three.map((s) => s.simulations_ms))} ms (one run ${ms(three.map((s) => s.run_mean_ms))} ms in its worker); marr ${ms(marr.map((s) => s.simulations_ms))} ms (one run ${ms(marr.map((s) => s.run_mean_ms))} ms)`);
  console.log(`    first heatmap after Run                 ${ms(three.map((s) => s.first_picture_ms))} ms   (target < 150 ms)`);
  console.log(`  main thread's longest task during a run   marr ${ms(marr.map((s) => s.longest_task_ms))} ms; 70 runs ${ms(three.map((s) => s.longest_task_ms))} ms (tasks > 50 ms: ${ms(three.map((s) => s.long_tasks))})`);
  console.log(`  live preview, one run + draw              ${ms(previews.map((p) => p.elapsed_ms))} ms (run in its worker ${ms(previews.map((p) => p.run_ms))} ms, draw ${ms(previews.map((p) => p.draw_ms))} ms, ${previews[0].steps} steps)`);
  console.log(`  live preview during a drag                ${(draws / dragS).toFixed(1)} redraws/s (${draws} in ${dragS.toFixed(1)} s of ${MOVES + 1} slider moves)   (target >= 30/s, 60 with a faster integrator)`);
  console.log(`  gallery: marr card (4.26) drawn           ${cardMs.toFixed(0)} ms after it scrolled into view   (target <= 1000 ms)`);
  console.log(`  gallery: every figure (77) drawn          ${(allMs / 1000).toFixed(1)} s   (target <= 30 s)${galleryErrors.length ? ` errors: ${galleryErrors}` : ''}`);
  for (const a of adaptive) {
    console.log(`  adaptive ${a.preset}: ${a.runs} runs in ${(a.elapsed_ms / 1000).toFixed(1)} s, largest stated error ${a.pdf_error_max.toFixed(4)}, rounds ${a.rounds.join('+')}   (sleeper_distance target <= 6 s)`);
    console.log(`    fresh runs ${(a.runs_ms / 1000).toFixed(1)} s (one ${a.run_mean_ms.toFixed(0)} ms), feeds ${(a.feed_ms / 1000).toFixed(1)} s, refits ${(a.next_ms / 1000).toFixed(1)} s, report ${(a.finish_ms / 1000).toFixed(1)} s; longest main-thread task ${ms([a.longest_task_ms])} ms`);
    if (a.ahead_runs !== undefined) console.log(`    run ahead during the feeds: ${a.ahead_runs} runs, ${a.ahead_used} of them taken by a batch (the fresh runs' time above is what the batches still waited for)`);
  }
  console.log(`  wheelrail_bg.wasm                         ${(wasm.length / 1024).toFixed(0)} KiB raw, ${(gz / 1024).toFixed(0)} KiB gzipped   (target < 600 KB gzipped)`);
  console.log(
    `  JSON: ${JSON.stringify({
      interactive_ms: interactive,
      first_run: { elapsed_ms: first.elapsed_ms, boot_runs: first.boot_runs, simulations_ms: first.simulations_ms, run_mean_ms: first.run_mean_ms, fit_ms: first.fit_ms, draw_ms: first.draw_ms, start_at_ms: first.start_at_ms, workers_ready_ms: first.workers_ready_ms },
      marr_ms: marr.map((s) => s.elapsed_ms),
      three_ms: three.map((s) => s.elapsed_ms),
      first_picture_ms: three.map((s) => s.first_picture_ms),
      longest_task_ms: { marr: marr.map((s) => s.longest_task_ms), three: three.map((s) => s.longest_task_ms) },
      workers: w,
      preview_ms: previews.map((p) => p.elapsed_ms),
      preview_redraws_per_s: draws / dragS,
      gallery_card_ms: cardMs,
      gallery_all_ms: allMs,
      adaptive: adaptive.map((a) => ({ preset: a.preset, runs: a.runs, elapsed_ms: a.elapsed_ms, runs_ms: a.runs_ms, feed_ms: a.feed_ms, next_ms: a.next_ms, finish_ms: a.finish_ms, ahead_runs: a.ahead_runs, ahead_used: a.ahead_used })),
      wasm_bytes: wasm.length,
      wasm_gzip_bytes: gz,
    })}`,
  );
  if (page.errors.length) console.log('  console errors:', page.errors);
} finally {
  await env.close();
}
