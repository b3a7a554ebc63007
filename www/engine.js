// The engine (wasm) for a page: compiled once on the main thread (boot.js starts the compile as
// the page begins to load), instantiated here, and handed compiled to every worker (pool, fit,
// preview), which then only instantiate it.
import init, * as engine from './pkg/wheelrail.js';
import { Pool } from './pool.js';
import { Fitter } from './fit.js';
import { POOL_SIZE, compileEngine, compiled } from './boot.js';

export { engine };

/** The engine's compile: the one boot.js started, or a new one. */
export function engineModule() {
  return compiled || compileEngine();
}

/** Loads the engine on this thread (from `compiling`, a promise of the compiled module); resolves
 *  to {module, info: describe(), presets: {name: [ids]}}. */
export async function loadEngine(compiling = engineModule()) {
  const module = await compiling;
  await init({ module_or_path: module });
  const info = engine.describe();
  const presets = Object.fromEntries(info.presets.map((p) => [p.name, p.uncertain]));
  return { module, info, presets };
}

/** The workers a study needs: a pool of simulation workers (one per core, 1..8) and the fit worker
 *  (boot.js's, already loading). `module` may be a promise of the compiled engine: each worker gets
 *  it once it is there. */
export function startWorkers(module) {
  return { pool: new Pool(POOL_SIZE, module), fitter: new Fitter(module) };
}
