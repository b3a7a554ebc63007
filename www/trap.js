// What a worker says when the engine traps instead of answering. A trap (WebAssembly.RuntimeError)
// is either an allocation that failed (Rust's allocator aborts when the wasm memory cannot grow:
// the trap says only "unreachable") or a panic (a bug: console_error_panic_hook logs
// "panicked at …" on the console first). Either way the instance is left in an unknown state:
// the page must replace the worker, never call it again. Imported by the page's workers
// (worker.js, fit-worker.js, preview-worker.js).

let panic = null; // the last panic message the engine logged, until a trap takes it

// console_error_panic_hook calls console.error with the panic's message: keep it for the trap
const logError = console.error.bind(console);
console.error = (...args) => {
  const text = args.map(String).join(' ');
  if (/panicked at/.test(text)) panic = text;
  logError(...args);
};

/** The named error a worker posts for `err` (thrown by a call into the engine), given the engine's
 *  exports (`memory`) and what ran (`where`, e.g. 'a simulation'): {message, trap}. `trap` true:
 *  the worker must be replaced. Errors that are not traps keep their message (the engine's own,
 *  naming the field). */
export function engineError(err, engine, where) {
  const message = err && err.message ? err.message : String(err);
  if (!(err instanceof WebAssembly.RuntimeError)) return { message, trap: false };
  const said = panic;
  panic = null;
  // a panic, or a trap other than the abort of a failed allocation: a bug
  const bug = said || (/unreachable/.test(message) ? null : message);
  if (bug) return { message: `the engine failed in ${where} (an internal error; please report it with the link): ${bug.split('\n')[0]}`, trap: true };
  const bytes = engine && engine.memory ? engine.memory.buffer.byteLength : 0;
  const gb = (bytes / 2 ** 30).toFixed(1);
  return {
    message: `the study needs more memory than this browser gives a page: ${where} ran out of memory at ${gb} GB. Lower sample_rate or t_end (the samples of each run), the surrogate's samples, or the runs (order, points, max_runs).`,
    trap: true,
  };
}
