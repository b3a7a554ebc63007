// The one-line loader for documentation pages (docs/embedding.md):
//
//   <div data-wheelrail="preset=marr&chart=pdf-heatmap"></div>
//   <script type="module" src="https://HOST/PATH/embed-loader.js"></script>
//
// turns each such element into a sized, titled iframe of the simulator (`index.html` beside this
// file) in its embed mode. The value is the page's own query string without `embed`, plus the
// loader's `width` (CSS length, default 100%), `height` (initial px, default 420) and `title`.
// A value that does not parse, or that the page refuses (it says so in a `wheelrail:error`
// message), shows a readable error in its element alone.
//
// Politely, for several embeds on one page (www/embed.js is the page's side):
// - an iframe is created only once its element is near the viewport (IntersectionObserver);
// - each embed runs with `workers=1` unless it is the page's only one, and with `lazy=1`: it
//   computes only when told `wheelrail:start`;
// - at most BUDGET embeds compute at once (one per core but one, so the reader's own thread and
//   the fit workers keep a core; one at a time on two cores), the nominal-run charts first (one
//   simulation each), then in document order; an embed holds its turn until it says
//   `wheelrail:drawn` or `wheelrail:error`;
// - an embed scrolled away before it is drawn is told `wheelrail:stop` (its study is cancelled,
//   its workers stop) and gives its turn away; scrolled back, it is started again.
// Messages count only from the embed's own frame (`event.source`) and the page's origin.
// `globalThis.wheelrailEmbeds` shows the embeds' states (for tests and curious authors).

const PAGE = new URL('index.html', import.meta.url);
/** Keep in step with www/embed.js's EMBED_CHARTS. */
const CHARTS = { 'pdf-heatmap': 'PDF over time', 'time-series': 'time series of the nominal run', 'fft-plot': 'spectrum of the nominal run', 'sobol-plot': 'Sobol indices', 'loo-plot': 'leave-one-out error' };
const NOMINAL = ['time-series', 'fft-plot'];
const INTEGERS = ['order', 'points', 'seed', 'bins', 'samples', 'max_runs', 'workers'];
const NUMBERS = ['t0', 't1', 'target_error'];
const CHOICES = { chart: Object.keys(CHARTS), theme: ['light', 'dark', 'auto'], controls: ['0', '1'], adaptive: ['0', '1'] };
const TEXT = ['preset', 'scheme', 'output', 'fft', 'window', 'u', 'range', 'set'];
const LOADER = ['width', 'height', 'title'];
const KNOWN = [...TEXT, ...INTEGERS, ...NUMBERS, ...Object.keys(CHOICES), ...LOADER];
const NEAR = '300px 0px'; // how near the viewport an embed starts loading
const BUDGET = Math.max(1, (globalThis.navigator?.hardwareConcurrency || 2) - 1);

const isNumber = (s) => s.trim() !== '' && Number.isFinite(Number(s));
const list = (s, each) => s.split(',').every((tok) => tok !== '' && each(tok.split(':')));

/** What is wrong with one key's value, or null. */
function wrongValue(key, v) {
  if (CHOICES[key] && !CHOICES[key].includes(v)) return `${key}: '${v}' is none of ${CHOICES[key].join(', ')}`;
  if (INTEGERS.includes(key) && !(/^\d+$/.test(v) && (key !== 'workers' || Number(v) >= 1))) return `${key}: '${v}' is not a whole number${key === 'workers' ? ' ≥ 1' : ''}`;
  if (NUMBERS.includes(key) && !isNumber(v)) return `${key}: '${v}' is not a number`;
  if (key === 'u' && !list(v, (p) => p[0] && p.length <= 3 && p.slice(1).every(isNumber))) return `u: '${v}' is not a list of id:delta:alpha`;
  if (key === 'set' && !list(v, (p) => p.length === 2 && p[0] && isNumber(p[1]))) return `set: '${v}' is not a list of id:value`;
  if (key === 'range' && !(v.split(',').length === 2 && v.split(',').every(isNumber))) return `range: '${v}' is not lo,hi`;
  if (key === 'width' && !/^\d+(\.\d+)?(px|%|em|rem|vw|ch)?$/.test(v)) return `width: '${v}' is not a CSS length (e.g. 100%, 640px)`;
  if (key === 'height' && !(/^\d+$/.test(v) && Number(v) >= 50 && Number(v) <= 5000)) return `height: '${v}' is not a whole number of pixels in 50..5000`;
  if (key === 'title' && !v.trim()) return 'title: empty';
  if (TEXT.includes(key) && !v.trim()) return `${key}: empty`;
  return null;
}

/** Reads a data-wheelrail value: {page (the page's query, URLSearchParams), chart, width, height,
 *  title}; throws an Error naming the first key at fault. */
export function parseEmbed(value) {
  const q = new URLSearchParams(value.trim().replace(/^\?/, ''));
  const seen = new Set();
  for (const [key, v] of q) {
    if (key === 'embed' || key === 'lazy') throw new Error(`${key}: set by the loader, leave it out`);
    if (!KNOWN.includes(key)) throw new Error(`unknown key '${key}' (known: ${KNOWN.join(', ')})`);
    if (seen.has(key)) throw new Error(`${key}: given twice`);
    seen.add(key);
    const wrong = wrongValue(key, v);
    if (wrong) throw new Error(wrong);
  }
  const chart = q.get('chart');
  const out = { chart, width: q.get('width') || '100%', height: Number(q.get('height') || 420) };
  out.title = q.get('title') || `wheelrail: ${chart ? CHARTS[chart] : 'the study’s charts'}`;
  for (const key of LOADER) q.delete(key);
  out.page = q;
  return out;
}

/** The readable error an element shows instead of its embed. */
function showError(element, message) {
  const p = document.createElement('p');
  p.setAttribute('role', 'alert');
  p.className = 'wheelrail-error';
  p.style.cssText = 'border:2px solid #b00020;color:#b00020;background:#fff;padding:.75em 1em;font:14px/1.4 system-ui,sans-serif;margin:0';
  p.textContent = `wheelrail embed not shown: ${message}.`;
  const code = document.createElement('code');
  code.textContent = ` data-wheelrail="${element.dataset.wheelrail}"`;
  p.append(document.createElement('br'), code);
  element.replaceChildren(p);
}

const embeds = [];
const status = { budget: BUDGET, page: PAGE.href, embeds: [] };

/** One element's embed: its state ('error', 'waiting', 'loading', 'ready', 'computing', 'stopping',
 *  'drawn'),
 *  its iframe once near the viewport, and what its frame last said. */
function embedOf(element, index) {
  const e = { element, index, state: 'waiting', near: false, iframe: null, height: null, workers: 0, error: null };
  try {
    e.spec = parseEmbed(element.dataset.wheelrail || '');
  } catch (err) {
    fail(e, err.message);
    return e;
  }
  e.nominal = NOMINAL.includes(e.spec.chart);
  element.style.minHeight = `${e.spec.height}px`;
  return e;
}

function fail(e, message) {
  if (e.iframe && e.state === 'computing') e.iframe.contentWindow.postMessage({ type: 'wheelrail:stop' }, PAGE.origin);
  e.state = 'error';
  e.error = message;
  e.element.style.minHeight = '';
  showError(e.element, message);
}

function frameOf(e) {
  const q = new URLSearchParams(e.spec.page);
  q.set('embed', '1');
  q.set('lazy', '1');
  const others = embeds.filter((o) => o.state !== 'error').length > 1;
  if (others) q.set('workers', '1');
  const iframe = document.createElement('iframe');
  iframe.src = `${PAGE.href}?${q}`;
  iframe.title = e.spec.title;
  iframe.loading = 'lazy';
  iframe.style.cssText = `border:0;display:block;width:${e.spec.width};max-width:100%;height:${e.spec.height}px`;
  e.element.replaceChildren(iframe);
  e.iframe = iframe;
  e.state = 'loading';
}

/** Starts the embeds whose turn it is: near, ready, not drawn, within the budget. */
function schedule() {
  const order = embeds.filter((e) => e.state === 'ready' && e.near).sort((a, b) => b.nominal - a.nominal || a.index - b.index);
  let free = BUDGET - embeds.filter((e) => e.state === 'computing' || e.state === 'stopping').length;
  for (const e of order) {
    if (free <= 0) break;
    e.state = 'computing';
    e.iframe.contentWindow.postMessage({ type: 'wheelrail:start' }, PAGE.origin);
    free -= 1;
  }
  status.embeds = embeds.map(({ index, state, near, height, workers, error }) => ({ index, state, near, height, workers, error }));
}

function onSight(entries) {
  for (const entry of entries) {
    const e = embeds.find((x) => x.element === entry.target);
    if (!e || e.state === 'error') continue;
    e.near = entry.isIntersecting;
    if (e.near && !e.iframe) frameOf(e);
    if (!e.near && e.state === 'computing') {
      // it keeps its turn until it says it stopped (busy: false), so no other starts meanwhile
      e.iframe.contentWindow.postMessage({ type: 'wheelrail:stop' }, PAGE.origin);
      e.state = 'stopping';
    }
  }
  schedule();
}

/** A message from an embed's own frame (any other is ignored). */
function onMessage(ev) {
  if (ev.origin !== PAGE.origin || !ev.data || typeof ev.data.type !== 'string') return;
  const e = embeds.find((x) => x.iframe && ev.source === x.iframe.contentWindow);
  if (!e || e.state === 'error') return;
  const { type, height, busy, workers, error } = ev.data;
  if (e.state === 'loading') e.state = 'ready'; // its first message: the page listens now
  if (type === 'wheelrail:height' && Number.isFinite(height) && height > 0) {
    e.height = Math.min(Math.ceil(height), 20000);
    e.iframe.style.height = `${e.height}px`;
    e.element.style.minHeight = '';
  }
  if (type === 'wheelrail:busy') e.workers = busy ? Number(workers) || 0 : 0;
  if (type === 'wheelrail:busy' && !busy && e.state === 'stopping') e.state = 'ready';
  if (type === 'wheelrail:drawn') e.state = 'drawn';
  if (type === 'wheelrail:error') fail(e, String(error));
  schedule();
}

/** Finds the elements not seen yet (at load, and those a page adds later, e.g. a docs site's
 *  client-side navigation). */
function scan(sight) {
  const fresh = [...document.querySelectorAll('[data-wheelrail]')].filter((el) => !embeds.some((e) => e.element === el));
  for (const el of fresh) {
    const e = embedOf(el, embeds.length);
    embeds.push(e);
    if (e.state !== 'error') sight.observe(el);
  }
  if (fresh.length) schedule();
}

if (typeof document !== 'undefined' && !globalThis.wheelrailEmbeds) {
  globalThis.wheelrailEmbeds = status;
  addEventListener('message', onMessage);
  const sight = new IntersectionObserver(onSight, { rootMargin: NEAR });
  const go = () => {
    scan(sight);
    new MutationObserver(() => scan(sight)).observe(document.body, { childList: true, subtree: true });
  };
  if (document.body) go();
  else addEventListener('DOMContentLoaded', go, { once: true });
}
