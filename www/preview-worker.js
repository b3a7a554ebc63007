// The preview worker: runs the deterministic model with the slider values (`runPreview`) and
// posts back the chosen output and μ_total, transferred. One request at a time: the page
// (preview.js) never sends another before this one answers.
import init, { runPreview } from './pkg/wheelrail.js';

// The page's first message is {module}: the engine it compiled (instantiating it is quick).
let resolveModule;
const moduleGiven = new Promise((resolve) => (resolveModule = resolve));
const ready = moduleGiven.then((module) => init(module ? { module_or_path: module } : undefined));

self.onmessage = async (ev) => {
  if (ev.data && 'module' in ev.data && !('rid' in ev.data)) return resolveModule(ev.data.module);
  const { rid, set, output } = ev.data;
  try {
    await ready;
    const t0 = performance.now();
    const run = runPreview(set, output);
    self.postMessage({ rid, run, ms: performance.now() - t0 }, [run.buffer]);
  } catch (err) {
    self.postMessage({ rid, error: err && err.message ? err.message : String(err) });
  }
};
