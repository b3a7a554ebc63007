// Checks the lessons' claims in a worker (lesson-worker.js), one at a time, in the order asked:
// `check(claim, tag)` resolves to the engine's {id, text, kind, value, expected, unit, holds}.
// Answers are kept by the claim's JSON (the same claim gives the same numbers), so the page's
// claims, its check questions and wheelrailLessons.check share one run each. `drop(tag)` forgets
// the claims still waiting under that tag (a lesson left for another).

export class ClaimChecker {
  constructor(module) {
    this.module = module; // a promise of the compiled engine
    this.done = new Map(); // claim JSON -> promise of its result
    this.queue = [];
    this.busy = null;
    this.rid = 0;
    this.worker = null;
  }

  start() {
    this.worker = new Worker(new URL('./lesson-worker.js', import.meta.url), { type: 'module', name: 'wheelrail-lessons' });
    this.worker.onmessage = (ev) => this.answer(ev.data);
    this.worker.addEventListener('error', (ev) => this.fail(ev.message || 'the lessons worker failed to start'));
    this.module.then((module) => this.worker.postMessage({ module }), (err) => this.fail(String(err)));
  }

  check(claim, tag = null) {
    const json = JSON.stringify(claim);
    if (!this.done.has(json)) {
      const p = new Promise((resolve, reject) => this.queue.push({ json, tag, resolve, reject }));
      this.done.set(json, p);
      p.catch(() => this.done.delete(json)); // a dropped or failed claim may be asked again
      this.next();
    }
    return this.done.get(json);
  }

  drop(tag) {
    const gone = this.queue.filter((q) => q.tag === tag);
    this.queue = this.queue.filter((q) => q.tag !== tag);
    for (const q of gone) q.reject(new Error('dropped'));
  }

  next() {
    if (this.busy || !this.queue.length) return;
    if (!this.worker) this.start();
    this.busy = this.queue.shift();
    this.busy.rid = ++this.rid;
    this.worker.postMessage({ rid: this.busy.rid, claim: this.busy.json });
  }

  answer({ rid, result, error, trap }) {
    const job = this.busy;
    if (!job || job.rid !== rid) return;
    this.busy = null;
    if (error) job.reject(new Error(error));
    else job.resolve(result);
    if (trap) this.restart();
    this.next();
  }

  /** The worker failed as a whole: what it held fails with `message`, and a new one takes the rest. */
  fail(message) {
    const job = this.busy;
    this.busy = null;
    if (job) job.reject(new Error(message));
    this.restart();
    this.next();
  }

  restart() {
    if (this.worker) this.worker.terminate();
    this.worker = null;
  }
}
