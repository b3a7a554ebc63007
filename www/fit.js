// The page's side of the fit worker (www/fit-worker.js): call(op, args,
// transfer) posts one request and resolves to its reply (or rejects with the
// engine's Error). Requests are answered in the order they were sent.
export class Fitter {
  /** `module`: the compiled engine (WebAssembly.Module), so the worker only instantiates it. */
  constructor(module) {
    this.rid = 0;
    this.pending = new Map();
    this.worker = new Worker(new URL('./fit-worker.js', import.meta.url), { type: 'module', name: 'wheelrail-fit' });
    this.readyPromise = new Promise((resolve, reject) => {
      this.worker.onmessage = (ev) => {
        const m = ev.data;
        if (m.ready) return resolve();
        if (m.fatal) {
          reject(new Error(m.fatal));
          return this.failAll(new Error(m.fatal));
        }
        const p = this.pending.get(m.rid);
        if (!p) return;
        this.pending.delete(m.rid);
        if ('error' in m) p.reject(new Error(m.error));
        else p.resolve(m.value);
      };
      this.worker.onerror = (e) => {
        const err = new Error(`fit worker: ${e.message || 'failed'}`);
        reject(err);
        this.failAll(err);
      };
    });
    this.readyPromise.catch(() => {});
    this.worker.postMessage({ module });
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
