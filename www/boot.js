// The page's first script: the HTML loads it `async` before everything else, and it imports
// nothing, so it runs as soon as it is fetched, while the page's other modules still load. It
// starts what the first run waits for longest: the engine's compile and the workers (their
// scripts load and start in parallel with this page). Measured on two cores: a worker started
// once the page's modules had run was ready 250–450 ms into the load's first run.
// engine.js, pool.js and fit.js take what it started (`compiled`, `bootWorker`; a page that does
// not load it first gets it through their imports, a little later); workers started later (after a
// Cancel) are new ones.

/** The pool's size: one simulation worker per core, 1..8. */
export const POOL_SIZE = Math.min(Math.max(navigator.hardwareConcurrency || 2, 1), 8);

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
  const created = performance.now();
  const worker = new Worker(new URL(`./${script}`, import.meta.url), { type: 'module', name });
  const entry = { worker, created, failed: null };
  worker.addEventListener('error', (e) => (entry.failed = e), { once: true });
  return entry;
}

// the workers started here, by name, until taken
const early = new Map();
/** The engine's compile, started here. */
export const compiled = compileEngine();
for (let k = 0; k < POOL_SIZE; k++) early.set(`wheelrail-${k}`, start('worker.js', `wheelrail-${k}`));
early.set('wheelrail-fit', start('fit-worker.js', 'wheelrail-fit'));

/** The worker `name` running `script`: the one started here if it is still untaken, else a new one.
 *  Returns {worker, created (ms since navigation start), failed (its error event, if any)}. */
export function bootWorker(script, name) {
  const e = early.get(name);
  if (e) {
    early.delete(name);
    return e;
  }
  return start(script, name);
}
