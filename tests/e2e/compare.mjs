// Compares the page's speed between two builds, as a ratio (measured, not asserted):
//   node tests/e2e/compare.mjs OLD_WWW NEW_WWW        (or: make web-compare OLD=dir [NEW=www])
//   PRESET=marr+track_stiffness+sleeper_distance ROUNDS=5 node tests/e2e/compare.mjs OLD NEW
//   ADAPTIVE=1 PRESET=sleeper_distance ROUNDS=3 node tests/e2e/compare.mjs OLD NEW   (adaptive studies)
// One headless chromium with one page per build; runs of the preset through
// window.wheelrail.run alternate between the two pages, so both see the same
// load from the rest of the machine. Absolute times on a noisy 2-core VM move
// by ±20 % from minute to minute; the ratio of two medians taken side by side
// moves much less. A build directory is a www/ with its pkg/ (copy www/ after
// `make web-build` at the commit to compare against).
//   FIRST=1 node tests/e2e/compare.mjs OLD NEW   the load's own first run instead: alternating loads
// of `?preset=marr&u=marr:0.5:1`, each in a fresh browser context (empty caches: a first visit),
// timing the first computed study (wheelrail.firstRun: with the adaptive default, the paper's
// picture before the refinement), navigation start -> its end (done_ms, the mark
// wheelrail-first-run-end), and beside it the first heatmap drawn (picture_ms:
// wheelrail.firstPicture, the build-time picture where the page draws one; a build without it:
// its first computed study).
//   THROTTLE=4 FIRST=1 node tests/e2e/compare.mjs OLD NEW   the same with Chromium's CPU throttling
// (CDP Emulation.setCPUThrottlingRate, set on each page before its goto): a slow laptop's main thread.
//   QUERY='?preset=marr&seed=2' FIRST=1 node tests/e2e/compare.mjs OLD NEW   another link's first visit
// (a view other than the default's: no build-time picture).
// FIRST also gives cpu_ms, the CPU the browser (every process of it, from /proc) spent from the
// goto to the first picture: the work itself, which moves less with the machine's load than the wall
// clock; main_cpu_ms the page's main thread's CPU until then (CDP Performance.getMetrics' ThreadTime),
// layout_ms and script_ms the time its tasks spent in style and layout, and in scripts.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';
import { ARGS, CHROMIUM } from './lib.mjs';

const roots = process.argv.slice(2, 4).map((r) => path.resolve(r));
if (roots.length !== 2 || !roots.every((r) => fs.existsSync(path.join(r, 'pkg', 'wheelrail_bg.wasm')))) {
  console.error('usage: node tests/e2e/compare.mjs OLD_WWW NEW_WWW (each a www/ with a built pkg/)');
  process.exit(2);
}
const preset = process.env.PRESET || 'marr';
// ADAPTIVE=1: the adaptive study of the preset at its defaults (e.g. PRESET=sleeper_distance)
const adaptive = !!process.env.ADAPTIVE;
// (the paper's method said explicitly: the page's default is the adaptive study, a build before
// that read `adaptive: false` as its default)
const config = adaptive ? { preset, adaptive: true } : { preset, adaptive: false };
const rounds = Number(process.env.ROUNDS || 9);
const throttle = Number(process.env.THROTTLE || 1);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
if (process.env.FIRST) {
  await compareFirstRuns();
  process.exit(0);
}
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-compare-'));
const context = await chromium.launchPersistentContext(dir, { executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width: 1400, height: 1000 } });
const servers = await Promise.all(roots.map((root) => serve({ root, port: 0 })));
try {
  const pages = [];
  for (const s of servers) {
    const page = await context.newPage();
    await page.goto(s.url + '?preset=marr');
    await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
    await page.evaluate((config) => window.wheelrail.run(config), config); // warm
    pages.push(page);
  }
  const runs = roots.map(() => []);
  for (let k = 0; k < rounds; k++) {
    for (let i = 0; i < pages.length; i++) {
      await pages[i].bringToFront();
      runs[i].push(await pages[i].evaluate((config) => window.wheelrail.run(config), config));
    }
  }
  const fields = ['elapsed_ms', 'simulations_ms', 'run_mean_ms', 'fit_ms', 'draw_ms', ...(adaptive ? ['begin_ms', 'runs_ms', 'feed_ms', 'next_ms', 'finish_ms'] : [])];
  const med = runs.map((r) => Object.fromEntries(fields.map((f) => [f, median(r.map((s) => s[f]))])));
  console.log(`${preset}${adaptive ? ' adaptive' : ''}, ${rounds} alternating runs per build (medians; load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')})`);
  for (const f of fields) {
    const [a, b] = med.map((m) => m[f]);
    // the minimum too: on a loaded machine the run least disturbed by the other processes
    const [p, q] = runs.map((r) => Math.min(...r.map((s) => s[f])));
    console.log(`  ${f.padEnd(15)} ${a.toFixed(1).padStart(8)} -> ${b.toFixed(1).padStart(8)}   (× ${(b / a).toFixed(3)})   min ${p.toFixed(1)} -> ${q.toFixed(1)} (× ${(q / p).toFixed(3)})`);
  }
  runs.forEach((r, i) => console.log(`  ${i ? 'new' : 'old'} ${roots[i]}: ${r.map((s) => s.elapsed_ms.toFixed(0)).join(' ')}`));
} finally {
  await context.close();
  for (const s of servers) await s.close();
  fs.rmSync(dir, { recursive: true, force: true });
}

/** CPU seconds by process (pid -> s) of this script's descendants: the browser and its processes. */
function browserCpu() {
  const stat = new Map();
  for (const pid of fs.readdirSync('/proc').filter((p) => /^\d+$/.test(p))) {
    try {
      const s = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
      const f = s.slice(s.lastIndexOf(')') + 2).split(' ');
      stat.set(pid, { ppid: f[1], cpu: (Number(f[11]) + Number(f[12])) / 100 }); // USER_HZ ticks
    } catch {
      // the process ended meanwhile
    }
  }
  const mine = new Set([String(process.pid)]);
  for (let grew = true; grew; ) {
    grew = false;
    for (const [pid, s] of stat) if (!mine.has(pid) && mine.has(s.ppid)) (mine.add(pid), (grew = true));
  }
  mine.delete(String(process.pid));
  return new Map([...mine].map((pid) => [pid, stat.get(pid).cpu]));
}

/** CPU ms spent since `before` (a browserCpu()) by the processes alive now. */
function cpuSince(before) {
  return [...browserCpu()].reduce((a, [pid, cpu]) => a + (cpu - (before.get(pid) || 0)) * 1000, 0);
}

/** The load's first run of each build, alternating, each load a fresh context (a first visit). */
async function compareFirstRuns() {
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
  const servers = await Promise.all(roots.map((root) => serve({ root, port: 0 })));
  // the browser's own start-up pages (see measure.mjs) settle first
  await new Promise((r) => setTimeout(r, 4000));
  try {
    const loads = roots.map(() => []);
    for (let k = 0; k < rounds; k++) {
      for (let i = 0; i < roots.length; i++) {
        const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
        const page = await context.newPage();
        const cdp = await context.newCDPSession(page);
        if (throttle > 1) await cdp.send('Emulation.setCPUThrottlingRate', { rate: throttle });
        await cdp.send('Performance.enable');
        const cpu0 = browserCpu();
        await page.goto(servers[i].url + (process.env.QUERY ?? '?preset=marr&u=marr:0.5:1'));
        await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000, polling: 50 });
        const load = await page.evaluate(async () => {
          const s = await window.wheelrail.firstRun;
          const done_ms = performance.getEntriesByName('wheelrail-first-run-end')[0].startTime;
          const p = window.wheelrail.firstPicture ? await window.wheelrail.firstPicture : null;
          return { done_ms, picture_ms: p ? p.ms : done_ms, source: p ? p.source : 'engine', ready_ms: window.wheelrail.interactive_at_ms, elapsed_ms: s.elapsed_ms };
        });
        const cpu_ms = cpuSince(cpu0);
        const m = Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((x) => [x.name, x.value]));
        // the page's main thread: its CPU, and the time its tasks spent in style and layout
        loads[i].push({ ...load, cpu_ms, main_cpu_ms: m.ThreadTime * 1000, layout_ms: (m.LayoutDuration + m.RecalcStyleDuration) * 1000, script_ms: m.ScriptDuration * 1000 });
        await context.close();
      }
    }
    console.log(`the load's first run (marr), ${rounds} alternating first visits per build${throttle > 1 ? `, CPU throttled ${throttle}×` : ''} (medians; load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')})`);
    for (const f of ['elapsed_ms', 'ready_ms', 'picture_ms', 'done_ms', 'cpu_ms', 'main_cpu_ms', 'layout_ms', 'script_ms']) {
      const [a, b] = loads.map((l) => median(l.map((x) => x[f])));
      console.log(`  ${f.padEnd(15)} ${a.toFixed(0).padStart(8)} -> ${b.toFixed(0).padStart(8)}   (× ${(b / a).toFixed(3)})`);
    }
    loads.forEach((l, i) => console.log(`  ${i ? 'new' : 'old'} ${roots[i]}: ready ${l.map((x) => x.ready_ms.toFixed(0)).join(' ')}; first picture ${l.map((x) => `${x.picture_ms.toFixed(0)}${x.source === 'build' ? 'b' : ''}`).join(' ')}; computed study ${l.map((x) => x.done_ms.toFixed(0)).join(' ')}`));
    console.log('  (picture_ms: the first heatmap, b where it was the build-time picture; done_ms: the first computed study drawn)');
  } finally {
    await browser.close();
    for (const s of servers) await s.close();
  }
}
