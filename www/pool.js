// A pool of module Web Workers running study tasks off the main thread.
// Tasks are dealt round-robin (worker w gets tasks w, w+n, ...); results arrive
// in any order. cancel() terminates the workers at once and starts fresh ones,
// so the page never waits for a simulation to finish.

export class Pool {
  /** `module`: the compiled engine (WebAssembly.Module), posted to each worker so none compiles it again. */
  constructor(size, module) {
    this.size = Math.max(1, size | 0);
    this.module = module;
    this.job = 0;
    this.current = null;
    this.workers = [];
    this.readyPromise = this.spawn();
  }

  spawn() {
    this.workers = [];
    const readies = [];
    for (let k = 0; k < this.size; k++) {
      const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module', name: `wheelrail-${k}` });
      readies.push(
        new Promise((resolve, reject) => {
          const first = (ev) => {
            if (ev.data && ev.data.ready) {
              w.removeEventListener('message', first);
              resolve();
            } else if (ev.data && ev.data.error && ev.data.job === undefined) {
              w.removeEventListener('message', first);
              reject(new Error(ev.data.error));
            }
          };
          w.addEventListener('message', first);
          w.addEventListener('error', (e) => reject(new Error(`worker: ${e.message || 'failed to start'}`)), { once: true });
        }),
      );
      w.onmessage = (ev) => this.onMessage(ev.data);
      w.postMessage({ module: this.module });
      this.workers.push(w);
    }
    return Promise.all(readies);
  }

  /** Runs tasks; onResult(task, Float64Array, ms) for each; resolves when all are done. */
  run(config, tasks, onResult) {
    if (this.current) this.cancel();
    const job = ++this.job;
    return new Promise((resolve, reject) => {
      const share = this.workers.map(() => []);
      tasks.forEach((t, k) => share[k % this.workers.length].push(t));
      const busy = share.filter((s) => s.length).length;
      this.current = { job, onResult, resolve, reject, pending: busy };
      if (busy === 0) {
        this.current = null;
        resolve();
        return;
      }
      this.workers.forEach((w, k) => {
        if (share[k].length) w.postMessage({ job, config, tasks: share[k] });
      });
    });
  }

  onMessage(msg) {
    const cur = this.current;
    if (!cur || msg.job !== cur.job) return; // a stale message from a cancelled job
    if (msg.error) {
      this.current = null;
      this.restart();
      cur.reject(new Error(msg.error));
    } else if (msg.done) {
      cur.pending -= 1;
      if (cur.pending === 0) {
        this.current = null;
        cur.resolve();
      }
    } else {
      try {
        cur.onResult(msg.task, msg.flat, msg.ms);
      } catch (err) {
        this.current = null;
        this.restart();
        cur.reject(err);
      }
    }
  }

  restart() {
    for (const w of this.workers) w.terminate();
    this.readyPromise = this.spawn();
  }

  /** Stops job `job` (the value of `this.job` right after its run()) if it is still the running one. */
  cancelJob(job) {
    if (this.current && this.current.job === job) this.cancel();
  }

  /** Stops the running job at once (its promise rejects with an AbortError). */
  cancel() {
    const cur = this.current;
    this.current = null;
    this.restart();
    if (cur) {
      const e = new Error('cancelled');
      e.name = 'AbortError';
      cur.reject(e);
    }
  }
}
