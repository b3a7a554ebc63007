// The page's side of the fit worker (www/fit-worker.js): call(op, args,
// transfer) posts one request and resolves to its reply (or rejects with the
// engine's Error). Requests are answered in the order they were sent. If the
// engine traps (out of memory, or a bug: a panic; www/trap.js names which),
// the worker is replaced by a fresh one and `generation` goes up: the studies
// the old one held are gone.
import { bootWorker } from './boot.js';

export class Fitter {
  /** `module`: the compiled engine (WebAssembly.Module, or a promise of it), so the worker only
   *  instantiates it. */
  constructor(module) {
    this.module = Promise.resolve(module);
    this.rid = 0;
    this.generation = 0;
    this.pending = new Map();
    this.spawn();
  }

  spawn() {
    const entry = bootWorker('fit-worker.js', 'wheelrail-fit'); // boot.js's, at first
    const retell = entry.take();
    const w = entry.worker;
    w.onmessage = (ev) => {
      const m = ev.data;
      if (m.ready) return;
      if (m.fatal) return this.failAll(new Error(m.fatal));
      const p = this.pending.get(m.rid);
      if (p) {
        this.pending.delete(m.rid);
        if ('error' in m) p.reject(new Error(m.error));
        else p.resolve(m.value);
      }
      // the worker's message names the failure (fit-worker.js); whatever else waited on it fails alike
      if (m.trap) this.restart(new Error(m.error));
    };
    w.onerror = (e) => this.restart(new Error(`fit worker: ${e.message || 'failed'}`));
    this.module.then((module) => w.postMessage({ module }), () => w.postMessage({ module: undefined }));
    this.worker = w;
    retell();
  }

  restart(err) {
    this.worker.terminate();
    this.generation += 1;
    this.failAll(err);
    this.spawn();
  }

  failAll(err) {
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
  }

  call(op, args = {}, transfer = []) {
    const rid = ++this.rid;
    return new Promise((resolve, reject) => {
      this.pending.set(rid, { resolve, reject });
      this.worker.postMessage({ rid, op, ...args }, transfer);
    });
  }
}
