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
// for all charts. The README gives the parent's side of it; embed-loader.js is
// a parent that does it for any number of embeds (docs/embedding.md).
//
// For such a parent, politely (several embeds on one page):
// - `workers=N`: at most N simulation workers (boot.js, the inline script);
// - `lazy=1`: nothing is computed until the parent posts {type: 'wheelrail:start'};
//   {type: 'wheelrail:stop'} cancels the study in flight (its workers stop), and a
//   later start runs it again until one run is over;
// - to the parent, beside the height: `wheelrail:busy` {busy, workers} when it starts
//   or stops computing, `wheelrail:drawn` once the final picture is drawn,
//   `wheelrail:error` {error} when the page refuses its link (all with `chart`);
// - `chart=time-series` or `chart=fft-plot` show the nominal run alone: one
//   simulation, drawn at once, no study.
// Messages are accepted from the parent window only.
import { engine } from './engine.js';
import { fitCanvas, fmt } from './dom.js';
import { toConfig } from './state.js';
import { workersAsked } from './boot.js';

export const EMBED_CHARTS = ['pdf-heatmap', 'time-series', 'fft-plot', 'sobol-plot', 'loo-plot'];
export const THEMES = ['auto', 'light', 'dark'];

const q = new URLSearchParams(location.search);
const embedded = q.has('embed') && q.get('embed') !== '0';
const wanted = q.get('chart');
export const embedChart = embedded && EMBED_CHARTS.includes(wanted) ? wanted : null;
const inFrame = window.parent !== window;
const lazy = embedded && inFrame && q.get('lazy') === '1'; // (opened on its own, it runs at once)
/** The charts an embed draws from the nominal run alone. */
const NOMINAL_CHARTS = ['time-series', 'fft-plot'];
/** Whether this page is an embed of a chart of the nominal run alone (see above). */
export const nominalOnly = NOMINAL_CHARTS.includes(embedChart);

/** Posts {type, …detail, chart} to the parent, if this page is an embed in a frame. */
export function tell(type, detail = {}) {
  if (embedded && inFrame) window.parent.postMessage({ type, ...detail, chart: embedChart }, '*');
}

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

// wheelrail:start / wheelrail:stop from the parent: `asked` says whether the last was a start
const parentSays = { asked: !lazy, start: () => {}, stop: () => {} };
if (embedded && inFrame) {
  addEventListener('message', (e) => {
    if (e.source !== window.parent || !e.data) return;
    if (e.data.type === 'wheelrail:start') (parentSays.asked = true), parentSays.start();
    if (e.data.type === 'wheelrail:stop') (parentSays.asked = false), parentSays.stop();
  });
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

/** What the page refuses in an embed's link, beyond what the engine checks: `workers`, and a
 *  preset that is none of the engine's (`presets`: {name: [ids]}); a message naming it, or null. */
export function embedRefusal(state, presets) {
  if (!embedded) return null;
  if (q.has('workers') && workersAsked(q) === null) return `workers: '${q.get('workers')}' is not a whole number of workers ≥ 1`;
  if (q.has('chart') && !embedChart) return `chart: '${wanted}' is none of ${EMBED_CHARTS.join(', ')}`;
  if (state.preset && !presets[state.preset]) return `preset: '${state.preset}' is not one of the paper's cases (${Object.keys(presets).join(', ')})`;
  try {
    engine.checkConfig(toConfig(state));
  } catch (err) {
    return err.message || String(err);
  }
  return null;
}

/** Runs the page's first picture, `run()` (a promise), as the parent says: at once, or with
 *  `lazy=1` at each wheelrail:start until one is over (done, or failed: not cancelled); a
 *  wheelrail:stop calls `cancel()` while one is in flight. Returns the first run's promise. */
export function embedRuns(run, cancel) {
  if (!lazy) return run();
  let over = false;
  let current = null;
  return new Promise((resolve, reject) => {
    let first = true;
    parentSays.start = () => {
      if (over || current) return;
      current = run();
      current.then((s) => (over = !(s && s.cancelled)), (err) => (over = err.name !== 'AbortError')).finally(() => (current = null));
      if (first) current.then(resolve, reject);
      first = false;
    };
    parentSays.stop = () => current && cancel();
    if (parentSays.asked) parentSays.start();
  });
}

/** A StudyRun's transitions (app.js) told to the parent: busy while it computes, drawn once its
 *  final picture is (not when a stop kept the best so far). */
export function tellRunState(run, d, workers) {
  if (d.state === 'simulating') tell('wheelrail:busy', { busy: true, workers });
  if (!['done', 'cancelled', 'failed'].includes(d.state)) return;
  if (d.from !== 'idle') tell('wheelrail:busy', { busy: false, workers: 0 });
  if (d.state === 'done' && !run.stoppedBy) tell('wheelrail:drawn');
}

/** The nominal run of the page's study (one simulation on the pool) drawn into the embed's chart:
 *  the time series of the study's output, or its spectrum over the study's window. Resolves to
 *  {nominal: true, elapsed_ms}; `pool.cancel()` stops it (an AbortError). */
export async function drawNominal(pool, state, outputIds) {
  const t0 = performance.now();
  const config = toConfig(state);
  let flat = null;
  tell('wheelrail:busy', { busy: true, workers: 1 });
  try {
    await pool.run(config, [{ kind: 'det' }], (_, f) => (flat = f));
  } finally {
    tell('wheelrail:busy', { busy: false, workers: 0 });
  }
  const n = flat[0];
  // the run keeps every output, or (a study too big for a worker's memory: study::page_plan) the
  // spectrum's series and F_n, in the engine's order
  const kept = Math.floor((flat.length - 1 - n) / n) === outputIds.length ? outputIds : outputIds.filter((id) => id === config.fft.series || id === 'F_n');
  const output = embedChart === 'fft-plot' ? config.fft.series : config.output;
  const at = kept.indexOf(output);
  if (at < 0) throw new Error(`output: ${output} is not kept by the nominal run of so large a study; embed a smaller one`);
  const t = flat.subarray(1, 1 + n);
  const v = flat.subarray(1 + n + n * at, 1 + 2 * n + n * at);
  const canvas = document.getElementById(embedChart);
  if (embedChart === 'fft-plot') {
    const peaks = engine.drawOutputSpectrum(canvas, fitCanvas(canvas), output, t, v, config.fft.t0, config.fft.t1);
    say(canvas, 'the nominal run', `Amplitude spectrum of the nominal run's ${output} over ${fmt(config.fft.t0)}–${fmt(config.fft.t1)} s (Hann window), peaks at ${peaks.map(([f]) => fmt(f, 3)).join(', ')} Hz`);
  } else {
    engine.drawOutput(canvas, fitCanvas(canvas), output, t, v);
    const range = v.reduce(([lo, hi], x) => [Math.min(lo, x), Math.max(hi, x)], [Infinity, -Infinity]);
    say(canvas, 'the nominal run', `The nominal run's ${output} over ${fmt(t[0])}–${fmt(t[n - 1])} s (every input at its nominal value), from ${fmt(range[0])} to ${fmt(range[1])}`);
  }
  tell('wheelrail:drawn');
  return { nominal: true, elapsed_ms: performance.now() - t0 };
}

/** A nominal-run chart's note and text alternative (the page's own speak of the study's spread). */
function say(canvas, note, label) {
  const n = canvas.closest('figure').querySelector('.note');
  if (n) n.textContent = note;
  canvas.setAttribute('aria-label', label);
}
