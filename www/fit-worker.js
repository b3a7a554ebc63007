// The fit worker: a module Web Worker that holds the trajectories of a study,
// fits the surrogate (for the run's output or another one; the PDF, the bulk
// of a fit, is computed in blocks of times by the pool's workers: see
// fitSpread in runner.js), the Monte Carlo comparison and the exports, and
// posts back only what the charts draw
// (`Study.chartData()`: a small JSON meta and one transferred Float64Array),
// so the main thread never blocks on the fit and only draws.
//
// An adaptive study's refinement (refine-*, fresh) is held here too: runner.js's refineStudy
// carries the batches between it and the pool.
//
// Requests: {rid, op, job, ...}; replies: {rid, value} or {rid, error}.
// Messages are handled one at a time in arrival order, so the trajectories a
// run forwards are all in before its `fit`. Studies are kept by job: the one
// being built and the last finished one (for refit, Monte Carlo and the
// downloads) until the page says `keep` (a new run finished) or `drop` (a run
// was cancelled or failed).
import init, { Study } from './pkg/wheelrail.js';
import { engineError } from './trap.js';

// The page's first message is {module}: the engine it compiled (instantiating it is quick);
// with module undefined the worker fetches and compiles it itself.
let resolveModule;
const moduleGiven = new Promise((resolve) => (resolveModule = resolve));
const ready = moduleGiven.then((module) => init(module ? { module_or_path: module } : undefined));
let engine = null; // the instance's exports (its memory), once instantiated
ready.then((e) => (engine = e), () => {});
// what a request does, for a named error
const STEP = { begin: 'planning the study', det: 'keeping the runs', point: 'keeping the runs', fresh: 'keeping the runs', 'pdf-inputs': 'the fit', prepare: 'the fit', finish: 'the fit', 'refine-begin': 'the refinement', 'refine-next': 'the refinement', 'refine-feed': 'the refinement', 'refine-finish': 'the refinement', 'sobol-design': 'the pick-freeze design', sobol: 'keeping the runs', 'mc-start': 'the Monte Carlo check', mc: 'the Monte Carlo check', 'mc-finish': 'the Monte Carlo check', export: 'an export' };
const studies = new Map(); // job -> Study

function get(job) {
  const s = studies.get(job);
  if (!s) throw new Error(`fit: study ${job} is not here (cancelled, or replaced by a newer run)`);
  return s;
}

function fitted(s, summary) {
  const charts = s.chartData();
  return { value: { summary, charts }, transfer: [charts.data.buffer] };
}

const ops = {
  begin({ job, config }) {
    if (studies.has(job)) studies.get(job).free();
    studies.set(job, new Study(config));
  },
  det({ job, flat }) {
    get(job).addDeterministic(flat);
  },
  point({ job, i, flat }) {
    get(job).addPoint(i, flat);
  },
  // a fit spread over the pool: the coefficients and what each PDF part needs, then the parts back
  'pdf-inputs'({ job, output, parts }) {
    const inputs = get(job).pdfInputs(output, parts);
    return { value: inputs, transfer: [inputs.coef.buffer] };
  },
  // what the fit is besides its PDF, while the pool's workers compute the PDF's parts
  prepare({ job, output }) {
    get(job).prepareFit(output);
  },
  finish({ job, output, parts }) {
    const s = get(job);
    const t0 = performance.now();
    const summary = s.finishFit(output, parts);
    summary.finish_ms = performance.now() - t0;
    return fitted(s, summary);
  },
  // an adaptive study's refinement (src/wasm/adaptive.rs), after the first fit
  'refine-begin'({ job }) {
    return { value: get(job).refineBegin() };
  },
  'refine-next'({ job }) {
    return { value: get(job).refineNext() };
  },
  fresh({ job, k, flat }) {
    get(job).refineAdd(k, flat);
  },
  'refine-feed'({ job }) {
    return { value: get(job).refineFeed() };
  },
  // its pick-freeze design for the total Sobol indices (sobol-runs.js), after the loop
  'sobol-design'({ job }) {
    return { value: get(job).sobolDesign() };
  },
  sobol({ job, k, flat }) {
    get(job).sobolAdd(k, flat);
  },
  'refine-finish'({ job }) {
    const s = get(job);
    const t0 = performance.now();
    const summary = s.refineFinish();
    summary.finish_ms = performance.now() - t0;
    return fitted(s, summary);
  },
  keep({ job }) {
    for (const [k, s] of studies) if (k !== job) (s.free(), studies.delete(k));
  },
  drop({ job }) {
    const s = studies.get(job);
    if (s) (s.free(), studies.delete(job));
  },
  'mc-start'({ job, runs }) {
    get(job).startMonteCarlo(runs);
  },
  mc({ job, k, flat }) {
    get(job).addMonteCarlo(k, flat);
  },
  'mc-finish'({ job }) {
    const s = get(job);
    const cmp = s.finishMonteCarlo();
    const chart = s.mcChartData();
    return { value: { cmp, chart }, transfer: [chart.data.buffer] };
  },
  export({ job, kind }) {
    const s = get(job);
    if (kind === 'stats-csv') return { value: s.statsCsv() };
    if (kind === 'heatmap-csv') return { value: s.heatmapCsv() };
    if (kind === 'json') return { value: { pce: s.report(), fft: s.fftReport() } };
    if (kind === 'fft') return { value: s.fftReport() };
    throw new Error(`export: unknown kind ${kind}`);
  },
};

self.onmessage = async (ev) => {
  if (ev.data && 'module' in ev.data && !('op' in ev.data) && !('job' in ev.data)) return resolveModule(ev.data.module);
  const msg = ev.data;
  try {
    await ready;
    const op = ops[msg.op];
    if (!op) throw new Error(`fit: unknown request ${msg.op}`);
    const out = op(msg) || {};
    self.postMessage({ rid: msg.rid, value: out.value }, out.transfer || []);
  } catch (err) {
    // a trap (a failed allocation or a panic) leaves this instance unusable: the page starts a
    // fresh worker
    const { message, trap } = engineError(err, engine, STEP[msg.op] || 'the fit worker');
    self.postMessage({ rid: msg.rid, error: message, trap });
  }
};

ready.then(
  () => self.postMessage({ ready: true }),
  (err) => self.postMessage({ fatal: `engine: cannot load the wasm module (${err && err.message ? err.message : err})` }),
);
