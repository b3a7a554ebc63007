// The simulator's downloads: statistics and heatmap as CSV, the whole result as JSON (from the
// fit worker, which holds the run), and the charts as PNG (from the canvases).

export function setDownloads(on) {
  document.querySelectorAll('[data-download]').forEach((b) => (b.disabled = !on));
}

export function save(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** Saves `kind` (stats-csv, heatmap-csv, json, png) of `run` ({job, config, summary, charts});
 *  `canvases`: the ids of the charts to save as PNG. */
export async function download(kind, { run, state, fitter, canvases }) {
  const base = `wheelrail-${state.preset || 'custom'}-${state.output}`;
  if (kind === 'stats-csv' || kind === 'heatmap-csv') {
    const text = await fitter.call('export', { job: run.job, kind });
    save(`${base}-${kind === 'stats-csv' ? 'stats' : 'heatmap'}.csv`, new Blob([text], { type: 'text/csv' }));
  } else if (kind === 'json') {
    const { pce, fft } = await fitter.call('export', { job: run.job, kind: 'json' });
    const whole = { state, config: run.config, summary: run.summary, pce, fft };
    save(`${base}.json`, new Blob([JSON.stringify(whole)], { type: 'application/json' }));
  } else if (kind === 'png') {
    for (const id of canvases) document.getElementById(id).toBlob((b) => b && save(`${base}-${id}.png`, b), 'image/png');
  }
}
