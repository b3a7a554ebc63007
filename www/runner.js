// The study runner, shared by the simulator and the gallery, with no DOM: the pool's workers
// run the simulations (the deterministic run and the Q collocation points); each trajectory goes
// on, transferred, to the fit worker, which fits the surrogate; the PDF, the bulk of a fit, is
// spread back over the pool by blocks of times (fitSpread). The caller draws.
import { abortError, stopper } from './dom.js';
import { runSobolDesign } from './sobol-runs.js';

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
 * {reply: {summary, charts}, simulations_ms, run_ms: [...], boot_runs} once the fit is in, or rejects (an
 * AbortError after cancel(), else the engine's Error); on a failure the pool's job is stopped and
 * the fit worker drops the study, on success it holds it (job) for refits and exports.
 *   note(task, flat):  each run as it arrives, before it is transferred away (copy what you keep)
 *   onRun(task):       after it went on to the fit worker (progress)
 *   onFitting():       every run is in, the fit starts
 *   onPartsOut():      the fit's PDF parts are out on the pool (this thread is free to draw)
 * An adaptive study (config.adaptive) goes on after that first fit (refineStudy): then
 *   onFirstPicture(reply, {simulations_ms, run_ms, boot_runs}):  the paper's design and
 *                           surrogate, {summary, charts} (draw it now), and where its time went
 *   onRefine(progress):     after each batch, {runs, max_runs, error, target_error, rounds}
 *   onFresh(last):          each fresh run in (last: the batch's last, the feed follows)
 * and the promise resolves with `refined` ({summary, charts} of the adaptive report) too; a
 * cancel() while refining (`refining` true) stops the runs and resolves with the best so far
 * (refined.summary.complete false) instead of rejecting, or with `refined` null when no fresh run
 * had reached the fit worker (nothing states an error yet: the paper's picture stays).
 *
 * `paperFirst` ({config, job}: the paper's method's config and its own fit-worker job), for an
 * adaptive study whose first design is the paper's: the first picture is then the paper's method
 * itself, the same runs and numbers as without the adaptive study (its runs at the default
 * integrator tolerance, ~1.7× quicker than the adaptive study's), and the adaptive study runs
 * its own design after it (onRecheck(task) each run), fits it (not drawn) and refines. The
 * promise's `job` is the fit-worker job that holds what is drawn last (the other is dropped),
 * `reply` the adaptive study's own first fit, `paper` the paper's.
 */
export function startStudy({ pool, fitter, config, job, Q, paperFirst = null, note = () => {}, onRun = () => {}, onFitting = () => {}, onPartsOut = () => {}, onFirstPicture = () => {}, onRecheck = () => {}, onRefine = () => {}, onFresh = () => {} }) {
  const stop = stopper();
  const fail = (err) => stop.stop(err);
  const soft = stopper(); // Cancel while refining: keep the best so far
  let refining = false;
  const t0 = performance.now();
  const runMs = []; // each simulation's own time in its worker
  const first = paperFirst || { config, job }; // the study of the first picture
  const sims = runDesign({ pool, fitter, config: first.config, job: first.job, Q, fail, runMs, note, onRun });
  let poolJob = pool.job; // the simulations, then the fit's PDF parts
  // the runs boot.js started as the page loaded, which this study took (the load's first run)
  const boot_runs = pool.claimed.job === pool.job ? pool.claimed.tasks : 0;
  const promise = (async () => {
    try {
      await Promise.race([sims, stop.promise]);
      const simulations_ms = performance.now() - t0;
      onFitting();
      const reply = await fitSpread({ pool, fitter, job: first.job, config: first.config, stop, onPoolJob: (id) => ((poolJob = id), onPartsOut()) });
      if (!config.adaptive) return { reply, job, simulations_ms, run_ms: runMs, boot_runs };
      // stopped while the fit was being joined (that step is not raced): no first picture then
      if (stop.stopped) await stop.promise;
      refining = true;
      onFirstPicture(reply, { simulations_ms, run_ms: runMs.slice(), boot_runs });
      const t1 = performance.now();
      // the paper's picture stays (its job) when the refinement stops before stating an error
      const unrefined = () => {
        if (paperFirst) fitter.call('drop', { job }).catch(() => {});
        return { reply, refined: null, job: first.job, simulations_ms, run_ms: runMs, boot_runs };
      };
      let own = reply; // the adaptive study's first fit
      if (paperFirst) {
        own = await redesign({ pool, fitter, config, job, Q, stop, soft, fail, runMs, onRecheck, onPoolJob: (id) => (poolJob = id) });
        if (!own) return unrefined();
      }
      const refined = await refineStudy({ pool, fitter, job, config, Q, stop, soft, onRefine, onFresh, runMs, onPoolJob: (id) => (poolJob = id) });
      if (!refined) return unrefined();
      if (paperFirst) fitter.call('drop', { job: first.job }).catch(() => {});
      refined.summary.refine_ms = performance.now() - t1;
      return { reply: own, paper: reply, refined, job, simulations_ms, run_ms: runMs, boot_runs };
    } catch (err) {
      pool.cancelJob(poolJob); // a failed fit or a forwarding error: stop the simulations too
      fitter.call('drop', { job }).catch(() => {});
      if (paperFirst) fitter.call('drop', { job: first.job }).catch(() => {});
      throw err;
    }
  })();
  promise.catch(() => {});
  return {
    promise,
    /** Whether the study is past its first picture and refining (a cancel() then keeps the best so far). */
    get refining() {
      return refining;
    },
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

/** The nominal run and the Q design points of `config` on the pool, each run forwarded, transferred,
 *  to the fit worker's study `job` (begun here); resolves once all are in. */
function runDesign({ pool, fitter, config, job, Q, fail, runMs, note = () => {}, onRun = () => {} }) {
  fitter.call('begin', { job, config }).catch(fail);
  return pool.run(config, studyTasks(Q), (task, flat, ms) => {
    runMs.push(ms);
    note(task, flat);
    fitter.call(task.kind === 'det' ? 'det' : 'point', { job, i: task.i, flat }, [flat.buffer]).catch(fail);
    onRun(task);
  });
}

/** After the paper's picture (startStudy's `paperFirst`): the adaptive study's own design and
 *  first fit, which its loop starts from; resolves to that fit's {summary, charts}, or to null when
 *  `soft` stopped it (the paper's picture stays), and rejects when `stop` did. */
async function redesign({ pool, fitter, config, job, Q, stop, soft, fail, runMs, onRecheck, onPoolJob }) {
  const either = stopper(); // a newer run or a failure (stop), or Cancel (soft)
  stop.promise.catch((err) => either.stop(err));
  soft.promise.catch((err) => either.stop(err));
  try {
    const sims = runDesign({ pool, fitter, config, job, Q, fail, runMs, onRun: onRecheck });
    onPoolJob(pool.job);
    await Promise.race([sims, either.promise]);
    const own = await fitSpread({ pool, fitter, job, config, stop: either, onPoolJob });
    return soft.stopped ? null : own;
  } catch (err) {
    if (err.name === 'AbortError' && soft.stopped && !stop.stopped) return null;
    throw err;
  }
}

/** Fits `output` (undefined: the config's) of run `job` in the fit worker, with the PDF, the bulk
 *  of a fit, spread over the pool's (idle) workers by blocks of times; resolves to the fit worker's
 *  {summary, charts}, the same numbers a fit in one piece gives. `onPoolJob(id)` learns the pool's
 *  job, so that Cancel can stop it; `stop` (a stopper) aborts the waiting. */
export async function fitSpread({ pool, fitter, job, config, output, stop, onPoolJob = () => {} }) {
  const t0 = performance.now();
  const race = (p) => Promise.race([p, stop.promise]);
  const inputs = fitter.call('pdf-inputs', { job, output, parts: pool.size });
  // the fit's statistics, Sobol indices, LOO error and spectra, in the fit worker while the pool
  // computes the PDF (its failure is the finish's to report: the finish then computes them itself)
  fitter.call('prepare', { job, output }).catch(() => {});
  const { rows, lo, hi, blocks, coef } = await race(inputs);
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
 *  While the fit worker feeds a batch (from the second on: the first often ends the loop), starts
 *  the loop or refits, the pool's workers but one run the points that follow ahead (runAhead): the next batch takes those already run and the pool
 *  runs only the rest; runs no batch asks for are dropped. The fit worker sees exactly the runs
 *  it asked for, so the report is the same. `Q`: the design's size (to run ahead from the start).
 *  `soft` stopped (Cancel): the runs stop and the fit worker assembles the best so far from what
 *  arrived. `stop` stopped (a failure, a newer run): rejects. Resolves to the fit worker's
 *  {summary, charts} of the adaptive report, or to null when `soft` stopped it before any fresh
 *  run reached the fit worker (the fit worker then still shows the first fit). */
export async function refineStudy({ pool, fitter, job, config, Q = null, stop, soft, onRefine = () => {}, onFresh = () => {}, runMs = [], onPoolJob = () => {} }) {
  const race = (p) => Promise.race([p, stop.promise, soft.promise]);
  const fail = (err) => stop.stop(err);
  // where the time went: the fit worker's steps and the batches' runs, in ms; the runs run ahead
  // and how many of them a batch took
  const ms = { begin_ms: 0, next_ms: 0, runs_ms: 0, feed_ms: 0, ahead_runs: 0, ahead_used: 0, sobol_ms: 0 };
  const timed = async (key, p) => {
    const t0 = performance.now();
    const v = await race(p);
    ms[key] += performance.now() - t0;
    return v;
  };
  const ahead = runAhead({ pool, config, counts: ms });
  const sent = { fresh: 0 }; // fresh runs forwarded to the fit worker
  // the fresh runs the loop may ask for in all: the budget left after the nominal run and the design
  let budget = Q === null ? 0 : config.max_runs - 1 - Q;
  try {
    // runs ahead at the tolerance the next batch will have (null: the plan's): the first batch's is
    // the plan's; each feed names the next one's (next_atol; looser once the loop's runs are settled)
    ahead.start(0, budget, null); // the first batch starts at fresh point 0
    let p = await timed('begin_ms', fitter.call('refine-begin', { job }));
    budget = p.max_runs - p.runs;
    onRefine(p);
    let from = 0; // the next batch's first point
    for (let fed = 0; ; fed++) {
      // while the fit worker refits, if it does, unless the last feed says the loop is over
      if (p.error > p.target_error && p.runs < p.max_runs) ahead.start(from, budget, p.next_atol ?? null);
      const next = await timed('next_ms', fitter.call('refine-next', { job }));
      ahead.stop();
      if (!next) break;
      const { start, count } = next;
      const atol = next.atol ?? null;
      await timed('runs_ms', runBatch({ pool, fitter, job, config, ahead, start, count, atol, fail, onFresh, runMs, onPoolJob, sent }));
      from = start + count;
      // the next batch follows this one, as large or cut by the budget: run it ahead during the
      // feed (at this batch's tolerance: if the feed names another, they are dropped), once a feed
      // has not ended the loop (a study certified by its first batch, as marr, would lose them
      // all, and on a busy machine they take CPU from the feed)
      if (fed > 0) ahead.start(from, Math.min(budget, start + 2 * count), atol);
      p = await timed('feed_ms', fitter.call('refine-feed', { job }));
      onRefine(p);
    }
    // the total Sobol indices asked for: the pick-freeze design after the loop (sobol-runs.js)
    if (config.sobol_total) await timed('sobol_ms', runSobolDesign({ pool, fitter, job, config, race, fail, onRun: () => onFresh(false), runMs, onPoolJob }));
  } catch (err) {
    if (err.name !== 'AbortError' || !soft.stopped) throw err;
  } finally {
    ahead.stop();
    ahead.clear();
  }
  // stopped before any fresh run arrived: no stated error to assemble, the first fit stays
  if (soft.stopped && sent.fresh === 0) return null;
  // not raced against `soft`: the fit worker answers once what it holds is assembled
  const reply = await Promise.race([fitter.call('refine-finish', { job }), stop.promise]);
  Object.assign(reply.summary, ms);
  return reply;
}

/** One batch, fresh points start..start+count at the integrator's `atol` (null: the plan's): the
 *  runs already run ahead at that tolerance go to the fit worker first (in order, so a batch cut
 *  short by Cancel keeps the most), the one in flight when it lands, and the pool runs the rest.
 *  Resolves once every run of the batch went to the fit worker. */
function runBatch({ pool, fitter, job, config, ahead, start, count, atol, fail, onFresh, runMs, onPoolJob, sent }) {
  let left = count;
  let allIn;
  const all = new Promise((resolve) => (allIn = resolve));
  const forward = (k, flat, ms) => {
    runMs.push(ms);
    fitter.call('fresh', { job, k, flat }, [flat.buffer]).catch(fail);
    sent.fresh += 1;
    left -= 1;
    onFresh(left === 0);
    if (left === 0) allIn();
  };
  const rest = [];
  for (let k = start; k < start + count; k++) {
    const run = ahead.take(k, atol);
    if (run) forward(k, run.flat, run.ms);
    // (null: the pool was stopped, and with it this batch)
    else if (ahead.flying(k, atol)) ahead.claim(k, atol).then((r) => r && forward(k, r.flat, r.ms));
    else rest.push({ kind: 'fresh', i: k, atol });
  }
  if (!rest.length) return all;
  // dealt from the first worker on: the others may be finishing a run ahead
  const sims = pool.run(config, rest, (task, flat, ms) => forward(task.i, flat, ms), { keep: true });
  onPoolJob(pool.job);
  return Promise.all([sims, all]);
}

/** Fresh runs ahead of the loop on every pool worker but the first (whose core the fit worker's
 *  feed needs; with one worker, none), one run per worker at a time so that stopping costs at most
 *  the runs in flight: start(from, end, atol) runs from, from + 1, … up to end (or until stop()) at
 *  the integrator's atol (null: the plan's), keeping each run for take(k, atol); a run still in
 *  flight is claim(k, atol)ed: a promise of it ({flat, ms}, or null if the pool dropped it). A run
 *  is only ever taken at the tolerance it ran at: start() at another drops those kept (a batch
 *  never mixes tolerances) and runs again from `from`. */
function runAhead({ pool, config, counts }) {
  const key = (k, atol) => `${k}@${atol}`;
  const done = new Map(); // key(k, atol) -> {flat, ms}
  const flights = new Map(); // key(k, atol) -> {worker, atol, landed, claimed}
  const workers = pool.workers.map((_, w) => w).slice(1);
  const self = {
    next: 0,
    end: 0,
    atol: null,
    on: false,
    start(from, end, atol) {
      if (atol !== self.atol) {
        done.clear();
        self.atol = atol;
        self.next = from;
      }
      self.next = Math.max(from, self.next);
      self.end = end;
      self.on = true;
      self.pump();
    },
    stop() {
      self.on = false;
    },
    clear() {
      done.clear();
    },
    flying: (k, atol) => flights.has(key(k, atol)),
    claim(k, atol) {
      const f = flights.get(key(k, atol));
      f.claimed = true;
      return f.landed;
    },
    take(k, atol) {
      const run = done.get(key(k, atol));
      if (run) {
        done.delete(key(k, atol));
        counts.ahead_used += 1;
      }
      return run;
    },
    pump() {
      for (const worker of workers) {
        if ([...flights.values()].some((f) => f.worker === worker)) continue;
        const atol = self.atol;
        while (self.next < self.end && (done.has(key(self.next, atol)) || flights.has(key(self.next, atol)))) self.next++;
        if (!self.on || self.next >= self.end) return;
        const k = self.next++;
        let run = null;
        const f = { worker, atol, claimed: false, landed: null };
        const sims = pool.run(config, [{ kind: 'fresh', i: k, atol }], (_, flat, ms) => (run = { flat, ms }), { workers: [worker], keep: true, spare: true });
        f.landed = sims.then(
          () => {
            counts.ahead_runs += 1;
            flights.delete(key(k, atol));
            if (f.claimed) counts.ahead_used += 1; // a batch took it in flight
            else if (atol === self.atol) done.set(key(k, atol), run); // kept for a batch
            self.pump();
            return run;
          },
          () => (flights.delete(key(k, atol)), null),
        );
        flights.set(key(k, atol), f);
      }
    },
  };
  return self;
}
