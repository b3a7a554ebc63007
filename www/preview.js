// The live preview: while a slider is dragged, the deterministic model reruns in its own worker
// (preview-worker.js) and the time-series chart shows the chosen output and μ_total of the latest
// run, over a pinned run in grey. One run is in flight at most and one waits, the latest: a newer
// value replaces the waiting one (whose promise rejects with an AbortError), never queues behind
// it, so the picture follows the hand and the last value is the last drawn.
import { engine } from './engine.js';
import { abortError, fitCanvas } from './dom.js';

/** A run packs as [n, t (n), output (n), μ_total (n), steps] (src/wasm/preview.rs). */
export const stepsOf = (run) => run[run.length - 1];

export class Previewer {
  /** `module`: the compiled engine; `onRun(req, run, ms)`: a run came back (draw it), called
   *  after the next waiting request has been sent, so the worker computes while this thread draws. */
  constructor(module, onRun) {
    this.onRun = onRun;
    this.rid = 0;
    this.inFlight = null;
    this.waiting = null;
    this.module = module;
    this.spawn();
  }

  spawn() {
    this.worker = new Worker(new URL('./preview-worker.js', import.meta.url), { type: 'module', name: 'wheelrail-preview' });
    this.worker.onmessage = (ev) => this.onMessage(ev.data);
    this.worker.onerror = (e) => this.failAll(new Error(`preview: the worker failed (${e.message || 'no message'})`));
    this.worker.postMessage({ module: this.module });
  }

  /** The worker is gone: every request still open rejects. */
  failAll(err) {
    for (const req of [this.inFlight, this.waiting]) if (req) req.reject(err);
    this.inFlight = null;
    this.waiting = null;
  }

  /** Asks for a run with `set` of `output`; resolves to whatever onRun returned for it, or rejects
   *  (the engine's Error naming the id, or an AbortError when a newer request replaced it). */
  request(set, output) {
    return new Promise((resolve, reject) => {
      const req = { rid: ++this.rid, set: { ...set }, output, resolve, reject, t0: performance.now() };
      if (!this.inFlight) return this.send(req);
      if (this.waiting) this.waiting.reject(abortError('superseded by a newer preview'));
      this.waiting = req;
    });
  }

  /** Whether nothing is running or waiting. */
  get idle() {
    return !this.inFlight && !this.waiting;
  }

  send(req) {
    this.inFlight = req;
    this.worker.postMessage({ rid: req.rid, set: req.set, output: req.output });
  }

  onMessage(msg) {
    const req = this.inFlight;
    if (!req || msg.rid !== req.rid) return;
    this.inFlight = null;
    // a trapped engine (out of memory, or a bug: www/trap.js) is never called again: a fresh worker
    if (msg.trap) {
      this.worker.terminate();
      this.spawn();
    }
    if (this.waiting) {
      const next = this.waiting;
      this.waiting = null;
      this.send(next);
    }
    if (msg.error) return req.reject(new Error(msg.error));
    try {
      req.resolve(this.onRun(req, msg.run, msg.ms));
    } catch (err) {
      req.reject(err);
    }
  }
}

/** Draws a preview run of `output` into the canvas, over `pinned` (a run, or null) in grey. */
export function drawPreview(canvas, output, run, pinned) {
  engine.drawPreview(canvas, fitCanvas(canvas), output, run, pinned || undefined);
}
