// A pool of module Web Workers running study tasks off the main thread.
// Tasks are dealt round-robin (worker w gets tasks w, w+n, ...); results arrive
// in any order. cancel() terminates the workers at once and starts fresh ones,
// so the page never waits for a simulation to finish.
//
// Several jobs may be out at once when the caller says so (`keep`): an adaptive
// study runs the next batch's fresh points speculatively on one worker while the
// fit worker feeds the batch before (runner.js). A job started without `keep`
// replaces the ones running: it stops them (the workers are restarted), except
// `spare` ones (speculation), which are only dropped: their run in flight ends by
// itself and nobody hears of it.
import { bootWorker } from './boot.js';

export class Pool {
  /** `module`: the compiled engine (WebAssembly.Module, or a promise of it), posted to each worker
   *  so none compiles it again. */
  constructor(size, module) {
    this.size = Math.max(1, size | 0);
    this.module = Promise.resolve(module);
    this.job = 0;
    this.jobs = new Map(); // job id -> {onResult, resolve, reject, pending, spare}
    this.workers = [];
    this.readyPromise = this.spawn();
  }

  spawn() {
    this.workers = [];
    this.startup = []; // per worker {created, script, module, ready}: ms since navigation start
    const readies = [];
    for (let k = 0; k < this.size; k++) {
      // the first workers were started by boot.js, as the page began to load
      const { worker: w, created, failed } = bootWorker('worker.js', `wheelrail-${k}`);
      readies.push(
        new Promise((resolve, reject) => {
          const first = (ev) => {
            if (ev.data && ev.data.ready) {
              w.removeEventListener('message', first);
              // when the worker's script ran, got the module and was ready, on this thread's clock
              const t = (at) => at - performance.timeOrigin;
              const s = ev.data.startup || {};
              this.startup[k] = { created, script: t(s.script), module: t(s.module), ready: t(s.ready) };
              resolve();
            } else if (ev.data && ev.data.error && ev.data.job === undefined) {
              w.removeEventListener('message', first);
              reject(new Error(ev.data.error));
            }
          };
          w.addEventListener('message', first);
          const fail = (e) => reject(new Error(`worker: ${e.message || 'failed to start'}`));
          if (failed) fail(failed);
          else w.addEventListener('error', fail, { once: true });
        }),
      );
      w.onmessage = (ev) => this.onMessage(ev.data);
      this.module.then((module) => w.postMessage({ module }), () => w.postMessage({ module: undefined }));
      this.workers.push(w);
    }
    return Promise.all(readies);
  }

  /** Runs tasks; onResult(task, Float64Array, ms) for each; resolves when all are done.
   *  `workers`: the indices of the workers to deal them to (all by default); `keep`: leave the jobs
   *  already out running (else they are replaced); `spare`: a job that a later one may drop.
   *  Typed arrays in a task are transferred to its worker, not copied. */
  run(config, tasks, onResult, { workers = null, keep = false, spare = false } = {}) {
    if (!keep) this.replace();
    const job = ++this.job;
    const on = workers || this.workers.map((_, k) => k);
    return new Promise((resolve, reject) => {
      const share = on.map(() => []);
      tasks.forEach((t, k) => share[k % on.length].push(t));
      const busy = share.filter((s) => s.length).length;
      if (busy === 0) return resolve();
      this.jobs.set(job, { onResult, resolve, reject, pending: busy, spare });
      on.forEach((w, k) => {
        if (!share[k].length) return;
        const transfer = share[k].flatMap((t) => Object.values(t).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer));
        this.workers[w].postMessage({ job, config, tasks: share[k] }, transfer);
      });
    });
  }

  /** The jobs out give way to a new one: spare ones are dropped, any other stops them all. */
  replace() {
    if ([...this.jobs.values()].some((j) => !j.spare)) return this.cancel();
    for (const [id, j] of this.jobs) {
      this.jobs.delete(id);
      j.reject(abort());
    }
  }

  onMessage(msg) {
    const cur = this.jobs.get(msg.job);
    if (!cur) return; // a stale message from a cancelled or dropped job
    if (msg.error) {
      this.jobs.delete(msg.job);
      this.restart();
      cur.reject(new Error(msg.error));
    } else if (msg.done) {
      cur.pending -= 1;
      if (cur.pending === 0) {
        this.jobs.delete(msg.job);
        cur.resolve();
      }
    } else {
      try {
        cur.onResult(msg.task, msg.flat, msg.ms);
      } catch (err) {
        this.jobs.delete(msg.job);
        this.restart();
        cur.reject(err);
      }
    }
  }

  /** Terminates every worker (any job still out rejects with an AbortError) and starts fresh ones. */
  restart() {
    for (const w of this.workers) w.terminate();
    const left = [...this.jobs.values()];
    this.jobs.clear();
    for (const j of left) j.reject(abort());
    this.readyPromise = this.spawn();
  }

  /** Stops job `job` (the value of `this.job` right after its run()) if it is still running. */
  cancelJob(job) {
    if (this.jobs.has(job)) this.cancel();
  }

  /** Stops every job at once (their promises reject with an AbortError). */
  cancel() {
    this.restart();
  }
}

function abort() {
  const e = new Error('cancelled');
  e.name = 'AbortError';
  return e;
}
