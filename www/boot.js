// The page's first module: the HTML loads it `async` before the others, and it imports only the
// view state's plain functions, so it runs as soon as it is fetched, while the page's other
// modules still load. It holds what the load's first run waits for longest: the engine's compile,
// the workers (started by the page's inline script as it is parsed, or here) and, on the
// simulator, that run's simulations. Workers started once the page's modules had run would be
// ready only well into the load's first run (docs/page-speed.md); started by the inline script,
// their scripts load while the page does.
// engine.js, pool.js and fit.js take what it holds (`compiled`, `bootWorker`, `bootStudy`);
// workers started later (after a Cancel) are new ones.

import { fromQuery, normalize, toConfig, paperConfig, paperFirst } from './state.js';

// the workers the page's inline script started (index.html, gallery.html), if it did
const inline = globalThis.wheelrailBoot || null;
const query = new URLSearchParams(location.search);

/** The pool's size: one simulation worker per core, 1..8, and at most `workers=N` of the link (an
 *  embed among several takes one: embed-loader.js). The inline script reads it the same way. */
export const POOL_SIZE = inline ? inline.size : Math.min(Math.max(navigator.hardwareConcurrency || 2, 1), 8, workersAsked(query) || 8);

/** `workers=N` of a link: a whole number ≥ 1, else null (the page's default; embed.js names it). */
export function workersAsked(q) {
  const n = Number(q.get('workers'));
  return q.has('workers') && Number.isInteger(n) && n >= 1 ? n : null;
}

/** `lazy=1`: an embed whose parent says when to compute (`wheelrail:start`, embed.js): nothing
 *  runs before, so neither does the boot job below. */
export const LAZY = query.get('lazy') === '1';
/** An embed of a deterministic chart shows the nominal run alone (embed.js), not the study. */
const EMBED = query.has('embed') && query.get('embed') !== '0';
const NOMINAL_ONLY = EMBED && ['time-series', 'fft-plot'].includes(query.get('chart'));

/** Compiles the engine; resolves to the WebAssembly.Module. */
export async function compileEngine() {
  const url = new URL('./pkg/wheelrail_bg.wasm', import.meta.url);
  try {
    return await WebAssembly.compileStreaming(fetch(url));
  } catch {
    // a host that serves .wasm without application/wasm: compile from the bytes
    return WebAssembly.compile(await (await fetch(url)).arrayBuffer());
  }
}

function start(script, name) {
  const worker = new Worker(new URL(`./${script}`, import.meta.url), { type: 'module', name });
  const e = { worker, created: performance.now(), failed: null, said: [] };
  worker.onmessage = (ev) => e.said.push(ev.data);
  worker.addEventListener('error', (ev) => (e.failed = ev), { once: true });
  return e;
}

/** What the worker says before its owner takes it is kept (`said`): take() stops keeping and
 *  returns a function that tells it again, to the owner's listeners once installed. */
function takeable(e) {
  return {
    ...e,
    take() {
      e.worker.onmessage = null;
      const kept = e.said.splice(0);
      return () => kept.forEach((data) => e.worker.dispatchEvent(new MessageEvent('message', { data })));
    },
  };
}

// the workers started here, by name, until taken
const early = new Map();
/** The engine's compile, started here. */
export const compiled = compileEngine();
if (inline) for (const [name, e] of Object.entries(inline.workers)) early.set(name, e);
else {
  for (let k = 0; k < POOL_SIZE; k++) early.set(`wheelrail-${k}`, start('worker.js', `wheelrail-${k}`));
  early.set('wheelrail-fit', start('fit-worker.js', 'wheelrail-fit'));
}

/** The pool's job id of the first run's simulations started here. */
export const BOOT_JOB = -1;
/** On the simulator (its boot script has data-first-run) the study the page will run first, the
 *  one its link describes: its simulations (the nominal run and the design) start on the pool's
 *  workers here, each worker its share as pool.js deals them, so they run while the page's
 *  modules load; the pool hands them to the first run that asks for them (pool.js). */
export const bootStudy = document.querySelector('script[data-first-run]') && !LAZY && !NOMINAL_ONLY ? firstConfig() : null;
if (bootStudy) {
  for (let k = 0; k < POOL_SIZE; k++) early.get(`wheelrail-${k}`).worker.postMessage({ job: BOOT_JOB, config: bootStudy, tasks: [{ kind: 'share', of: POOL_SIZE, at: k }] });
  // the module as soon as it is compiled, so the share starts then (the pool, created later by
  // the page's modules, posts it again: a worker takes the first and ignores the second)
  compiled.then((module) => {
    for (const e of early.values()) e.worker.postMessage({ module });
  }, () => {});
}

function firstConfig(search = location.search) {
  try {
    // an adaptive study whose first picture is the paper's method's runs that one first (run.js)
    const s = normalize(fromQuery(search).partial);
    return paperFirst(s) ? paperConfig(toConfig(s)) : toConfig(s);
  } catch {
    return null; // the page will say what is wrong with the link
  }
}

/** The default view's first picture, computed at build time by this engine
 *  (scripts/first-picture.mjs): on the simulator, outside an embed, when the study the link
 *  describes is the default view's (no view state, or one equal to the defaults), its file is
 *  fetched here, beside the engine; `promise` resolves to its bytes (an ArrayBuffer, also kept
 *  in `bytes` once in) or to null when the site has none. null on any other visit.
 *  first-picture.js reads, draws and checks it. */
export const buildPicture = bootStudy && !EMBED && JSON.stringify(bootStudy) === JSON.stringify(firstConfig('')) ? fetchPicture() : null;

function fetchPicture() {
  const picture = { bytes: null, promise: null };
  // the inline script's fetch (index.html), started as the page is parsed, if it made one
  const fetched = inline && inline.picture ? inline.picture : fetch(new URL('./first-picture.bin', import.meta.url)).then((r) => (r.ok ? r.arrayBuffer() : null));
  picture.promise = fetched.then((bytes) => (performance.mark('wheelrail-first-picture-fetched'), (picture.bytes = bytes)), () => null);
  return picture;
}

/** The worker `name` running `script`: the one started here if it is still untaken (early), else a
 *  new one. Returns {worker, created (ms since navigation start), failed (its error event, if any),
 *  early, take()}: install the listeners between take() and calling what it returns. */
export function bootWorker(script, name) {
  const e = early.get(name);
  if (e) {
    early.delete(name);
    return { ...takeable(e), early: true };
  }
  return takeable(start(script, name));
}
