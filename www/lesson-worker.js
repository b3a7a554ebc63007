// The lessons' worker: checks one claim at a time against the model (`lessonCheckClaim`, the same
// code as `wheelrail lesson check`), off the main thread, since a claim runs its studies
// synchronously. The page (lesson-checker.js) sends the next claim only once this one answers.
import init, * as wasm from './pkg/wheelrail.js';
import { engineError } from './trap.js';

// The page's first message is {module}: the engine it compiled (instantiating it is quick).
let resolveModule;
const moduleGiven = new Promise((resolve) => (resolveModule = resolve));
const ready = moduleGiven.then((module) => init(module ? { module_or_path: module } : undefined));
let engine = null; // the instance's exports (its memory), once instantiated
ready.then((e) => (engine = e), () => {});

/** The engine's answer as a plain object (a Map if it came through serde as one). */
const plain = (x) => (x instanceof Map ? Object.fromEntries(x) : x);

self.onmessage = async (ev) => {
  if (ev.data && 'module' in ev.data && !('rid' in ev.data)) return resolveModule(ev.data.module);
  const { rid, claim } = ev.data;
  try {
    await ready;
    if (typeof wasm.lessonCheckClaim !== 'function') throw new Error('this build of the engine has no lessonCheckClaim');
    const t0 = performance.now();
    const result = plain(wasm.lessonCheckClaim(claim));
    self.postMessage({ rid, result, ms: performance.now() - t0 });
  } catch (err) {
    // a trap: the page replaces this worker (its instance must not run again)
    const { message, trap } = engineError(err, engine, 'a lesson claim');
    self.postMessage({ rid, error: message, trap });
  }
};
