// Compares two builds of the engine's wasm in node (V8, as in Chromium), as ratios:
//   node scripts/compare-wasm.mjs OLD_PKG NEW_PKG      (each a pkg/ from make web-build)
// Alternates the builds call by call and keeps each one's minimum over ROUNDS
// (default 25): a marr run (runPoint), the first step of its spread fit
// (pdfInputs) and one of its two PDF parts (pdfPart). The minimum is what the
// code costs when the machine lets it run; medians on a noisy VM mostly
// measure the neighbours.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const dirs = process.argv.slice(2, 4).map((d) => path.resolve(d));
if (dirs.length !== 2) {
  console.error('usage: node scripts/compare-wasm.mjs OLD_PKG NEW_PKG');
  process.exit(2);
}
const rounds = Number(process.env.ROUNDS || 25);
const builds = [];
for (const [k, dir] of dirs.entries()) {
  const glue = await import(pathToFileURL(path.join(dir, 'wheelrail.js')) + `?build=${k}`);
  await glue.default({ module_or_path: fs.readFileSync(path.join(dir, 'wheelrail_bg.wasm')) });
  const study = new glue.Study({ preset: 'marr' });
  study.addDeterministic(study.runDeterministic());
  for (let i = 0; i < study.nPoints; i++) study.addPoint(i, study.runPoint(i));
  const inputs = study.pdfInputs(undefined, 2);
  const [first, count] = inputs.blocks[0];
  const coef = inputs.coef.slice(first * inputs.rows, (first + count) * inputs.rows);
  builds.push({ study, inputs, coef, best: { run: Infinity, inputs: Infinity, part: Infinity } });
}
const time = (f) => {
  const t0 = performance.now();
  f();
  return performance.now() - t0;
};
for (let k = 0; k < rounds; k++) {
  for (const b of builds) {
    b.best.run = Math.min(b.best.run, time(() => b.study.runPoint(k % b.study.nPoints)));
    b.best.inputs = Math.min(b.best.inputs, time(() => b.study.pdfInputs(undefined, 2)));
    b.best.part = Math.min(b.best.part, time(() => b.study.pdfPart(b.coef, b.inputs.rows, b.inputs.lo, b.inputs.hi)));
  }
}
console.log(`marr, minimum of ${rounds} alternating calls per build`);
for (const [name, what] of [['run', 'one run (runPoint)'], ['inputs', 'pdfInputs'], ['part', 'one PDF part (pdfPart)']]) {
  const [a, b] = builds.map((x) => x.best[name]);
  console.log(`  ${what.padEnd(24)} ${a.toFixed(2).padStart(7)} -> ${b.toFixed(2).padStart(7)} ms   (× ${(b / a).toFixed(3)})`);
}
