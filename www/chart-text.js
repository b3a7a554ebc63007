// Text alternatives of the charts: each canvas is described by a visually
// hidden paragraph (aria-describedby) holding what the chart shows and its
// key numbers, written by the engine from the same numbers the chart is drawn
// from (Charts.describe). app.js calls describeCharts(charts) wherever it
// draws the charts; while a run is under way the heatmap's text says that the
// picture is provisional (it follows the heatmap's note).
export const DESCRIBED = ['pdf-heatmap', 'time-series', 'fft-plot', 'sobol-plot', 'loo-plot'];

let lastHeatmap = '';

/** The hidden paragraph of a canvas, created on first use. */
function paragraph(id) {
  const pid = `${id}-text`;
  let p = document.getElementById(pid);
  if (!p) {
    const canvas = document.getElementById(id);
    if (!canvas) return null;
    p = document.createElement('p');
    p.id = pid;
    p.className = 'visually-hidden';
    canvas.after(p);
    canvas.setAttribute('aria-describedby', pid);
  }
  return p;
}

function put(id, text) {
  const p = paragraph(id);
  if (p && p.textContent !== text) p.textContent = text;
}

/** Writes every chart's text alternative from a Charts object (engine.Charts). */
export function describeCharts(charts, looThreshold) {
  let texts;
  try {
    texts = charts.describe(Number.isFinite(looThreshold) ? looThreshold : NaN);
  } catch {
    return;
  }
  for (const id of DESCRIBED) if (typeof texts[id] === 'string') put(id, texts[id]);
  lastHeatmap = texts['pdf-heatmap'] || '';
}

/** The heatmap's text alone, after `prefix`: the build-time first picture's (first-picture.js),
 *  whose other charts are not drawn yet. */
export function describeHeatmap(charts, prefix = '') {
  let text;
  try {
    text = charts.describe(NaN)['pdf-heatmap'];
  } catch {
    return;
  }
  if (typeof text !== 'string') return;
  lastHeatmap = prefix + text;
  put('pdf-heatmap', lastHeatmap);
}

function followProvisionalHeatmap() {
  const note = document.getElementById('heatmap-note');
  if (!note) return;
  new MutationObserver(() => {
    if (note.classList.contains('provisional')) put('pdf-heatmap', `Provisional picture while the runs arrive: ${note.textContent}.`);
    else if (lastHeatmap) put('pdf-heatmap', lastHeatmap);
  }).observe(note, { childList: true, characterData: true, subtree: true, attributes: true, attributeFilter: ['class'] });
}

for (const id of DESCRIBED) put(id, 'Not drawn yet: the first run is under way.');
followProvisionalHeatmap();
