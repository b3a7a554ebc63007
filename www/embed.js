// Embedding: `?embed=1` shows the charts alone (app.js and style.css), and
// `?embed=1&chart=ID` one of them (ID: pdf-heatmap, time-series, fft-plot,
// sobol-plot or loo-plot); `&controls=1` shows the settings form beside them.
// `theme=light|dark|auto` (any page, default auto: the reader's prefers-color-scheme)
// sets the page's palette; the charts keep their white paper in both (their colours
// are chosen on white, and an SVG or PNG download looks the same in either theme).
// None of these changes the study. Inside an iframe the page posts its height to the
// parent whenever it changes, so the parent can size the iframe:
//
//   window.parent.postMessage({ type: 'wheelrail:height', height, chart }, '*')
//
// height: the document's height in CSS pixels; chart: the ID shown, or null
// for all charts. The README gives the parent's side of it.
export const EMBED_CHARTS = ['pdf-heatmap', 'time-series', 'fft-plot', 'sobol-plot', 'loo-plot'];
export const THEMES = ['auto', 'light', 'dark'];

const q = new URLSearchParams(location.search);
const embedded = q.has('embed') && q.get('embed') !== '0';
const wanted = q.get('chart');
export const embedChart = embedded && EMBED_CHARTS.includes(wanted) ? wanted : null;
export const embedTheme = THEMES.includes(q.get('theme')) ? q.get('theme') : 'auto';
export const embedControls = embedded && q.get('controls') === '1';

/** The load URL's parameters that are the page's frame, not its view state (the theme, and
 *  while `embeddedNow` the embed's chart and controls and the loader's workers and lazy), as
 *  `&k=v…`: app.js keeps them when it rewrites the URL with the view state, so a reload
 *  shows the same frame. */
export function embedQuery(embeddedNow = embedded) {
  const kept = new URLSearchParams();
  if (q.has('theme')) kept.set('theme', embedTheme);
  if (embeddedNow && embedChart) kept.set('chart', embedChart);
  if (embeddedNow && embedControls) kept.set('controls', '1');
  for (const k of ['workers', 'lazy']) if (embeddedNow && embedded && q.has(k)) kept.set(k, q.get(k));
  const s = kept.toString();
  return s ? `&${s}` : '';
}

function showOne(id) {
  const canvas = document.getElementById(id);
  const card = canvas && canvas.closest('.card');
  if (!card) return;
  document.body.classList.add('embed-one');
  card.classList.add('embed-chosen');
}

function postHeight() {
  let last = -1;
  const send = () => {
    const height = Math.ceil(document.documentElement.getBoundingClientRect().height);
    if (height === last) return;
    last = height;
    window.parent.postMessage({ type: 'wheelrail:height', height, chart: embedChart }, '*');
  };
  new ResizeObserver(send).observe(document.documentElement);
  send();
}

// auto leaves the palette to the reader's prefers-color-scheme (style.css)
if (embedTheme !== 'auto') document.documentElement.dataset.theme = embedTheme;
if (embedded) {
  // the class app.js sets once the engine is up, set here at once, so the first layout is already the embedded one
  document.body.classList.add('embed');
  if (embedControls) document.body.classList.add('embed-controls');
  if (embedChart) showOne(embedChart);
  if (window.parent !== window) postHeight();
}
