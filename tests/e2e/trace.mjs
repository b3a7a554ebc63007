// Where a run's CPU goes, thread by thread (measured, not asserted):
//   node tests/e2e/trace.mjs            (after make web-build; PRESET=… RUNS=3 to change)
//   ADAPTIVE=1 PRESET=sleeper_distance RUNS=1 node tests/e2e/trace.mjs   (an adaptive study)
// Records a Chromium trace (DevTools protocol) of a few runs of a preset
// through window.wheelrail.run, writes it to tests/e2e/artifacts/trace.json
// (open it in chrome://tracing or ui.perfetto.dev), and prints, per run, the
// busy time of every thread from the run's start to its end. On two cores
// everything that is not a pool worker comes out of the simulations' time:
// this is how the page's frames, the browser's own work for it (autofill, the
// URL bar) and the fit worker were found to cost the workers 10–40 ms a run.
// Also per run: each thread's CPU (the trace's thread time; on a loaded machine
// the busy time above counts the waits for a core too), and the main thread's
// tasks over 20 ms with what they ran (a long task's source).
import fs from 'node:fs';
import path from 'node:path';
import { start, openPage, artifacts } from './lib.mjs';

const preset = process.env.PRESET || 'marr';
const runs = Number(process.env.RUNS || 3);
const config = process.env.ADAPTIVE ? { preset, adaptive: true } : { preset, adaptive: false }; // the page's default is adaptive
const env = await start();
try {
  const page = await openPage(env.context);
  await page.goto(env.url + '?preset=marr');
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  await page.evaluate((config) => window.wheelrail.run(config), config); // warm
  const cdp = await env.context.newCDPSession(page);
  const events = [];
  cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
  const complete = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
  await cdp.send('Tracing.start', {
    traceConfig: { includedCategories: ['toplevel', 'blink.user_timing', 'devtools.timeline', 'v8', 'blink', 'cc', 'viz'], recordMode: 'recordAsMuchAsPossible' },
  });
  const marks = [];
  for (let k = 0; k < runs; k++) {
    await new Promise((r) => setTimeout(r, 300)); // apart, so each run's threads are its own
    // marks of the run's start and end, which the trace carries in its own clock (µs)
    const s = await page.evaluate(async (config) => {
      performance.mark('wheelrail-run-start');
      const s = await window.wheelrail.run(config);
      performance.mark('wheelrail-run-end');
      return s;
    }, config);
    marks.push(s);
  }
  await cdp.send('Tracing.end');
  await complete;
  fs.mkdirSync(artifacts, { recursive: true });
  const file = path.join(artifacts, 'trace.json');
  fs.writeFileSync(file, JSON.stringify({ traceEvents: events }));

  // thread names, with the thread id where several threads share one (the three workers)
  const names = {};
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') names[`${e.pid}:${e.tid}`] = e.args.name;
  const uses = {};
  for (const n of Object.values(names)) uses[n] = (uses[n] || 0) + 1;
  for (const [k, n] of Object.entries(names)) if (uses[n] > 1) names[k] = `${n} ${k.split(':')[1]}`;
  const starts = events.filter((e) => e.name === 'wheelrail-run-start').map((e) => e.ts).sort((a, b) => a - b);
  const ends = events.filter((e) => e.name === 'wheelrail-run-end').map((e) => e.ts).sort((a, b) => a - b);
  const tasks = events.filter((e) => e.ph === 'X' && e.dur > 0 && /toplevel/.test(e.cat));
  const cpuRuns = [];
  console.log(`${preset}${process.env.ADAPTIVE ? ' adaptive' : ''}: ${runs} runs traced into ${path.relative(process.cwd(), file)}`);
  starts.forEach((a, k) => {
    const b = ends[k];
    const busy = {};
    const cpu = {};
    for (const e of tasks) {
      const lo = Math.max(e.ts, a), hi = Math.min(e.ts + e.dur, b);
      if (hi <= lo) continue;
      const n = names[`${e.pid}:${e.tid}`] || `${e.pid}:${e.tid}`;
      busy[n] = (busy[n] || 0) + (hi - lo);
      cpu[n] = (cpu[n] || 0) + ((e.tdur ?? e.dur) * (hi - lo)) / e.dur;
    }
    const rows = Object.entries(busy).filter(([, us]) => us >= 500).sort((x, y) => y[1] - x[1]);
    cpuRuns.push(cpu);
    console.log(`  run ${k + 1}: ${((b - a) / 1000).toFixed(0)} ms (page's own figure ${marks[k].elapsed_ms.toFixed(0)} ms); busy ms per thread (CPU ms):`);
    console.log('    ' + rows.map(([n, us]) => `${n} ${(us / 1000).toFixed(1)} (${(cpu[n] / 1000).toFixed(1)})`).join(', '));
    // the main thread's long tasks: what ran in them (the functions called, the frame's phases)
    const main = Object.keys(names).find((key) => /CrRendererMain/.test(names[key]) && tasks.some((e) => `${e.pid}:${e.tid}` === key && e.ts >= a && e.ts < b));
    for (const t of tasks.filter((e) => `${e.pid}:${e.tid}` === main && e.ts >= a && e.ts < b && e.dur >= 20000)) {
      const inside = events.filter((e) => e.ph === 'X' && e.pid === t.pid && e.tid === t.tid && e !== t && e.ts >= t.ts && e.ts < t.ts + t.dur && e.dur >= 2000);
      const what = inside.map((e) => `${e.name}${e.args?.data?.functionName ? `(${e.args.data.functionName})` : ''} ${(e.dur / 1000).toFixed(1)}`);
      console.log(`    main-thread task at +${((t.ts - a) / 1000).toFixed(0)} ms: ${(t.dur / 1000).toFixed(1)} ms (CPU ${((t.tdur ?? t.dur) / 1000).toFixed(1)}): ${[...new Set(what)].slice(0, 8).join(', ')}`);
    }
  });
  // the page's CPU per run by role, medians over the runs (comparable between builds on a loaded
  // machine, where wall times move with the load): WHEELRAIL_WWW=old node tests/e2e/trace.mjs
  const roleOf = (n) =>
    /DedicatedWorker/.test(n) ? 'workers' : /CrRendererMain/.test(n) ? 'main' : /Compositor|Viz|Raster|TileWorker/.test(n) ? 'compositor+display' : /ThreadPoolForeground/.test(n) ? 'background (wasm tier-up, raster)' : 'other';
  const byRole = cpuRuns.map((cpu) => Object.entries(cpu).reduce((r, [n, us]) => ((r[roleOf(n)] = (r[roleOf(n)] || 0) + us), r), {}));
  const roles = [...new Set(byRole.flatMap(Object.keys))];
  const median = (xs) => [...xs].sort((x, y) => x - y)[Math.floor(xs.length / 2)];
  const total = median(byRole.map((r) => Object.values(r).reduce((x, y) => x + y, 0)));
  console.log(`  CPU per run (median ms): all ${(total / 1000).toFixed(0)}; ` + roles.map((r) => `${r} ${(median(byRole.map((x) => x[r] || 0)) / 1000).toFixed(1)}`).join(', '));
} finally {
  await env.close();
}
