// The pick-freeze design of an adaptive study with total Sobol indices asked for (config.sobol_total,
// the box; src/wasm/sobol_design.rs): once the refinement's loop is over, the fit worker names the
// design (`sobol-design`: {rows, count}, or null when none is run), the pool runs its points by index
// (each worker computes point j from the seed), and each run goes on, transferred, to the fit worker
// (`sobol`), whose `refine-finish` then places the indices, as the CLI's `pce --adaptive
// --sobol-total` does. No DOM.

/** Runs the design of fit-worker job `job`, if it names one; resolves once every run reached the fit
 *  worker (or at once when there is none). `race(p)` races the waits against the stops (Cancel: the
 *  design is left out of the report); `onRun()` after each run (progress), `onPoolJob(id)` the
 *  pool's job, so that Cancel can stop it. Resolves to the design's run count. */
export async function runSobolDesign({ pool, fitter, job, config, race, fail, onRun = () => {}, runMs = [], onPoolJob = () => {} }) {
  const design = await race(fitter.call('sobol-design', { job }));
  if (!design) return 0;
  const { rows, count } = design;
  const tasks = Array.from({ length: count }, (_, i) => ({ kind: 'sobol', i, rows }));
  const sims = pool.run(config, tasks, (task, flat, ms) => {
    runMs.push(ms);
    fitter.call('sobol', { job, k: task.i, flat }, [flat.buffer]).catch(fail);
    onRun();
  });
  onPoolJob(pool.job);
  await race(sims);
  return count;
}
