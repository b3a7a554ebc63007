// The default view's first picture, computed at build time by this engine
// (scripts/first-picture.mjs writes it, boot.js fetches it: docs/page-speed.md, "The first
// picture at build time"). The page draws its heatmap as soon as this thread's engine is up,
// computes the study as on any visit, and compares the heatmap it computes with it, bit for bit:
// the same, the computed one is not drawn again; different, the computed one is drawn and the
// mismatch reported (the console and the summary's `first_picture`). Its only DOM is the canvas
// it is given.
//
// `wheelrail.firstPicture` is `promise`: {source: 'build' | 'engine', ms} when the load's first
// heatmap is drawn (ms since navigation start; a build-time one's draw_ms too), null if the load
// draws none; the mark wheelrail-first-picture is set then.
import { engine } from './engine.js';
import { bootStudy, buildPicture } from './boot.js';
import { canvasBox, fitCanvas } from './dom.js';

export const FORMAT = 'wheelrail first picture 1';

/** The file's bytes read: {config, meta, data} (the layout is scripts/first-picture.mjs's), or
 *  null when they are not a picture of this format. */
export function readPicture(bytes) {
  try {
    const n = new DataView(bytes).getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(bytes, 4, n)));
    if (header.format !== FORMAT) return null;
    // a Float64Array reads the platform's byte order: little-endian on every browser's hardware
    const data = new Float64Array(bytes, Math.ceil((4 + n) / 8) * 8);
    return { config: header.config, meta: header.meta, data };
  } catch {
    return null;
  }
}

/** The first difference between two heatmaps' numbers ({meta, data}, Charts.heatmapData()), as
 *  text, or null when they are the same bits. */
export function difference(a, b) {
  if (a.meta !== b.meta) return 'their labels, counts or shading differ';
  if (a.data.length !== b.data.length) return `${a.data.length} numbers against ${b.data.length}`;
  const x = new Uint32Array(a.data.buffer, a.data.byteOffset, 2 * a.data.length);
  const y = new Uint32Array(b.data.buffer, b.data.byteOffset, 2 * b.data.length);
  for (let k = 0; k < x.length; k++) if (x[k] !== y[k]) return `number ${k >> 1} of ${a.data.length}: ${a.data[k >> 1]} against ${b.data[k >> 1]}`;
  return null;
}

/** The load's first picture: new FirstPicture(canvas) (its study: boot.js's), then show() once this thread's
 *  engine is up and check(charts) when the computed picture is in. `state`: 'none' (no build-time
 *  picture on this visit), 'waiting' (its file is still coming), 'shown' (drawn, not checked yet),
 *  'verified', 'mismatch', 'stopped' (the study stopped before it was checked). */
export class FirstPicture {
  constructor(canvas, config = bootStudy) {
    this.canvas = canvas;
    this.config = config;
    this.charts = null;
    this.verdict = null;
    this.state = buildPicture ? 'waiting' : 'none';
    this.promise = new Promise((resolve) => (this.resolve = resolve));
  }

  /** Resolves once the build-time picture's file is in (its bytes reach this thread in tasks of
   *  their own, which a busy thread may run late), or after `ms` (then show() draws it when it
   *  comes); at once when none is coming or it is in. */
  arrival(ms) {
    if (this.state !== 'waiting' || buildPicture.bytes) return Promise.resolve();
    return Promise.race([buildPicture.promise, new Promise((resolve) => setTimeout(resolve, ms))]);
  }

  /** Whether a build-time picture is, or may soon be, on screen (the run draws no provisional one). */
  get expected() {
    return this.state === 'waiting' || this.state === 'shown';
  }

  /** Draws the build-time picture now if its file is in, or when it arrives (if the computed
   *  picture has not come first); `onShown()` then writes what the page says of it. */
  show(onShown) {
    if (this.state !== 'waiting') return;
    const draw = (bytes) => {
      if (this.state !== 'waiting') return;
      const picture = bytes && readPicture(bytes);
      // a file written for another default view, or none: the engine's picture will be the first
      if (!picture || JSON.stringify(picture.config) !== JSON.stringify(this.config)) return void (this.state = 'none');
      const t0 = performance.now();
      try {
        this.charts = engine.Charts.fromHeatmap(picture.meta, picture.data);
        this.charts.drawHeatmap(this.canvas, fitCanvas(this.canvas));
      } catch (err) {
        // not a heatmap this engine reads: the computed picture will be the first
        console.warn(`wheelrail: the first picture computed at build time is not drawn (${err.message || err})`);
        if (this.charts) this.charts.free();
        this.charts = null;
        return void (this.state = 'none');
      }
      this.state = 'shown';
      const ms = performance.now();
      performance.mark('wheelrail-first-picture');
      this.resolve({ source: 'build', ms, draw_ms: ms - t0 });
      onShown();
    };
    if (buildPicture.bytes) draw(buildPicture.bytes);
    else buildPicture.promise.then(draw).catch(() => (this.state = 'none'));
  }

  /** The heatmap again if the canvas's size changed (a resize before the computed picture is
   *  in; the page's first resize callback comes with no change). */
  redraw() {
    if (this.state !== 'shown') return;
    const box = canvasBox(this.canvas);
    if (this.canvas.width !== box.w || this.canvas.height !== box.h) this.charts.drawHeatmap(this.canvas, fitCanvas(this.canvas, box));
  }

  /** The computed picture `charts` (engine.Charts) is in, about to be drawn: the first time,
   *  compares it with the build-time one and sets `verdict` (the summary's first_picture: 'build,
   *  verified', 'build, mismatch: redrawn from the engine', or 'engine' with no build-time picture
   *  on screen). Returns {redraw}: whether its heatmap must be drawn, always unless the build-time
   *  one is the same bits, drawn at the canvas's present size. */
  check(charts) {
    if (this.verdict) return { redraw: true }; // a later picture of the same run
    if (this.state === 'waiting') this.state = 'none'; // too late: the computed picture comes first
    if (this.state !== 'shown') {
      this.verdict = 'engine';
      return { redraw: true };
    }
    const diff = difference(this.charts.heatmapData(), charts.heatmapData());
    this.charts.free();
    this.charts = null;
    if (diff) {
      this.state = 'mismatch';
      this.verdict = 'build, mismatch: redrawn from the engine';
      console.warn(`wheelrail: the first picture computed at build time differs from this engine's (${diff}): the computed one is drawn`);
      return { redraw: true };
    }
    this.state = 'verified';
    this.verdict = 'build, verified';
    const box = canvasBox(this.canvas);
    return { redraw: this.canvas.width !== box.w || this.canvas.height !== box.h };
  }

  /** The computed picture is drawn: the load's first heatmap, unless the build-time one was. */
  drawn() {
    if (this.verdict === 'engine') performance.mark('wheelrail-first-picture');
    this.resolve({ source: 'engine', ms: performance.now() });
  }

  /** The load's study stopped (or drew nothing) before check(): the picture stays, unchecked. */
  stop() {
    if (this.state === 'shown') {
      this.charts.free();
      this.charts = null;
      this.state = 'stopped';
    }
    if (this.state === 'waiting') this.state = 'none';
    this.resolve(null);
  }
}
