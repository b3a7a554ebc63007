// A study's run on a page, as a small state machine with events: the simulator (app.js) subscribes
// to it, and so can any page with a pool and a fit worker (the gallery, lessons, embeds). The run
// starts the study on the pool and the fit worker (runner.js), paces the progress and the
// provisional pictures, and reports each step; its only DOM is the heatmap canvas it is given for
// the provisional picture. The subscribers draw the charts and write the page's text.
//
//   idle -> simulating -> fitting -> done                 (the paper's method)
//                                 -> refining -> done     (the adaptive study; a stop keeps the best so far)
//   simulating | fitting | refining -> cancelled | failed; idle -> failed (a bad config)
//
// Events (on(type, fn), called in order and synchronously: a listener's throw is the run's):
//   state    {state, from, status?, during?}: every transition (`status`: what the page may say of
//            a cancel; `during`: what failed, as in `error`)
//   progress {value?, max?, status?}: the progress bar's value and range, and the status line
//   picture  {kind: 'provisional', note, total}: a provisional heatmap was drawn into the canvas
//            {kind: 'paper', charts}: the adaptive study's first picture (the paper's surrogate): draw it
//            {kind: 'final', charts, job, generation, config, draw, stoppedBy}: the run's picture, held
//            by the fit worker's `job`; draw it unless `draw` is false (the paper's picture stays)
//   summary  {summary, first, status?}: the first picture's summary (first) or the run's
//   error    {error, status, during: 'config' | 'run' | 'drawing'}
import { engine } from './engine.js';
import { fitCanvas, fmt } from './dom.js';
import { startStudy, nextJob } from './runner.js';
import { chartsOf } from './charts.js';
import { DEFAULTS, paperConfig, defaultPoints } from './state.js';

// The progress bar and status are updated first PROGRESS_MS after Run, then at most every
// PROGRESS_EVERY_MS, none once the simulations' ETA is under PROGRESS_MS, and the "Fitting" status
// only once the fit has taken PROGRESS_MS: each update costs the page a frame, which competes with
// the workers for the cores (docs/page-speed.md).
const PROGRESS_MS = 100;
const PROGRESS_EVERY_MS = 250;
// The first provisional heatmap comes FIRST_PROVISIONAL_MS after Run unless the runs are about to
// end; later ones only while the ETA exceeds PROVISIONAL_MS (else the exact picture is moments
// away), at most every PROVISIONAL_MS and every PROVISIONAL_COST times the last draw's time: each
// costs this thread a draw and the page a frame, taken from the workers' cores
// (docs/page-speed.md). A long fit completes a provisional picture with every run after
// FIT_PICTURE_MS. In the load's first run the drawing code is cold, so the one early picture also
// warms it for the final charts.
const PROVISIONAL_MS = 250;
const PROVISIONAL_COST = 12;
const FIRST_PROVISIONAL_MS = 100;
const FIT_PICTURE_MS = 500;

/** The legal transitions: a run goes only forward, and ends once. */
const NEXT = {
  idle: ['simulating', 'failed'],
  simulating: ['fitting', 'cancelled', 'failed'],
  fitting: ['refining', 'done', 'cancelled', 'failed'],
  refining: ['done', 'cancelled', 'failed'],
  done: [],
  cancelled: [],
  failed: [],
};
export const RUN_STATES = Object.freeze(Object.keys(NEXT));

/** What stopped a refinement, as the status says it. */
const STOPPED = { cancel: 'Cancelled while refining', preview: 'Refinement stopped by the preview', setting: 'Refinement stopped by a new setting' };

/** What a summary of the paper's picture says of it: the paper's surrogate states no error of its
 *  PDF (`refining`: fresh runs are checking it now). */
export function paperPicture(refining) {
  return { picture: 'paper', pdf_error_max: null, refining };
}

/** One study's run: new StudyRun({pool, fitter, config, heatmap}), subscribe with on(), then
 *  start(), which resolves to the run's summary or rejects (an AbortError once cancelled). An
 *  adaptive study draws the paper's picture first, then refines; every summary says what its
 *  picture is (`picture`: 'paper' or 'adaptive') and its largest stated error (`pdf_error_max`,
 *  null for the paper's surrogate, which states none). */
export class StudyRun {
  constructor({ pool, fitter, config, heatmap = null }) {
    Object.assign(this, { pool, fitter, config, heatmap });
    this.state = 'idle';
    this.listeners = new Map();
    this.handle = null;
    this.shown = null; // the charts on screen while refining
    this.stoppedBy = null; // what stopped the refinement: 'cancel', 'preview' or 'setting'
    this.job = null;
  }

  /** Subscribes fn(detail) to `type`; returns the unsubscribe. */
  on(type, fn) {
    if (!this.listeners.has(type)) this.listeners.set(type, []);
    this.listeners.get(type).push(fn);
    return () => this.listeners.set(type, this.listeners.get(type).filter((f) => f !== fn));
  }

  emit(type, detail) {
    for (const fn of this.listeners.get(type) || []) fn(detail);
  }

  /** Moves to `next`; an illegal transition is a bug in the caller, so it throws. */
  to(next, detail = {}) {
    if (!NEXT[this.state].includes(next)) throw new Error(`StudyRun: no transition from ${this.state} to ${next}`);
    const from = this.state;
    this.state = next;
    this.emit('state', { ...detail, state: next, from });
  }

  /** Whether the study is past its first picture and refining (a cancel() then keeps the best so far). */
  get refining() {
    return !!this.handle && this.handle.refining;
  }

  /** Cancel, or (while refining) a drag (`preview`) or a new setting (`setting`): `reason` says which. */
  cancel(reason = 'cancel') {
    if (!this.handle) return;
    if (this.handle.refining && !this.stoppedBy) this.stoppedBy = reason;
    this.handle.cancel();
  }

  /** Stops at once, refining or not (a newer run takes over): start() rejects. */
  abort() {
    if (this.handle) this.handle.abort();
  }

  /** Runs the study; resolves to its summary. */
  async start() {
    this.study = this.check(); // this thread's: checks the config, S, Q, cond, the provisional picture
    this.begin();
    let result;
    try {
      result = await this.handle.promise;
    } catch (err) {
      throw this.stopped(err);
    }
    return this.finish(result);
  }

  /** The engine's Study of the config, or idle -> failed with the engine's error. */
  check() {
    try {
      const config = this.config;
      if (config === null || typeof config !== 'object' || Array.isArray(config)) throw new Error('config: expected an object with the pce options');
      return new engine.Study(config);
    } catch (err) {
      const error = err instanceof Error ? err : new Error(String(err));
      this.to('failed', { during: 'config' });
      this.emit('error', { error, status: 'Not run: fix the highlighted setting.', during: 'config' });
      throw error;
    }
  }

  /** idle -> simulating: the runs start on the pool. */
  begin() {
    const { config, study, pool } = this;
    this.generation = this.fitter.generation;
    this.t0 = performance.now();
    const Q = study.nPoints;
    Object.assign(this, { Q, total: Q + 1, adaptive: config.adaptive === true });
    this.maxRuns = config.max_runs ?? DEFAULTS.max_runs;
    this.targetError = config.target_error ?? DEFAULTS.target_error;
    // the first picture by the paper's method itself where the adaptive study's first design is the
    // paper's (the same points, quicker runs): the same numbers as the paper's method alone
    const paperQ = () => config.points ?? defaultPoints(study.parameterIds().length, config.order ?? DEFAULTS.order, config.scheme ?? DEFAULTS.scheme);
    this.paperFirst = this.adaptive && Q === paperQ() ? { config: paperConfig(config), job: nextJob() } : null;
    this.job = nextJob(); // the study's own (the adaptive study's, when the paper's comes first)
    this.pacing = { done: 0, freshDone: 0, recheckDone: 0, checking: false, refineAt: null, firstPicture: null };
    Object.assign(this.pacing, { scheduled: false, progressAt: this.t0, updates: 0, provisionalAt: -Infinity, every: PROVISIONAL_MS, timer: null, fittingTimer: null, over: false });
    this.firstCharts = null; // an adaptive study's first picture, shown while it refines
    this.firstSummary = null; // and its summary
    const { total } = this;
    // the runs are posted first: the listeners' DOM work below would otherwise delay them
    this.handle = startStudy({
      pool,
      fitter: this.fitter,
      config,
      job: this.job,
      Q,
      paperFirst: this.paperFirst,
      // keep the chosen output here (a copy); the runner hands the whole run to the fit worker
      note: (task, flat) => (task.kind === 'det' ? study.noteDeterministic(flat) : study.notePoint(task.i, flat)),
      onRun: () => this.onRun(),
      onFitting: () => this.onFitting(),
      onPartsOut: () => this.onPartsOut(),
      onFirstPicture: (reply, timing) => this.onFirstPicture(reply, timing),
      onRecheck: () => this.onRecheck(),
      onRefine: (p) => this.onRefine(p),
      onFresh: (last) => this.onFresh(last),
    });
    try {
      this.to('simulating', { S: study.basisSize, Q, cond: study.cond, adaptive: this.adaptive });
      this.emit('progress', { value: 0, max: total, status: `Running ${total} simulations on ${pool.size} worker${pool.size > 1 ? 's' : ''}…` });
    } catch (err) {
      this.handle.abort(); // a listener's throw is the run's: its runs stop
      throw err;
    }
  }

  /** A simulation is in: maybe a provisional picture, maybe the progress. */
  onRun() {
    const p = this.pacing;
    const { t0, total } = this;
    p.done += 1;
    // the picture before the progress text: drawing reads the canvas's size, which after a text
    // change would force a layout first
    const now = performance.now();
    if (!p.scheduled && p.done < total) {
      p.scheduled = true;
      const wait = p.firstPicture === null ? t0 + FIRST_PROVISIONAL_MS - now : p.provisionalAt + p.every - now;
      p.timer = setTimeout(() => this.provisional(), Math.max(0, wait));
    }
    // none when the runs are about to end: the next picture is the fit's
    const eta = ((now - t0) / p.done) * (total - p.done);
    if (this.progressDue(now) && eta >= PROGRESS_MS) {
      this.progressed(now);
      this.emit('progress', { value: p.done, status: `${p.done} of ${total} simulations · ${((now - t0) / 1000).toFixed(1)} s · ETA ${(eta / 1000).toFixed(1)} s` });
    }
  }

  /** Whether a progress update is due at `now`: the first PROGRESS_MS after Run, then every PROGRESS_EVERY_MS. */
  progressDue(now) {
    const p = this.pacing;
    return now - p.progressAt >= (p.updates ? PROGRESS_EVERY_MS : PROGRESS_MS);
  }

  progressed(now) {
    this.pacing.progressAt = now;
    this.pacing.updates += 1;
  }

  /** The provisional heatmap of the runs so far (`all`: every run is in, complete the one on screen). */
  provisional(all = false) {
    const p = this.pacing;
    const { study, total, heatmap } = this;
    p.scheduled = false;
    if (p.over || study.noted === 0 || !heatmap) return;
    const now = performance.now();
    const skipBelow = p.firstPicture === null ? PROGRESS_MS : PROVISIONAL_MS;
    if (!all && ((now - this.t0) / p.done) * (total - p.done) < skipBelow) return;
    const note = study.drawProvisional(heatmap, fitCanvas(heatmap));
    p.provisionalAt = performance.now();
    p.every = Math.max(PROVISIONAL_MS, PROVISIONAL_COST * (p.provisionalAt - now));
    if (p.firstPicture === null) p.firstPicture = p.provisionalAt - this.t0;
    this.emit('picture', { kind: 'provisional', note, total });
  }

  /** simulating -> fitting: every run is in. */
  onFitting() {
    const p = this.pacing;
    clearTimeout(p.timer); // the picture after the runs is decided below
    p.scheduled = true;
    this.to('fitting');
    const fitting = () => this.emit('progress', { value: this.total, status: `Fitting the surrogate to ${this.total} runs…` });
    p.fittingTimer = setTimeout(fitting, PROGRESS_MS);
  }

  /** The fit's PDF parts are out on the pool (their dispatch waited on this thread): a provisional
   *  picture on screen is completed with every run if the fit is still under way a while later. */
  onPartsOut() {
    const p = this.pacing;
    if (p.firstPicture !== null) p.timer = setTimeout(() => this.provisional(true), FIT_PICTURE_MS);
  }

  /** fitting -> refining: the adaptive study's first picture, the paper's surrogate. */
  onFirstPicture(reply, timing) {
    const p = this.pacing;
    p.over = true; // no provisional picture after this one
    clearTimeout(p.fittingTimer);
    this.to('refining');
    this.firstCharts = chartsOf(reply);
    this.shown = this.firstCharts;
    const td = performance.now();
    this.emit('picture', { kind: 'paper', charts: this.firstCharts });
    const drawn = performance.now();
    if (p.firstPicture === null) p.firstPicture = drawn - this.t0;
    this.firstSummary = { ...reply.summary, ...paperPicture(true), ...this.timed(timing, drawn, drawn - td) };
    const { total, maxRuns, targetError } = this;
    this.emit('progress', {
      max: maxRuns,
      value: this.paperFirst ? 0 : total,
      status: this.paperFirst
        ? `refining: the paper's picture is drawn; the adaptive study's ${total} design runs follow, then fresh runs check it (target error ${targetError})`
        : `refining: ${total} of ≤ ${maxRuns} runs, validating the surrogate (target error ${targetError})`,
    });
    this.emit('summary', { summary: this.firstSummary, first: true });
  }

  /** Where the time to the first picture went ({simulations_ms, run_ms, boot_runs} from the runner). */
  timed({ simulations_ms, run_ms, boot_runs }, drawn, draw_ms) {
    const run_mean_ms = run_ms.reduce((a, b) => a + b, 0) / run_ms.length;
    return { elapsed_ms: drawn - this.t0, first_picture_ms: drawn - this.t0, simulations_ms, run_mean_ms, workers: this.pool.size, boot_runs, draw_ms };
  }

  /** After the paper's picture, a run of the adaptive study's own design (the runs its loop starts from). */
  onRecheck() {
    const p = this.pacing;
    p.recheckDone += 1;
    const now = performance.now();
    if (!this.progressDue(now) && p.recheckDone < this.total) return;
    this.progressed(now);
    this.emit('progress', { value: p.recheckDone, status: `refining: ${p.recheckDone} of ≤ ${this.maxRuns} runs, the adaptive study's design at its tighter integrator tolerance` });
  }

  /** A batch was fed (or the loop began): the refinement's progress. */
  onRefine(progress) {
    this.pacing.refineAt = progress;
    this.pacing.checking = false;
    this.showRefining();
  }

  /** A fresh run is in; a batch's last is always shown, and that it is being checked: the feed takes a while. */
  onFresh(last) {
    const p = this.pacing;
    p.freshDone += 1;
    const now = performance.now();
    p.checking = last;
    if (last || this.progressDue(now)) {
      this.progressed(now);
      this.showRefining();
    }
  }

  /** "refining: 320 of ≤ 1000 runs, error 0.07 → 0.05" (the error once a batch has stated one). */
  showRefining() {
    const p = this.pacing.refineAt;
    if (!p) return;
    const runs = this.total + this.pacing.freshDone; // the fed ones and those of the batch out
    const err = p.rounds.length ? `error ${fmt(p.error)} → ${p.target_error}` : `validating the surrogate (target error ${p.target_error})`;
    this.emit('progress', { max: p.max_runs, value: runs, status: `refining: ${runs} of ≤ ${p.max_runs} runs, ${err}${this.pacing.checking ? '; checking the batch' : ''}` });
  }

  /** The pacing's timers stop and this thread's Study is freed. */
  over() {
    const p = this.pacing;
    p.over = true;
    clearTimeout(p.timer);
    clearTimeout(p.fittingTimer);
    this.study.free();
  }

  /** The study rejected: -> cancelled (an AbortError) or failed; returns the error to throw. */
  stopped(err) {
    this.over();
    if (this.firstCharts) this.firstCharts.free();
    // the paper's picture had been drawn: what the refinement reports (wheelrail.firstRefined)
    if (this.firstSummary) err.summary = { ...this.firstSummary, refining: false, cancelled: true };
    const { done } = this.pacing;
    const { total } = this;
    if (err.name === 'AbortError') {
      this.to('cancelled', { status: `Cancelled after ${done} of ${total} simulations${done === total ? ' (during the fit)' : ''}.` });
    } else {
      this.to('failed', { during: 'run' });
      this.emit('error', { error: err, status: done === total ? 'The fit failed.' : 'The run failed.', during: 'run' });
    }
    return err;
  }

  /** The study is over (refined, stopped while refining, or the paper's method): its picture, then
   *  -> done and the summary. */
  finish(result) {
    this.over();
    const { adaptive, total, paperFirst, firstSummary } = this;
    const { reply, refined } = result;
    // an adaptive study stopped before a fresh run arrived keeps the paper's picture, drawn already
    const unrefined = adaptive && !refined;
    let summary;
    try {
      const charts = refined ? chartsOf(refined) : this.firstCharts || chartsOf(reply);
      if (this.firstCharts && charts !== this.firstCharts) this.firstCharts.free();
      summary = refined ? { ...reply.summary, ...refined.summary, picture: 'adaptive', refining: false } : { ...reply.summary, ...paperPicture(false) };
      if (unrefined) Object.assign(summary, { adaptive: true, complete: false, cancelled: true, runs: total + this.pacing.freshDone });
      const td = performance.now();
      const config = unrefined && paperFirst ? paperFirst.config : this.config;
      this.emit('picture', { kind: 'final', charts, job: result.job, generation: this.generation, config, draw: !unrefined, stoppedBy: this.stoppedBy });
      summary.draw_ms = unrefined ? firstSummary.draw_ms : performance.now() - td;
      if (this.pacing.firstPicture === null) this.pacing.firstPicture = performance.now() - this.t0;
    } catch (err) {
      this.to('failed', { during: 'drawing' });
      this.emit('error', { error: err, status: 'Drawing the charts failed.', during: 'drawing' });
      throw err;
    }
    this.timings(summary, result);
    this.to('done');
    if (!adaptive) this.emit('progress', { value: total }); // (a short fit never showed its "Fitting" status)
    this.emit('summary', { summary, first: false, status: this.statusOf(summary, unrefined) });
    return summary;
  }

  /** Where the run's time went: all simulations in (wall clock), and one simulation's mean time in its worker. */
  timings(summary, result) {
    summary.elapsed_ms = performance.now() - this.t0;
    summary.first_picture_ms = this.pacing.firstPicture;
    summary.simulations_ms = result.simulations_ms;
    summary.run_mean_ms = result.run_ms.reduce((a, b) => a + b, 0) / result.run_ms.length;
    summary.workers = this.pool.size;
    summary.boot_runs = result.boot_runs; // simulations started by boot.js as the page loaded
  }

  /** What the status says of a finished run. */
  statusOf(summary, unrefined) {
    const why = STOPPED[this.stoppedBy || 'cancel'];
    const s = (summary.elapsed_ms / 1000).toFixed(2);
    if (!this.adaptive) return `Done: ${this.total} simulations and the fit in ${s} s.`;
    if (unrefined) return `${why}, before any fresh run: the paper's surrogate, which states no error.`;
    if (summary.complete) return `Done: adaptive study, ${summary.runs} simulations in ${s} s, largest stated error ${fmt(summary.pdf_error_max)}.`;
    return `${why}: the best so far, ${summary.runs} simulations, largest stated error ${fmt(summary.pdf_error_max)}.`;
  }
}
