// The simulator's downloads: statistics and heatmap as CSV, the whole result as JSON (from the
// fit worker, which holds the run), the charts as PNG (redrawn at twice the screen's density at
// least, for print) and each chart as SVG (drawn in wasm by `Charts.svg`, the function
// `wheelrail plot` writes its SVG with: the same bytes for the same study and size).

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

/** The wasm `Charts` method drawing each chart canvas of the simulator. */
const DRAW = {
  'pdf-heatmap': (c, canvas, k) => c.drawHeatmap(canvas, k),
  'time-series': (c, canvas, k) => c.drawSeries(canvas, k),
  'fft-plot': (c, canvas, k) => c.drawFft(canvas, k),
  'sobol-plot': (c, canvas, k) => c.drawSobol(canvas, k),
  'loo-plot': (c, canvas, k, looWarn) => c.drawLoo(canvas, k, looWarn),
  'mc-plot': (c, canvas, k) => c.drawMonteCarlo(canvas, k),
};

/** The SVG's size for the chart on screen: its canvas's CSS size, within `wheelrail plot`'s
 *  allowed 200–8000 px. */
export function svgSize(id) {
  const canvas = document.getElementById(id);
  const fit = (v) => Math.min(8000, Math.max(200, Math.round(v)));
  return { width: fit(canvas.clientWidth), height: fit(canvas.clientHeight) };
}

/** Chart `id` of `charts` as an SVG document at its on-screen size (or `size`). */
export function chartSvg(charts, id, size = svgSize(id)) {
  return charts.svg(id, size.width, size.height);
}

/** Chart `id` redrawn into a canvas of its CSS size at `k` pixels per CSS pixel, as a PNG blob. */
function pngOf(charts, id, k, looWarn) {
  const shown = document.getElementById(id);
  const canvas = document.createElement('canvas');
  canvas.width = Math.max(2, Math.round(shown.clientWidth * k));
  canvas.height = Math.max(2, Math.round(shown.clientHeight * k));
  DRAW[id](charts, canvas, k, looWarn);
  return new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
}

/** Saves `kind` (stats-csv, heatmap-csv, json, png, svg) of `run` ({job, config, summary, charts});
 *  `canvases`: the ids of the charts to save as PNG; `chart`: the id of the chart to save as SVG. */
export async function download(kind, { run, state, fitter, canvases, chart, looWarn = 0.05 }) {
  const base = `wheelrail-${state.preset || 'custom'}-${state.output}`;
  if (kind === 'stats-csv' || kind === 'heatmap-csv') {
    const text = await fitter.call('export', { job: run.job, kind });
    save(`${base}-${kind === 'stats-csv' ? 'stats' : 'heatmap'}.csv`, new Blob([text], { type: 'text/csv' }));
  } else if (kind === 'json') {
    const { pce, fft } = await fitter.call('export', { job: run.job, kind: 'json' });
    const whole = { state, config: run.config, summary: run.summary, pce, fft };
    save(`${base}.json`, new Blob([JSON.stringify(whole)], { type: 'application/json' }));
  } else if (kind === 'png') {
    // print wants twice a standard screen's density; a denser screen keeps its own
    const k = Math.max(2, window.devicePixelRatio || 1);
    for (const id of canvases) {
      const blob = await pngOf(run.charts, id, k, looWarn);
      if (blob) save(`${base}-${id}.png`, blob);
    }
  } else if (kind === 'svg') {
    save(`${base}-${chart}.svg`, new Blob([chartSvg(run.charts, chart)], { type: 'image/svg+xml' }));
  }
}
