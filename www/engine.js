// The engine (wasm) for a page: compiled once on the main thread, instantiated here, and handed
// compiled to every worker (pool, fit, preview), which then only instantiate it.
import init, * as engine from './pkg/wheelrail.js';
import { Pool } from './pool.js';
import { Fitter } from './fit.js';

export { engine };

async function compileEngine() {
  const url = new URL('./pkg/wheelrail_bg.wasm', import.meta.url);
  try {
    return await WebAssembly.compileStreaming(fetch(url));
  } catch {
    // a host that serves .wasm without application/wasm: compile from the bytes
    return WebAssembly.compile(await (await fetch(url)).arrayBuffer());
  }
}

/** Loads the engine on this thread; resolves to {module, info: describe(), presets: {name: [ids]}}. */
export async function loadEngine() {
  const module = await compileEngine();
  await init({ module_or_path: module });
  const info = engine.describe();
  const presets = Object.fromEntries(info.presets.map((p) => [p.name, p.uncertain]));
  return { module, info, presets };
}

/** The workers a study needs: a pool of simulation workers (one per core, 1..8) and the fit worker. */
export function startWorkers(module) {
  const cores = navigator.hardwareConcurrency || 2;
  return { pool: new Pool(Math.min(Math.max(cores, 1), 8), module), fitter: new Fitter(module) };
}
