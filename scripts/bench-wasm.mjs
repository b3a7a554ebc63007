// Times the engine's wasm in node (V8, as in Chromium), without a browser:
//   node scripts/bench-wasm.mjs [path/to/wheelrail_bg.wasm]   (default www/pkg/wheelrail_bg.wasm)
// Prints the median of 5 for: the default run (runDeterministic), the 16 runs of
// the marr preset, and its fit (5000 samples × 2101 times). For comparing
// builds (e.g. with and without wasm-opt); the page's own figures come from
// tests/e2e/measure.mjs.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const wasmPath = path.resolve(process.argv[2] || path.join(root, 'www/pkg/wheelrail_bg.wasm'));
const glue = await import(pathToFileURL(path.join(root, 'www/pkg/wheelrail.js')));
await glue.default({ module_or_path: fs.readFileSync(wasmPath) });
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const time = (f) => {
  const t0 = performance.now();
  f();
  return performance.now() - t0;
};
const det = [], runs = [], fits = [];
for (let k = 0; k < 5; k++) {
  const s = new glue.Study({ preset: 'marr' });
  let d;
  det.push(time(() => (d = s.runDeterministic())));
  s.addDeterministic(d);
  runs.push(time(() => { for (let i = 0; i < s.nPoints; i++) s.addPoint(i, s.runPoint(i)); }));
  fits.push(time(() => s.fit()));
  s.free();
}
console.log(`${path.relative(root, wasmPath)}: ${fs.statSync(wasmPath).size} bytes; default run ${median(det).toFixed(1)} ms, marr 15 runs ${median(runs).toFixed(0)} ms, fit ${median(fits).toFixed(0)} ms (median of 5)`);
