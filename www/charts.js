// Drawing a finished study's charts: the numbers come from the fit worker (Study.chartData()),
// the drawing (plotters in Rust) happens on this thread, into whichever canvases a page has.
import { engine } from './engine.js';
import { canvasBox, fitCanvas } from './dom.js';

/** The fit worker's {summary, charts: {meta, data}} as a Charts object to draw from (free() it when done). */
export function chartsOf(reply) {
  return new engine.Charts(reply.charts.meta, reply.charts.data);
}

/** The kinds of chart a Charts object draws, by the method that draws each. */
const DRAW = {
  heatmap: (c, canvas, dpr) => c.drawHeatmap(canvas, dpr),
  series: (c, canvas, dpr) => c.drawSeries(canvas, dpr),
  fft: (c, canvas, dpr) => c.drawFft(canvas, dpr),
  sobol: (c, canvas, dpr) => c.drawSobol(canvas, dpr),
  loo: (c, canvas, dpr, looWarn) => c.drawLoo(canvas, dpr, looWarn),
  mc: (c, canvas, dpr) => c.drawMonteCarlo(canvas, dpr),
};

/** Draws one chart of `charts` (kind: heatmap, series, fft, sobol, loo, mc) into `canvas`, sized to
 *  its box (or to `box`, its canvasBox() read before). */
export function drawChart(charts, kind, canvas, looWarn = 0.05, box = canvasBox(canvas)) {
  DRAW[kind](charts, canvas, fitCanvas(canvas, box), looWarn);
}

/** The simulator's canvases, by chart kind. */
export const SIMULATOR_CANVASES = { heatmap: 'pdf-heatmap', series: 'time-series', fft: 'fft-plot', sobol: 'sobol-plot', loo: 'loo-plot' };

/** Draws every chart of the simulator; `skip` names kinds another view owns for now (the preview's series). */
export function drawSimulator(charts, looWarn, { skip = [], mc = false } = {}) {
  const drawn = Object.entries(SIMULATOR_CANVASES).filter(([kind]) => !skip.includes(kind));
  if (mc && charts.hasMonteCarlo) drawn.push(['mc', 'mc-plot']);
  const canvases = drawn.map(([, id]) => document.getElementById(id));
  // every box read before any canvas is resized: one layout for all, not one per chart (a resize
  // makes the next read lay the page out again)
  const boxes = canvases.map(canvasBox);
  drawn.forEach(([kind], k) => drawChart(charts, kind, canvases[k], looWarn, boxes[k]));
}
