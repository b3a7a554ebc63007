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
//
// On the simulator, boot.js starts the first run's simulations before this module has run (job
// BOOT_JOB); the first run() of that config takes them (claimAhead): the results already in, and
// the others as they come, and runs nothing of its own.
import { bootWorker, bootStudy, BOOT_JOB, POOL_SIZE } from './boot.js';

const idOf = (task) => `${task.kind}:${task.i}`;

export class Pool {
  /** `module`: the compiled engine (WebAssembly.Module, or a promise of it), posted to each worker
   *  so none compiles it again. */
  constructor(size, module) {
    this.size = Math.max(1, size | 0);
    this.module = Promise.resolve(module);
    this.job = 0;
    this.jobs = new Map(); // job id -> {onResult, resolve, reject, pending, spare}
    this.workers = [];
    this.ahead = null; // boot.js's first run: {key, results: Map id -> {task, flat, ms}, claim}
    this.claimed = { job: null, tasks: 0 }; // the last run() that took boot.js's runs, and how many
    // the boot job first: spawn() retells the messages its workers sent before the pool took
    // them, and the boot job's results among them must find the job (else they read as stale)
    if (bootStudy && this.size === POOL_SIZE) this.adoptBoot();
    this.readyPromise = this.spawn(this.ahead ? 1 : 0);
  }

  /** Holds boot.js's first run (its workers are about to be taken): results wait for a claim. */
  adoptBoot() {
    const ahead = { key: JSON.stringify(bootStudy), results: new Map(), claim: null };
    this.ahead = ahead;
    this.jobs.set(BOOT_JOB, {
      spare: true,
      pending: this.size,
      onResult: (task, flat, ms) => (ahead.claim ? ahead.claim.deliver(task, flat, ms) : ahead.results.set(idOf(task), { task, flat, ms })),
      resolve: () => {},
      reject: (err) => {
        if (this.ahead === ahead) this.ahead = null;
        if (ahead.claim) ahead.claim.fail(err);
      },
    });
  }

  /** A run of `config` takes boot.js's runs of its tasks; returns {rest (the tasks to run), attach}
   *  or null. The boot job runs the nominal run and every design point, so while it is out those
   *  all come from it. */
  claimAhead(config, tasks) {
    const a = this.ahead;
    if (!a || a.key !== JSON.stringify(config)) return null;
    this.ahead = null;
    const out = this.jobs.has(BOOT_JOB);
    const want = new Set(tasks.map(idOf));
    const served = [...a.results.values()].filter((r) => want.has(idOf(r.task)));
    const rest = tasks.filter((t) => !(a.results.has(idOf(t)) || (out && (t.kind === 'det' || t.kind === 'point'))));
    const taken = tasks.length - rest.length;
    if (taken === 0) return null;
    return {
      rest,
      attach: (job, rec) => {
        this.claimed = { job, tasks: taken };
        let left = taken;
        const deliver = (task, flat, ms) => {
          if (this.jobs.get(job) !== rec || !want.has(idOf(task))) return;
          try {
            rec.onResult(task, flat, ms);
          } catch (err) {
            this.jobs.delete(job);
            this.restart();
            rec.reject(err);
            return;
          }
          if (--left === 0) this.partDone(job);
        };
        a.claim = {
          deliver,
          fail: (err) => {
            if (this.jobs.get(job) !== rec) return;
            this.jobs.delete(job);
            rec.reject(err);
          },
        };
        queueMicrotask(() => served.forEach((r) => deliver(r.task, r.flat, r.ms)));
      },
    };
  }

  /** `load`: the job parts each worker already holds (1: boot.js posted each its share). */
  spawn(load = 0) {
    this.workers = [];
    this.load = Array(this.size).fill(load); // per worker: the job parts posted to it and not yet over
    this.startup = []; // per worker {created, script, module, ready}: ms since navigation start
    const readies = [];
    for (let k = 0; k < this.size; k++) {
      // the first workers were started by boot.js, as the page began to load
      const entry = bootWorker('worker.js', `wheelrail-${k}`);
      const { worker: w, created, failed } = entry;
      const retell = entry.take();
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
      w.onmessage = (ev) => this.onMessage(ev.data, k);
      this.module.then((module) => w.postMessage({ module }), () => w.postMessage({ module: undefined }));
      this.workers.push(w);
      retell();
    }
    return Promise.all(readies);
  }

  /** Runs tasks; onResult(task, Float64Array, ms) for each; resolves when all are done.
   *  `workers`: the indices of the workers to deal them to (all by default); `keep`: leave the jobs
   *  already out running (else they are replaced); `spare`: a job that a later one may drop.
   *  Typed arrays in a task are transferred to its worker, not copied. */
  run(config, tasks, onResult, { workers = null, keep = false, spare = false } = {}) {
    if (!keep && this.broken) this.restart();
    const claim = this.claimAhead(config, tasks);
    if (!keep) this.replace(claim ? BOOT_JOB : null);
    const job = ++this.job;
    const on = workers || this.workers.map((_, k) => k);
    return new Promise((resolve, reject) => {
      const share = on.map(() => []);
      (claim ? claim.rest : tasks).forEach((t, k) => share[k % on.length].push(t));
      const busy = share.filter((s) => s.length).length;
      if (busy === 0 && !claim) return resolve();
      const rec = { onResult, resolve, reject, pending: busy + (claim ? 1 : 0), spare };
      this.jobs.set(job, rec);
      if (claim) claim.attach(job, rec);
      on.forEach((w, k) => {
        if (!share[k].length) return;
        const transfer = share[k].flatMap((t) => Object.values(t).filter((v) => ArrayBuffer.isView(v)).map((v) => v.buffer));
        this.workers[w].postMessage({ job, config, tasks: share[k] }, transfer);
        this.load[w] += 1;
      });
    });
  }

  /** The jobs out give way to a new one: spare ones are dropped (but `except`), any other stops
   *  them all. */
  replace(except = null) {
    if ([...this.jobs.values()].some((j) => !j.spare)) return this.cancel();
    for (const [id, j] of this.jobs) {
      if (id === except) continue;
      this.jobs.delete(id);
      j.reject(abort());
    }
  }

  /** One part of a job is done (a worker's share, or the runs it took from boot.js). */
  partDone(job) {
    const cur = this.jobs.get(job);
    if (!cur) return;
    cur.pending -= 1;
    if (cur.pending === 0) {
      this.jobs.delete(job);
      cur.resolve();
    }
  }

  /** How many workers are computing now (a job part posted and not over): what an embed tells its
   *  parent and the embeds' e2e test counts. */
  get computing() {
    return this.load.filter((n) => n > 0).length;
  }

  onMessage(msg, k) {
    if ((msg.done || msg.error) && msg.job !== undefined && this.load[k] > 0) this.load[k] -= 1;
    const cur = this.jobs.get(msg.job);
    if (!cur) {
      // a stale message from a cancelled or dropped job; if its engine trapped, the workers are
      // replaced before the next job that may stop the others (run without `keep`)
      if (msg.trap) this.broken = true;
      return;
    }
    if (msg.error) {
      this.jobs.delete(msg.job);
      // boot.js's first run failed (a bad link): the page's own run will say why; a trapped
      // engine (msg.trap: out of memory, or a bug) is never called again, whichever job it ran
      if (msg.job !== BOOT_JOB || msg.trap) this.restart();
      cur.reject(new Error(msg.error));
    } else if (msg.done) {
      this.partDone(msg.job);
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
    this.broken = false;
    for (const w of this.workers) w.terminate();
    const left = [...this.jobs.values()];
    this.jobs.clear();
    this.ahead = null;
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
