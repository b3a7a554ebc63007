// Where the page's first run after load goes, thread by thread (measured, not asserted):
//   node tests/e2e/trace-load.mjs       (after make web-build; URL='?preset=…' to change the view)
//   THROTTLE=4 node tests/e2e/trace-load.mjs   with Chromium's CPU throttling (a slow laptop)
// Records a Chromium trace from navigation to the end of the run the page starts by itself
// (wheelrail.firstRun), writes it to tests/e2e/artifacts/trace-load.json, and prints each
// thread's busy time from navigation to wheelrail.ready and from there to the first run's end,
// with the longest kinds of work per thread (wasm compilation, script, layout, ...).
import fs from 'node:fs';
import path from 'node:path';
import { start, openPage, artifacts } from './lib.mjs';

const query = process.env.URL || '?preset=marr&u=marr:0.5:1';
const env = await start();
try {
  const page = await openPage(env.context);
  await page.goto('about:blank');
  // a browser just launched starts its own pages (a "WebUI Top Renderer": the omnibox popup, found
  // taking ~380 ms of CPU during the page's first run): let it settle, as a browser already open
  // would be (SETTLE_MS=0 to see it)
  await new Promise((r) => setTimeout(r, Number(process.env.SETTLE_MS ?? 4000)));
  const cdp = await env.context.newCDPSession(page);
  if (Number(process.env.THROTTLE) > 1) await cdp.send('Emulation.setCPUThrottlingRate', { rate: Number(process.env.THROTTLE) });
  const events = [];
  cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
  const complete = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
  await cdp.send('Tracing.start', {
    traceConfig: {
      includedCategories: ['toplevel', 'blink.user_timing', 'devtools.timeline', 'v8', 'v8.wasm', 'disabled-by-default-v8.compile', 'blink', 'loading', 'cc', 'viz'],
      recordMode: 'recordAsMuchAsPossible',
    },
  });
  await page.goto(env.url + query);
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000 });
  const first = await page.evaluate(() => window.wheelrail.firstRun);
  const at = await page.evaluate(() => ({
    ready: window.wheelrail.interactive_at_ms,
    end: performance.getEntriesByName('wheelrail-first-run-end')[0]?.startTime,
    start: performance.getEntriesByName('wheelrail-first-run-start')[0]?.startTime,
    workers: window.wheelrail.workerStartup,
    marks: performance.getEntriesByType('mark').map((m) => `${m.name} ${m.startTime.toFixed(0)}`),
    res: performance.getEntriesByType('resource').filter((r) => /app.js|worker|wasm|wheelrail.js|style/.test(r.name)).map((r) => `${r.name.split('/').pop()} ${r.startTime.toFixed(0)}-${r.responseEnd.toFixed(0)}`),
    nav: ((n) => ({ dcl: n.domContentLoadedEventEnd, load: n.loadEventEnd, resp: n.responseEnd }))(performance.getEntriesByType('navigation')[0]),
  }));
  console.log(at.marks.join(', '));
  console.log(at.res.join(', '), JSON.stringify(at.nav));
  console.log('run start', at.start.toFixed(0), 'workers', JSON.stringify(at.workers, (k, v) => (typeof v === 'number' ? Math.round(v) : v)));
  await new Promise((r) => setTimeout(r, 200));
  await cdp.send('Tracing.end');
  await complete;
  fs.mkdirSync(artifacts, { recursive: true });
  const file = path.join(artifacts, 'trace-load.json');
  fs.writeFileSync(file, JSON.stringify({ traceEvents: events }));

  const names = {};
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') names[`${e.pid}:${e.tid}`] = e.args.name;
  const uses = {};
  for (const n of Object.values(names)) uses[n] = (uses[n] || 0) + 1;
  for (const [k, n] of Object.entries(names)) if (uses[n] > 1) names[k] = `${n} ${k.split(':')[1]}`;
  const mark = (n) => events.find((e) => e.name === n)?.ts;
  const spans = [
    ['navigation -> first run start (ready)', mark('wheelrail-first-run-start') - at.ready * 1000, mark('wheelrail-first-run-start')],
    ['first run', mark('wheelrail-first-run-start'), mark('wheelrail-first-run-end')],
  ];
  const tasks = events.filter((e) => e.ph === 'X' && e.dur > 0);
  const top = tasks.filter((e) => /toplevel/.test(e.cat));
  console.log(`first run after load: ${first && first.elapsed_ms.toFixed(0)} ms (simulations ${first && first.simulations_ms.toFixed(0)}, fit ${first && first.fit_ms.toFixed(0)}, draw ${first && first.draw_ms.toFixed(0)}, one run ${first && first.run_mean_ms.toFixed(0)} ms); ready ${at.ready.toFixed(0)} ms, done ${at.end.toFixed(0)} ms after navigation start; trace ${path.relative(process.cwd(), file)}`);
  for (const [label, a, b] of spans) {
    if (!(a && b)) {
      console.log(`  ${label}: marks missing`);
      continue;
    }
    const busy = {};
    const kinds = {};
    for (const e of top) {
      const lo = Math.max(e.ts, a), hi = Math.min(e.ts + e.dur, b);
      if (hi <= lo) continue;
      const n = names[`${e.pid}:${e.tid}`] || `${e.pid}:${e.tid}`;
      busy[n] = (busy[n] || 0) + (hi - lo);
    }
    for (const e of tasks) {
      if (/toplevel/.test(e.cat)) continue;
      const lo = Math.max(e.ts, a), hi = Math.min(e.ts + e.dur, b);
      if (hi <= lo) continue;
      const n = names[`${e.pid}:${e.tid}`] || `${e.pid}:${e.tid}`;
      (kinds[n] ||= {})[e.name] = (kinds[n][e.name] || 0) + (hi - lo);
    }
    console.log(`  ${label}: ${((b - a) / 1000).toFixed(0)} ms; busy ms per thread:`);
    const rows = Object.entries(busy).filter(([, us]) => us >= 1000).sort((x, y) => y[1] - x[1]);
    for (const [n, us] of rows) {
      const k = Object.entries(kinds[n] || {}).sort((x, y) => y[1] - x[1]).slice(0, 5);
      console.log(`    ${n} ${(us / 1000).toFixed(1)}: ${k.map(([m, v]) => `${m} ${(v / 1000).toFixed(1)}`).join(', ')}`);
    }
    // threads with work outside toplevel tasks (V8's compile threads)
    for (const [n, k] of Object.entries(kinds)) {
      if (busy[n]) continue;
      const t = Object.entries(k).sort((x, y) => y[1] - x[1]).slice(0, 4);
      const sum = t.reduce((s, [, v]) => s + v, 0);
      if (sum >= 1000) console.log(`    (${n}) ${t.map(([m, v]) => `${m} ${(v / 1000).toFixed(1)}`).join(', ')}`);
    }
  }
  // CPU (the trace's thread time) during the first run by role: on two shared cores, latency moves
  // with the machine's load, CPU much less
  const role = {};
  for (const e of events) {
    const u = e.args && e.args.data && e.args.data.url;
    const k = `${e.pid}:${e.tid}`;
    if (u && !role[k] && /DedicatedWorker/.test(names[k] || '')) {
      if (/\/worker\.js/.test(u)) role[k] = 'pool workers';
      else if (/fit-worker\.js/.test(u)) role[k] = 'fit worker';
      else if (/preview-worker\.js/.test(u)) role[k] = 'preview worker';
    }
  }
  const roleOf = (k) => role[k] || (/CrRendererMain/.test(names[k] || '') ? 'main thread' : /ThreadPoolForegroundWorker/.test(names[k] || '') ? 'background (wasm tier-up, parsing, raster)' : 'compositor and I/O');
  const [a, b] = spans[1].slice(1);
  if (a && b) {
    const cpu = {};
    const tierUp = events.filter((e) => e.name === 'wasm.ExecuteCompilationUnits' && e.ts < b && e.ts + e.dur > a).reduce((t, e) => t + (e.tdur ?? e.dur), 0);
    const page = events.find((e) => e.name === 'wheelrail-first-run-start').pid;
    for (const e of top) {
      if (!(e.ts >= a && e.ts < b) || e.pid !== page) continue;
      const r = roleOf(`${e.pid}:${e.tid}`);
      cpu[r] = (cpu[r] || 0) + (e.tdur ?? e.dur);
    }
    const total = Object.values(cpu).reduce((x, y) => x + y, 0);
    // and what other processes of the browser took meanwhile
    const ours = events.find((e) => e.name === 'wheelrail-first-run-start').pid;
    const pname = {};
    for (const e of events) if (e.ph === 'M' && e.name === 'process_name') pname[e.pid] = e.args.name;
    const other = {};
    for (const e of events) if (e.ph === 'X' && /toplevel/.test(e.cat) && e.ts >= a && e.ts < b && e.pid !== ours) other[pname[e.pid] || e.pid] = (other[pname[e.pid] || e.pid] || 0) + (e.tdur ?? e.dur);
    console.log(`  CPU of the browser's other processes meanwhile: ` + Object.entries(other).sort((x, y) => y[1] - x[1]).map(([n, us]) => `${n} ${(us / 1000).toFixed(0)}`).join(', '));
    console.log(`  CPU of the page's process during the first run (tasks that began in it): ${(total / 1000).toFixed(0)} ms in all; ` + Object.entries(cpu).sort((x, y) => y[1] - x[1]).map(([r, us]) => `${r} ${(us / 1000).toFixed(0)}`).join(', ') + `; of which wasm tier-up compiling ${(tierUp / 1000).toFixed(0)}`);
  }
  if (page.errors.length) console.log('  console errors:', page.errors);
} finally {
  await env.close();
}
