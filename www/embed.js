// Embedding: `?embed=1` shows the charts alone (app.js and style.css), and
// `?embed=1&chart=ID` one of them (ID: pdf-heatmap, time-series, fft-plot,
// sobol-plot or loo-plot). Inside an iframe the page posts its height to the
// parent whenever it changes, so the parent can size the iframe:
//
//   window.parent.postMessage({ type: 'wheelrail:height', height, chart }, '*')
//
// height: the document's height in CSS pixels; chart: the ID shown, or null
// for all charts. The README gives the parent's side of it.
export const EMBED_CHARTS = ['pdf-heatmap', 'time-series', 'fft-plot', 'sobol-plot', 'loo-plot'];

const q = new URLSearchParams(location.search);
const embedded = q.has('embed') && q.get('embed') !== '0';
const wanted = q.get('chart');
export const embedChart = embedded && EMBED_CHARTS.includes(wanted) ? wanted : null;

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

if (embedded) {
  // the class app.js sets once the engine is up, set here at once, so the first layout is already the embedded one
  document.body.classList.add('embed');
  if (embedChart) showOne(embedChart);
  if (window.parent !== window) postHeight();
}
