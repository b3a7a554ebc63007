// Measures (not a test) a docs page with five embedded figures, in headless Chromium:
//   node tests/e2e/measure-embeds.mjs [ROUNDS]
//     WHEELRAIL_WWW   the build with embed-loader.js (default: dist/)
//     WHEELRAIL_PLAIN the build whose page the plain iframes show (default: the same build)
// Two host pages of another origin, the same five figures (the four of
// tests/e2e/embedding/host.html and one more PDF), in a 1000×900 viewport (two figures visible):
// - loader: the figures as data-wheelrail elements and embed-loader.js;
// - plain:  five iframes of the page (the README's form: loading=lazy, a resize listener).
// For each: the browser's CPU time (every process of this browser, from /proc) until the first
// figure is drawn and until the last visible one is, those wall-clock times, and the dedicated
// workers alive over time (CDP Target.getTargets). A figure is drawn when its frame's status says
// "Done". The variants alternate, ROUNDS (default 2) times each.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';
import { here, CHROMIUM, ARGS } from './lib.mjs';

const root = path.resolve(here, '../..');
const withLoader = path.resolve(process.env.WHEELRAIL_WWW || path.join(root, 'dist'));
const plainWww = path.resolve(process.env.WHEELRAIL_PLAIN || withLoader);
const rounds = Number(process.argv[2] || 2);
const recipe = fs.readFileSync(path.join(here, 'embedding', 'host.html'), 'utf8');
const values = [...recipe.matchAll(/data-wheelrail="([^"]*)"/g)].map((m) => m[1]).concat('preset=a%2Bb&u=a:0.5:1,b:0.5:1&adaptive=0&samples=1000&chart=pdf-heatmap');
const VISIBLE = 2;
const USER_HZ = 100; // /proc/PID/stat's clock ticks per second on Linux

function loaderPage(pageUrl) {
  const extra = `<div data-wheelrail="${values[4]}"></div>\n</section>`;
  return recipe.replace('https://HOST/PATH/', pageUrl).replace('</section>', extra);
}

function plainPage(pageUrl) {
  const frames = values.map((v, k) => {
    const q = new URLSearchParams(v);
    for (const key of ['width', 'height', 'title']) q.delete(key);
    return `<iframe title="figure ${k + 1}" src="${pageUrl}index.html?${q}&embed=1" style="width:100%;border:0;display:block" height="420" loading="lazy"></iframe>`;
  });
  const listener = `<script>addEventListener('message', (e) => { for (const f of document.querySelectorAll('iframe')) if (e.source === f.contentWindow && e.data && e.data.type === 'wheelrail:height') f.style.height = e.data.height + 'px'; });</script>`;
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>plain</title></head><body><main><h1>Figures</h1>\n${frames.join('\n<p>Text between the figures.</p>\n')}\n</main>${listener}</body></html>`;
}

/** CPU seconds of the browser whose user-data-dir is `dir`: its process and every descendant. */
function browserCpu(dir) {
  const procs = fs.readdirSync('/proc').filter((p) => /^\d+$/.test(p));
  const stat = new Map();
  let top = null;
  for (const pid of procs) {
    try {
      const s = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
      const f = s.slice(s.lastIndexOf(')') + 2).split(' ');
      stat.set(pid, { ppid: f[1], cpu: (Number(f[11]) + Number(f[12])) / USER_HZ });
      if (!top && fs.readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes(`--user-data-dir=${dir}`) && !fs.readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes('--type=')) top = pid;
    } catch {
      // the process ended meanwhile
    }
  }
  const mine = new Set([top]);
  for (let grew = true; grew; ) {
    grew = false;
    for (const [pid, s] of stat) if (!mine.has(pid) && mine.has(s.ppid)) (mine.add(pid), (grew = true));
  }
  return [...mine].reduce((a, pid) => a + (stat.get(pid)?.cpu || 0), 0);
}

async function drawnFrames(page) {
  const frames = page.frames().filter((f) => f !== page.mainFrame() && f.url().includes('embed=1'));
  const states = await Promise.all(frames.map((f) => f.evaluate(() => /^Done/.test(document.getElementById('status')?.textContent || '')).catch(() => false)));
  // in the host's order: a frame's index among the page's figures
  const order = await Promise.all(frames.map((f) => f.frameElement().then((e) => e.evaluate((el) => [...document.querySelectorAll('iframe')].indexOf(el)))));
  return frames.map((_, k) => ({ index: order[k], drawn: states[k] }));
}

async function measure(kind, hostUrl, dir, context) {
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  const cpu0 = browserCpu(dir);
  const t0 = Date.now();
  await page.goto(hostUrl);
  const out = { kind, first: null, last: null, workers: [] };
  while (Date.now() - t0 < 120000) {
    const t = (Date.now() - t0) / 1000;
    const { targetInfos } = await cdp.send('Target.getTargets');
    const workers = targetInfos.filter((x) => x.type === 'worker').length;
    if (!out.workers.length || out.workers[out.workers.length - 1][1] !== workers) out.workers.push([t, workers]);
    const drawn = (await drawnFrames(page)).filter((f) => f.drawn);
    const cpu = browserCpu(dir) - cpu0;
    if (!out.first && drawn.length) out.first = { t, cpu, figure: drawn[0].index + 1 };
    if (!out.last && drawn.filter((f) => f.index < VISIBLE).length === VISIBLE) out.last = { t, cpu };
    if (out.last && t > out.last.t + 3) break;
    await new Promise((r) => setTimeout(r, 100));
  }
  await page.close();
  return out;
}

const pages = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-hosts-'));
const loaderServer = await serve({ root: withLoader, port: 0 });
const plainServer = await serve({ root: plainWww, port: 0 });
fs.mkdirSync(path.join(pages, 'loader'));
fs.mkdirSync(path.join(pages, 'plain'));
fs.writeFileSync(path.join(pages, 'loader', 'index.html'), loaderPage(loaderServer.url));
fs.writeFileSync(path.join(pages, 'plain', 'index.html'), plainPage(plainServer.url));
const host = await serve({ root: pages, port: 0 });
const results = [];
try {
  for (let r = 0; r < rounds; r++) {
    for (const kind of ['loader', 'plain']) {
      // a fresh browser each time: nothing cached, no compiled wasm kept
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-measure-'));
      const context = await chromium.launchPersistentContext(dir, { executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width: 1000, height: 900 } });
      await new Promise((res) => setTimeout(res, 3000)); // the browser's own start-up work
      try {
        results.push(await measure(kind, `${host.url}${kind}/`, dir, context));
      } finally {
        await context.close();
        fs.rmSync(dir, { recursive: true, force: true });
      }
      const m = results[results.length - 1];
      const f = (x) => (x ? `${x.t.toFixed(1)} s wall, ${x.cpu.toFixed(1)} s CPU${x.figure ? ` (figure ${x.figure})` : ''}` : '—');
      console.log(`${kind.padEnd(6)} first figure: ${f(m.first)}; last visible: ${f(m.last)}; workers alive: ${m.workers.map(([t, n]) => `${t.toFixed(1)}s:${n}`).join(' ')}`);
    }
  }
} finally {
  await Promise.all([host.close(), loaderServer.close(), plainServer.close()]);
  fs.rmSync(pages, { recursive: true, force: true });
}
