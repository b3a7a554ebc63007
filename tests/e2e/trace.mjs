// Where a run's CPU goes, thread by thread (measured, not asserted):
//   node tests/e2e/trace.mjs            (after make web-build; PRESET=… RUNS=3 to change)
// Records a Chromium trace (DevTools protocol) of a few runs of a preset
// through window.wheelrail.run, writes it to tests/e2e/artifacts/trace.json
// (open it in chrome://tracing or ui.perfetto.dev), and prints, per run, the
// busy time of every thread from the run's start to its end. On two cores
// everything that is not a pool worker comes out of the simulations' time:
// this is how the page's frames, the browser's own work for it (autofill, the
// URL bar) and the fit worker were found to cost the workers 10–40 ms a run.
import fs from 'node:fs';
import path from 'node:path';
import { start, openPage, artifacts } from './lib.mjs';

const preset = process.env.PRESET || 'marr';
const runs = Number(process.env.RUNS || 3);
const env = await start();
try {
  const page = await openPage(env.context);
  await page.goto(env.url + '?preset=marr');
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  await page.evaluate((preset) => window.wheelrail.run({ preset }), preset); // warm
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
    }, { preset });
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
  console.log(`${preset}: ${runs} runs traced into ${path.relative(process.cwd(), file)}`);
  starts.forEach((a, k) => {
    const b = ends[k];
    const busy = {};
    for (const e of tasks) {
      const lo = Math.max(e.ts, a), hi = Math.min(e.ts + e.dur, b);
      if (hi <= lo) continue;
      const n = names[`${e.pid}:${e.tid}`] || `${e.pid}:${e.tid}`;
      busy[n] = (busy[n] || 0) + (hi - lo);
    }
    const rows = Object.entries(busy).filter(([, us]) => us >= 500).sort((x, y) => y[1] - x[1]);
    console.log(`  run ${k + 1}: ${((b - a) / 1000).toFixed(0)} ms (page's own figure ${marks[k].elapsed_ms.toFixed(0)} ms); busy ms per thread:`);
    console.log('    ' + rows.map(([n, us]) => `${n} ${(us / 1000).toFixed(1)}`).join(', '));
  });
} finally {
  await env.close();
}
