// The preview worker: runs the deterministic model with the slider values (`runPreview`) and
// posts back the chosen output and μ_total, transferred. One request at a time: the page
// (preview.js) never sends another before this one answers.
import init, { runPreview } from './pkg/wheelrail.js';
import { engineError } from './trap.js';

// The page's first message is {module}: the engine it compiled (instantiating it is quick).
let resolveModule;
const moduleGiven = new Promise((resolve) => (resolveModule = resolve));
const ready = moduleGiven.then((module) => init(module ? { module_or_path: module } : undefined));
let engine = null; // the instance's exports (its memory), once instantiated
ready.then((e) => (engine = e), () => {});

self.onmessage = async (ev) => {
  if (ev.data && 'module' in ev.data && !('rid' in ev.data)) return resolveModule(ev.data.module);
  const { rid, set, output } = ev.data;
  try {
    await ready;
    const t0 = performance.now();
    const run = runPreview(set, output);
    self.postMessage({ rid, run, ms: performance.now() - t0 }, [run.buffer]);
  } catch (err) {
    // a trap: the page replaces this worker (its instance must not run again)
    const { message, trap } = engineError(err, engine, 'the preview run');
    self.postMessage({ rid, error: message, trap });
  }
};
