// A module Web Worker: instantiates the engine, builds the same (deterministic)
// study plan from the config as every other worker, and runs the tasks it is
// given one by one, posting each result back as a transferred Float64Array:
// a trajectory, or (once the runs are in) a block of times of the fit's PDF.
// Cancel = the page terminates this worker and starts a fresh one.
import init, { Study } from './pkg/wheelrail.js';
import { engineError } from './trap.js';

// The page's first message is {module}: the engine it compiled (instantiating it is quick);
// with module undefined the worker fetches and compiles it itself.
// Start-up times (ms on the page's clock: performance.timeOrigin differs per thread) go back with
// `ready`, so the page can say where its first run's time went.
const clock = () => performance.timeOrigin + performance.now();
const startup = { script: clock() };
let resolveModule;
const moduleGiven = new Promise((resolve) => (resolveModule = resolve)).then((m) => ((startup.module = clock()), m));
const ready = moduleGiven.then((module) => init(module ? { module_or_path: module } : undefined));
let engine = null; // the instance's exports (its memory), once instantiated
ready.then((e) => (engine = e), () => {});
const WHAT = { det: 'the nominal run', point: 'a simulation', fresh: 'a simulation', sobol: 'a simulation', mc: 'a Monte Carlo run', pdf: "the PDF's block of times" };
let cached = { key: null, study: null };

function studyFor(config) {
  const key = JSON.stringify(config);
  if (cached.key !== key) {
    if (cached.study) cached.study.free();
    cached = { key, study: new Study(config) };
  }
  return cached.study;
}

/** A worker's share of a whole study (boot.js's first run): of the nominal run and the design's
 *  points, in that order, every `of`-th from `at`, as pool.js deals a study's tasks. */
function shareOf(study, { of, at }) {
  const all = [{ kind: 'det' }, ...Array.from({ length: study.nPoints }, (_, i) => ({ kind: 'point', i }))];
  return all.filter((_, k) => k % of === at);
}

self.onmessage = async (ev) => {
  if (ev.data && 'module' in ev.data && !('op' in ev.data) && !('job' in ev.data)) return resolveModule(ev.data.module);
  const { job, config } = ev.data;
  let doing = 'planning the study';
  try {
    await ready;
    const study = studyFor(config);
    for (const task of ev.data.tasks.flatMap((t) => (t.kind === 'share' ? shareOf(study, t) : [t]))) {
      const t0 = performance.now();
      doing = WHAT[task.kind] || 'a task';
      let flat;
      if (task.kind === 'det') flat = study.runDeterministic();
      else if (task.kind === 'point') flat = study.runPoint(task.i);
      else if (task.kind === 'fresh') flat = study.runFreshAt(task.i, task.atol); // an adaptive study's fresh point at its batch's atol (null: the plan's), its output only
      else if (task.kind === 'sobol') flat = study.runSobol(task.i, task.rows); // point i of an adaptive study's pick-freeze design of `rows` rows, its output only
      else if (task.kind === 'mc') flat = study.runMonteCarloSeries(task.i); // only the checked output
      else if (task.kind === 'pdf') flat = study.pdfPart(task.coef, task.rows, task.lo, task.hi); // a block of times of a fit's PDF
      else throw new Error(`task: unknown kind ${task.kind}`);
      // the task's name only: its inputs (a PDF block's coefficients) need not travel back
      self.postMessage({ job, task: { kind: task.kind, i: task.i }, flat, ms: performance.now() - t0 }, [flat.buffer]);
    }
    self.postMessage({ job, done: true });
  } catch (err) {
    // a trap: the page replaces this worker (its instance must not run again)
    const { message, trap } = engineError(err, engine, doing);
    self.postMessage({ job, error: message, trap });
  }
};

ready.then(
  () => self.postMessage({ ready: true, startup: { ...startup, ready: clock() } }),
  (err) => self.postMessage({ error: `engine: cannot load the wasm module (${err && err.message ? err.message : err})` }),
);
