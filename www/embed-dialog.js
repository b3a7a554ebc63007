// The Embed dialog of the simulator page: the view on screen (its study as
// `wheelrail.getState()` holds it, one chart or all) as code for another page,
// with options (width, height, theme, controls), a live preview (an iframe of
// the embed) and two copy buttons: the iframe with its resize script, and the
// loader element (`embed-loader.js`). Touches only the dialog's DOM and the
// button that opens it (#embed-open).
import { toQuery, fromQuery, normalize } from './state.js';

const $ = (id) => document.getElementById(id);
const TITLES = {
  '': 'charts',
  'pdf-heatmap': 'PDF over time',
  'time-series': 'Time series',
  'fft-plot': 'Spectrum',
  'sobol-plot': 'Sobol indices',
  'loo-plot': 'Surrogate quality',
};
const DEFAULT_HEIGHT = 420;
const PREVIEW_DELAY_MS = 400;

/** The view state on screen: the page's, or the link's while the engine is still loading. */
function viewState() {
  const s = window.wheelrail && window.wheelrail.getState && window.wheelrail.getState();
  return normalize(s || fromQuery(location.search).partial);
}

/** The options as set, or the field at fault: {chart, width, height, theme, controls} | {error, field}. */
export function readOptions() {
  const width = $('embed-width').value.trim().replace(/px$/, '');
  const height = Number($('embed-height').value);
  const opts = { chart: $('embed-chart').value, width, height, theme: $('embed-theme').value, controls: $('embed-controls').checked };
  if (!/^\d{2,4}%?$/.test(width) || (width.endsWith('%') ? parseInt(width, 10) > 100 : +width < 100)) {
    return { error: `Width: “${width}” is not a width: give pixels from 100 (e.g. 640) or a percentage up to 100 % (e.g. 100%).`, field: 'width' };
  }
  if (!Number.isInteger(height) || height < 100 || height > 4000) {
    return { error: `Height: “${$('embed-height').value}” is outside 100–4000 px.`, field: 'height' };
  }
  return opts;
}

/** The page's query string for `opts` (the view state, then the frame: chart, theme, controls),
 *  without `embed`, as the loader's `data-wheelrail` takes it. */
export function embedQuery(state, opts) {
  const frame = new URLSearchParams();
  if (opts.chart) frame.set('chart', opts.chart);
  if (opts.theme !== 'auto') frame.set('theme', opts.theme);
  if (opts.controls) frame.set('controls', '1');
  const view = toQuery({ ...state, embed: false }).slice(1);
  return frame.toString() ? `${view}&${frame}` : view;
}

// attribute values keep their `&` as the contract's forms write them (a query's `&k=` is no
// character reference); quotes and tags are escaped
const attr = (s) => String(s).replace(/"/g, '&quot;').replace(/</g, '&lt;');

/** The embed's title: the page's name and the chart's. */
function titleOf(opts) {
  return `Wheel–rail friction under uncertainty: ${TITLES[opts.chart]}`;
}

/** The iframe code: the frame and a script that sizes it from the `wheelrail:height` messages
 *  of that frame only (`event.source`), so another frame cannot resize it. */
export function iframeCode(pageUrl, query, opts) {
  const src = `${pageUrl}?${query}&embed=1`;
  // the script finds its frame by id: a docs tool may wrap the frame or the script in a paragraph
  const id = `wheelrail-${opts.chart || 'charts'}-${Math.random().toString(36).slice(2, 7)}`;
  const frame = `<iframe id="${id}" src="${attr(src)}" title="${attr(titleOf(opts))}" width="${opts.width}" height="${opts.height}" style="border:0" loading="lazy"></iframe>`;
  const script = [
    '<script>',
    '(() => {',
    `  const frame = document.getElementById('${id}');`,
    "  addEventListener('message', (e) => {",
    "    if (e.source !== frame.contentWindow || !e.data || e.data.type !== 'wheelrail:height') return;",
    "    if (Number.isFinite(e.data.height) && e.data.height > 0) frame.style.height = e.data.height + 'px';",
    '  });',
    '})();',
    '</script>',
  ].join('\n');
  return `${frame}\n${script}`;
}

/** The loader code (docs/embedding.md): the element, then the loader's script; `width` and
 *  `height` only when they differ from the loader's defaults (100%, 420 px). */
export function loaderCode(loaderUrl, query, opts) {
  let value = query;
  if (opts.width !== '100%') value += `&width=${/%$/.test(opts.width) ? opts.width : `${opts.width}px`}`;
  if (opts.height !== DEFAULT_HEIGHT) value += `&height=${opts.height}`;
  return `<div data-wheelrail="${attr(value)}"></div>\n<script type="module" src="${attr(loaderUrl)}"></script>`;
}

/** Shows `message` under the field at fault (or clears both), marking it invalid. */
function showFieldError(field, message) {
  for (const f of ['width', 'height']) {
    const box = $(`embed-${f}-error`);
    const bad = f === field;
    box.hidden = !bad;
    box.textContent = bad ? message : '';
    $(`embed-${f}`).setAttribute('aria-invalid', String(bad));
  }
}

let previewTimer = 0;
let previewSrc = '';

/** Points the preview at `src` (after a pause, so that typing a width does not reload it at
 *  each key) and sizes it as the embed would be. */
function updatePreview(src, opts) {
  const frame = $('embed-preview');
  frame.style.width = /%$/.test(opts.width) ? opts.width : `${opts.width}px`;
  if (src === previewSrc) return;
  frame.style.height = `${opts.height}px`;
  clearTimeout(previewTimer);
  previewTimer = setTimeout(() => {
    previewSrc = src;
    frame.src = src;
  }, previewSrc ? PREVIEW_DELAY_MS : 0);
}

/** Writes both codes and the preview from the options (or the error of a field). */
export function refresh() {
  const opts = readOptions();
  showFieldError(opts.field, opts.error);
  if (opts.error) return;
  const query = embedQuery(viewState(), opts);
  const page = new URL('index.html', location.href).href;
  $('embed-iframe-code').value = iframeCode(page, query, opts);
  $('embed-loader-code').value = loaderCode(new URL('embed-loader.js', location.href).href, query, opts);
  // the preview computes with one simulation worker (embed-loader's workers=1): it shares the
  // reader's cores with this page
  updatePreview(`${page}?${query}&embed=1&workers=1`, opts);
}

/** Copies the textarea `id` holds, saying so in the dialog's status line. */
async function copy(id, what) {
  const text = $(id).value;
  try {
    await navigator.clipboard.writeText(text);
    $('embed-status').textContent = `${what} copied.`;
  } catch {
    $(id).select();
    $('embed-status').textContent = `${what} selected: copy it with Ctrl+C (the browser refused the clipboard).`;
  }
}

/** The preview follows the height its frame posts, as the copied code would. */
function followPreviewHeight() {
  addEventListener('message', (e) => {
    const frame = $('embed-preview');
    if (e.source !== frame.contentWindow || !e.data || e.data.type !== 'wheelrail:height') return;
    if (Number.isFinite(e.data.height) && e.data.height > 0) frame.style.height = `${e.data.height}px`;
  });
}

/** Opens the dialog (modal: Esc closes it) on the view now on screen. */
function open() {
  $('embed-status').textContent = '';
  refresh();
  $('embed-dialog').showModal();
  $('embed-chart').focus();
}

function wire() {
  const dialog = $('embed-dialog');
  const opener = $('embed-open');
  if (!dialog || !opener) return;
  opener.addEventListener('click', open);
  $('embed-close').addEventListener('click', () => dialog.close());
  // Esc closes the dialog (the browser's own), and only that: not the page's Esc, which cancels a study
  dialog.addEventListener('keydown', (e) => e.key === 'Escape' && e.stopPropagation());
  // focus goes back to the button that opened it, however the dialog closed (Esc, Close)
  dialog.addEventListener('close', () => {
    clearTimeout(previewTimer);
    previewSrc = '';
    $('embed-preview').src = 'about:blank'; // a closed preview stops computing
    opener.focus();
  });
  $('embed-form').addEventListener('input', refresh);
  $('embed-form').addEventListener('change', refresh);
  $('embed-form').addEventListener('submit', (e) => e.preventDefault());
  $('embed-copy-iframe').addEventListener('click', () => copy('embed-iframe-code', 'Iframe code'));
  $('embed-copy-loader').addEventListener('click', () => copy('embed-loader-code', 'Loader code'));
  followPreviewHeight();
}

wire();
