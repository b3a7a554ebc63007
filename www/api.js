// window.wheelrail, the page's interface for embedding pages and tests (docs/MODEL.md, the page's
// programming interface): ready, run(config), getState(), setState(state), preview({set}), cancel().
// The names are a contract: extend them, never rename.

/** Installs window.wheelrail; `impl` supplies the behaviour once the engine is up. Returns
 *  {resolve, reject} for the ready promise. */
export function installApi(impl) {
  let resolveReady, rejectReady;
  const ready = new Promise((res, rej) => {
    resolveReady = res;
    rejectReady = rej;
  });
  ready.catch(() => {});
  window.wheelrail = {
    ready,
    /** Runs a study (config: the CLI's pce option names) through the page; resolves to a summary. */
    run: (config) => ready.then(() => impl.run(config)),
    getState: () => impl.getState(),
    /** Sets the view state (controls and URL) and shows it (runs the study). */
    setState: (s) => ready.then(() => impl.setState(s)),
    /** Reruns the deterministic model with `set` ({id: value}, over the current values); resolves
     *  to {elapsed_ms, steps} once the time-series chart shows that run, or rejects naming the id. */
    preview: (req) => ready.then(() => impl.preview(req)),
    cancel: () => impl.cancel(),
  };
  return { resolve: resolveReady, reject: rejectReady };
}
