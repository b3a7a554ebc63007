// The study runner, shared by the simulator and the gallery, with no DOM: the pool's workers
// run the simulations (the deterministic run and the Q collocation points); each trajectory goes
// on, transferred, to the fit worker, which fits the surrogate; the PDF, the bulk of a fit, is
// spread back over the pool by blocks of times (fitSpread). The caller draws.
import { abortError, stopper } from './dom.js';

let jobs = 0; // run ids shared with the fit worker, unique per page

/** A fresh job id for the fit worker. */
export function nextJob() {
  return ++jobs;
}

/** The tasks of a study of Q points: the deterministic run first, then every collocation point. */
export function studyTasks(Q) {
  return [{ kind: 'det' }, ...Array.from({ length: Q }, (_, i) => ({ kind: 'point', i }))];
}

/**
 * Starts a study; returns {promise, cancel}. The promise resolves to
 * {reply: {summary, charts}, simulations_ms, run_ms: [...]} once the fit is in, or rejects (an
 * AbortError after cancel(), else the engine's Error); on a failure the pool's job is stopped and
 * the fit worker drops the study, on success it holds it (job) for refits and exports.
 *   note(task, flat):  each run as it arrives, before it is transferred away (copy what you keep)
 *   onRun(task):       after it went on to the fit worker (progress)
 *   onFitting():       every run is in, the fit starts
 *   onPartsOut():      the fit's PDF parts are out on the pool (this thread is free to draw)
 * An adaptive study (config.adaptive) goes on after that first fit (refineStudy): then
 *   onFirstPicture(reply):  the paper's design and surrogate, {summary, charts} (draw it now)
 *   onRefine(progress):     after each batch, {runs, max_runs, error, target_error, rounds}
 *   onFresh():              each fresh run in
 * and the promise resolves with `refined` ({summary, charts} of the adaptive report) too; a
 * cancel() while refining stops the runs and resolves with the best so far (refined.summary
 * .complete false) instead of rejecting.
 */
export function startStudy({ pool, fitter, config, job, Q, note = () => {}, onRun = () => {}, onFitting = () => {}, onPartsOut = () => {}, onFirstPicture = () => {}, onRefine = () => {}, onFresh = () => {} }) {
  const stop = stopper();
  const fail = (err) => stop.stop(err);
  const soft = stopper(); // Cancel while refining: keep the best so far
  let refining = false;
  const t0 = performance.now();
  const runMs = []; // each simulation's own time in its worker
  fitter.call('begin', { job, config }).catch(fail);
  const sims = pool.run(config, studyTasks(Q), (task, flat, ms) => {
    runMs.push(ms);
    note(task, flat);
    fitter.call(task.kind === 'det' ? 'det' : 'point', { job, i: task.i, flat }, [flat.buffer]).catch(fail);
    onRun(task);
  });
  let poolJob = pool.job; // the simulations, then the fit's PDF parts
  const promise = (async () => {
    try {
      await Promise.race([sims, stop.promise]);
      const simulations_ms = performance.now() - t0;
      onFitting();
      const reply = await fitSpread({ pool, fitter, job, config, stop, onPoolJob: (id) => ((poolJob = id), onPartsOut()) });
      if (!config.adaptive) return { reply, simulations_ms, run_ms: runMs };
      refining = true;
      onFirstPicture(reply);
      const t1 = performance.now();
      const refined = await refineStudy({ pool, fitter, job, config, stop, soft, onRefine, onFresh, runMs, onPoolJob: (id) => (poolJob = id) });
      refined.summary.refine_ms = performance.now() - t1;
      return { reply, refined, simulations_ms, run_ms: runMs };
    } catch (err) {
      pool.cancelJob(poolJob); // a failed fit or a forwarding error: stop the simulations too
      fitter.call('drop', { job }).catch(() => {});
      throw err;
    }
  })();
  promise.catch(() => {});
  return {
    promise,
    cancel: () => {
      pool.cancelJob(poolJob); // rejects the simulations (or the PDF parts) with an AbortError
      if (refining) soft.stop(abortError()); // the refinement ends with what it has
      else fail(abortError()); // and stops waiting for the fit, if it is under way (the worker's result is dropped)
    },
    /** Stops at once, refining or not (a newer run takes over): the promise rejects. */
    abort: () => {
      pool.cancelJob(poolJob);
      fail(abortError());
    },
  };
}

/** Fits `output` (undefined: the config's) of run `job` in the fit worker, with the PDF, the bulk
 *  of a fit, spread over the pool's (idle) workers by blocks of times; resolves to the fit worker's
 *  {summary, charts}, the same numbers a fit in one piece gives. `onPoolJob(id)` learns the pool's
 *  job, so that Cancel can stop it; `stop` (a stopper) aborts the waiting. */
export async function fitSpread({ pool, fitter, job, config, output, stop, onPoolJob = () => {} }) {
  const t0 = performance.now();
  const race = (p) => Promise.race([p, stop.promise]);
  const { rows, lo, hi, blocks, coef } = await race(fitter.call('pdf-inputs', { job, output, parts: pool.size }));
  const t1 = performance.now();
  const tasks = blocks.map(([first, count], i) => ({ kind: 'pdf', i, rows, lo, hi, coef: coef.slice(first * rows, (first + count) * rows) }));
  const parts = new Array(tasks.length);
  const done = pool.run(config, tasks, (task, flat) => (parts[task.i] = flat));
  onPoolJob(pool.job);
  await race(done);
  const t2 = performance.now();
  const all = new Float64Array(parts.reduce((n, p) => n + p.length, 0));
  parts.reduce((at, p) => (all.set(p, at), at + p.length), 0);
  // not raced: once sent, the fit worker holds the new fit, so the page must take it too
  const reply = await fitter.call('finish', { job, output, parts: all }, [all.buffer]);
  reply.summary.fit_ms = performance.now() - t0;
  reply.summary.inputs_ms = t1 - t0;
  reply.summary.parts_ms = t2 - t1;
  return reply;
}

/** An adaptive study's refinement after its first fit (docs/adaptive.md; the loop is held by the fit
 *  worker's Study, src/wasm/adaptive.rs): the fit worker names the next batch of fresh points,
 *  the pool runs them (each worker computes point k from the seed), each run goes on, transferred,
 *  to the fit worker, which feeds the batch and decides the next, until it says the loop is over.
 *  `soft` stopped (Cancel): the runs stop and the fit worker assembles the best so far from what
 *  arrived. `stop` stopped (a failure, a newer run): rejects. Resolves to the fit worker's
 *  {summary, charts} of the adaptive report. */
export async function refineStudy({ pool, fitter, job, config, stop, soft, onRefine = () => {}, onFresh = () => {}, runMs = [], onPoolJob = () => {} }) {
  const race = (p) => Promise.race([p, stop.promise, soft.promise]);
  const fail = (err) => stop.stop(err);
  // where the time went: the fit worker's steps and the batches' runs, in ms
  const ms = { begin_ms: 0, next_ms: 0, runs_ms: 0, feed_ms: 0 };
  const timed = async (key, p) => {
    const t0 = performance.now();
    const v = await race(p);
    ms[key] += performance.now() - t0;
    return v;
  };
  try {
    onRefine(await timed('begin_ms', fitter.call('refine-begin', { job })));
    for (;;) {
      const next = await timed('next_ms', fitter.call('refine-next', { job }));
      if (!next) break;
      const tasks = Array.from({ length: next.count }, (_, k) => ({ kind: 'fresh', i: next.start + k }));
      const sims = pool.run(config, tasks, (task, flat, ms) => {
        runMs.push(ms);
        fitter.call('fresh', { job, k: task.i, flat }, [flat.buffer]).catch(fail);
        onFresh(task);
      });
      onPoolJob(pool.job);
      await timed('runs_ms', sims);
      onRefine(await timed('feed_ms', fitter.call('refine-feed', { job })));
    }
  } catch (err) {
    if (err.name !== 'AbortError' || !soft.stopped) throw err;
  }
  // not raced against `soft`: the fit worker answers once what it holds is assembled
  const reply = await Promise.race([fitter.call('refine-finish', { job }), stop.promise]);
  Object.assign(reply.summary, ms);
  return reply;
}
