// Small DOM and promise helpers shared by the simulator (app.js) and the gallery (gallery.js).

export const $ = (id) => document.getElementById(id);

/** An element with attributes (`class`, `text`, or any attribute; true = present) and children. */
export function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const kid of kids) e.append(kid);
  return e;
}

/** A number for people: four significant digits, exponent form when tiny or huge, '–' for none. */
export function fmt(x, digits = 4) {
  if (x === null || x === undefined || Number.isNaN(x)) return '–';
  const a = Math.abs(x);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(2) : Number(x.toPrecision(digits)).toString();
}

/** A canvas's CSS box × devicePixelRatio: the bitmap size fitCanvas gives it. Reading it lays the
 *  page out if something changed since: read every canvas's box before resizing any. */
export function canvasBox(canvas) {
  const dpr = window.devicePixelRatio || 1;
  return { dpr, w: Math.max(1, Math.round(canvas.clientWidth * dpr)), h: Math.max(1, Math.round(canvas.clientHeight * dpr)) };
}

/** Sizes a canvas's bitmap to its CSS box × devicePixelRatio (crisp on high-DPI screens), or to
 *  `box` (its canvasBox(), read before); returns the ratio. */
export function fitCanvas(canvas, box = canvasBox(canvas)) {
  const { dpr, w, h } = box;
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  return dpr;
}

export function abortError(message = 'cancelled') {
  const e = new Error(message);
  e.name = 'AbortError';
  return e;
}

/** A promise that rejects when `stop(err)` is called: raced against the work, so Cancel and errors win at once. */
export function stopper() {
  let stop;
  const p = new Promise((_, reject) => (stop = reject));
  p.catch(() => {});
  const s = { promise: p, stopped: false, stop: (err) => ((s.stopped = true), stop(err)) };
  return s;
}

/** The field an engine error names: its message is "field: what is wrong". */
export const fieldOf = (msg) => (String(msg).match(/^([A-Za-z0-9_.\[\]]+):/) || [])[1];
