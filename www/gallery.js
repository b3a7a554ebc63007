// The gallery page: one card per figure of the catalogue (catalogue.js), drawn when it scrolls
// into view. A case's study runs once (runner.js, over the same pool and fit worker code as the
// simulator) and is fitted for every output its figures show; the deterministic figures share one
// deterministic run. window.wheelrailGallery = {ready, figures(), render(id)}.
import { engine, loadEngine, startWorkers } from './engine.js';
import { $, el, fmt, fitCanvas, stopper } from './dom.js';
import { startStudy, fitSpread, nextJob } from './runner.js';
import { chartsOf, drawChart } from './charts.js';
import { normalize, toQuery, toConfig } from './state.js';
import { FIGURES, figureList, simulatorState, label, caseWords } from './catalogue.js';

let presets = {};
let outputIds = []; // describe()'s outputs, in the engine's order (the trajectory's layout)
let workers = null;
let queue = Promise.resolve(); // studies run one after another: they share the pool
const cases = new Map(); // preset -> {ready: Promise<{job, config, fft}>, charts: Map(output -> Promise<Charts>), left, ms}
let deterministic = null; // Promise<{t, series(output) -> values}>
const drawn = new Map(); // figure id -> Promise (the card drawn)
const byId = new Map(FIGURES.map((f) => [f.id, f]));

let resolveReady, rejectReady;
const ready = new Promise((res, rej) => ((resolveReady = res), (rejectReady = rej)));
ready.catch(() => {});
window.wheelrailGallery = {
  ready,
  figures: () => figureList(),
  /** Draws figure `id`'s card (if not yet) and resolves once it is drawn. */
  render: (id) => ready.then(() => render(String(id))),
};
let studiesRun = 0; // how many case studies ran (each case's once)
Object.defineProperty(window.wheelrailGallery, 'studiesRun', { get: () => studiesRun });


function status(text) {
  $('gallery-status').textContent = text;
}

async function main() {
  buildCards(); // the cards (text, links) do not wait for the engine
  const loaded = await loadEngine();
  presets = loaded.presets;
  outputIds = loaded.info.outputs.map((o) => o.id);
  workers = startWorkers(loaded.module);
  for (const a of document.querySelectorAll('a.open')) a.href = simulatorLink(byId.get(a.closest('[data-figure]').dataset.figure));
  const seen = new IntersectionObserver(
    (entries) => {
      for (const e of entries) if (e.isIntersecting) render(e.target.dataset.figure).catch(() => {});
    },
    { rootMargin: '200px 0px' },
  );
  document.querySelectorAll('[data-figure]').forEach((c) => seen.observe(c));
  $('draw-all').addEventListener('click', () => drawEvery().catch(() => {}));
  status('Ready: figures draw as you scroll to them.');
  resolveReady();
}

// ---------------------------------------------------------------- cards
const caseOf = (f) => f.preset || 'deterministic';

function buildCards() {
  const byCase = new Map();
  for (const f of FIGURES) {
    const k = caseOf(f);
    if (!byCase.has(k)) byCase.set(k, []);
    byCase.get(k).push(f);
    $('cards').append(card(f));
  }
  const ul = el('ul');
  for (const [k, figs] of byCase) {
    const li = el('li', {}, `${k === 'deterministic' ? 'deterministic run' : k}: `);
    for (const f of figs) li.append(el('a', { href: `#fig-${f.id}`, text: f.id }));
    ul.append(li);
  }
  $('toc').append(ul);
}

/** A card's panels: one canvas per output, and its zoom (or, for 4.78, one per case). */
function panelsOf(f) {
  if (f.kind === 'spectrum' && f.cases.length > 1) return f.cases.map((c) => ({ key: `${c}`, text: `rail displacement spectrum, ${caseWords(c)}`, output: f.outputs[0], case: c }));
  const out = f.outputs.map((o) => ({ key: o, text: f.kind === 'spectrum' ? `spectrum of ${label(o)}` : label(o), output: o }));
  if (f.zoom) for (const o of f.outputs) out.push({ key: `${o}-zoom`, text: `${label(o)}, ${f.zoom[0]}–${f.zoom[1]} s`, output: o, zoom: f.zoom });
  if (f.early) for (const o of f.outputs) out.push({ key: `${o}-early`, text: `${label(o)}, the first ${f.early[1]} s`, output: o, zoom: f.early });
  return out;
}

function card(f) {
  const c = el('article', { class: 'figcard', 'data-figure': f.id, id: `fig-${f.id}`, 'aria-labelledby': `h-${f.id}` });
  c.append(el('h2', { id: `h-${f.id}`, text: `Figure ${f.id}` }), el('p', { class: 'caption', text: f.caption }));
  const span = f.window ? `, ${f.window[0]}–${f.window[1]} s` : '';
  const settings =
    f.kind === 'series' || (f.kind === 'spectrum' && !f.preset)
      ? `Case: the deterministic run (every parameter at its default), 20 m/s for 4 s, sampled at 525 Hz${span}.`
      : `Case: ${f.cases.join('; ')} (${f.cases.map(caseWords).join('; ')}); δ = 50 %, Beta(2, 2), order 4, Hammersley points, 10 bins, 5000 samples${span}.`;
  c.append(el('p', { class: 'settings', text: settings }));
  const panels = el('div', { class: 'panels' });
  for (const p of panelsOf(f)) {
    panels.append(el('figure', {}, el('canvas', { 'data-panel': p.key, role: 'img', 'aria-label': `Figure ${f.id}: ${p.text}` }), el('figcaption', { text: p.text })));
  }
  c.append(panels);
  if (f.paper.length) {
    const t = el('table', { class: 'numbers' }, el('caption', { text: 'The paper’s numbers beside ours' }));
    t.append(el('tr', {}, el('th', { text: 'quantity' }), el('th', { text: 'paper' }), el('th', { text: 'this model' })));
    for (const [k, n] of f.paper.entries()) {
      const paper = Array.isArray(n.paper) ? n.paper.map((x) => fmt(x)).join(', ') : fmt(n.paper);
      t.append(el('tr', {}, el('td', { text: n.what }), el('td', { text: `${paper} ${n.unit}`.trim() }), el('td', { 'data-ours': k, text: '…' })));
    }
    c.append(t);
  }
  if (f.note) c.append(el('p', { class: 'note', text: f.note }));
  c.append(el('p', { class: 'card-state', text: 'Not drawn yet.' }));
  c.append(el('a', { class: 'open', href: 'index.html', text: 'Open in the simulator' }));
  return c;
}

function simulatorLink(f) {
  return `index.html${toQuery(normalize(simulatorState(f, presets)))}`;
}

// ---------------------------------------------------------------- data
/** The deterministic run (every parameter at its default), once: all 41 outputs. */
function deterministicRun() {
  if (!deterministic) {
    deterministic = enqueue(async () => {
      const config = toConfig(normalize({ preset: 'marr', adaptive: false }));
      let flat;
      await workers.pool.run(config, [{ kind: 'det' }], (_, f) => (flat = f));
      const n = flat[0];
      const t = flat.subarray(1, 1 + n);
      return { t, series: (o) => flat.subarray(1 + n + n * outputIds.indexOf(o), 1 + 2 * n + n * outputIds.indexOf(o)) };
    });
    deterministic.catch(() => (deterministic = null));
  }
  return deterministic;
}

/** Every output a case's figures show. */
function outputsOfCase(preset) {
  const outs = new Set();
  for (const f of FIGURES) if (f.kind === 'pdf' && f.preset === preset) f.outputs.forEach((o) => outs.add(o));
  if (!outs.size) outs.add('mu_total');
  return [...outs];
}

/** A case: its study, run once (fitted first for the output first asked for), then fitted for
 *  each further output when a card asks for it; once every output its figures show is fitted,
 *  the fit worker lets the runs go. */
function caseOfPreset(preset, firstOutput) {
  if (!cases.has(preset)) {
    const entry = { charts: new Map(), left: new Set(outputsOfCase(preset)), ms: 0 };
    entry.ready = enqueue(async () => {
      const t0 = performance.now();
      const config = toConfig(normalize({ preset, uncertain: presets[preset].map((id) => ({ id, delta: 0.5, alpha: 1 })), output: firstOutput, adaptive: false }));
      const { pool, fitter } = workers;
      const job = nextJob();
      const probe = new engine.Study(config);
      const Q = probe.nPoints;
      probe.free();
      status(`Running ${caseWords(preset)}: ${Q + 1} simulations…`);
      const { reply } = await startStudy({ pool, fitter, config, job, Q }).promise;
      studiesRun += 1;
      const fft = await fitter.call('export', { job, kind: 'fft' });
      entry.ms = performance.now() - t0;
      status(`${caseWords(preset)}: ${Q + 1} runs and the fit in ${(entry.ms / 1000).toFixed(1)} s.`);
      if (FIGURES.some((f) => f.kind === 'pdf' && f.preset === preset)) {
        // every output the case's PDF figures show, the one first asked for first
        for (const o of [firstOutput, ...outputsOfCase(preset).filter((o) => o !== firstOutput)]) scheduleRefine(preset, o);
      }
      return { job, config, fft, first: chartsOf(reply) };
    });
    entry.charts.set(firstOutput, entry.ready.then((r) => r.first));
    entry.ready.catch(() => cases.delete(preset));
    cases.set(preset, entry);
  }
  return cases.get(preset);
}

/** A case's charts for one output: {charts, fft, ms}. */
async function caseCharts(preset, output) {
  const entry = caseOfPreset(preset, output);
  if (!entry.charts.has(output)) {
    const p = enqueue(async () => {
      const r = await entry.ready;
      const { pool, fitter } = workers;
      const t0 = performance.now();
      const charts = chartsOf(await fitSpread({ pool, fitter, job: r.job, config: r.config, output, stop: stopper() }));
      entry.ms += performance.now() - t0;
      return charts;
    });
    p.catch(() => entry.charts.delete(output));
    entry.charts.set(output, p);
  }
  const charts = await entry.charts.get(output);
  const r = await entry.ready;
  entry.left.delete(output);
  if (entry.left.size === 0 && !entry.dropped) {
    entry.dropped = true;
    workers.fitter.call('drop', { job: r.job }).catch(() => {});
  }
  return { charts, fft: r.fft, ms: entry.ms };
}

/** Queues work that needs the pool (studies run one after another); a background refinement
 *  gives way at once (it is run again later from the start). */
function enqueue(work) {
  if (background) background.handle.abort();
  busy += 1;
  const p = queue.then(work);
  queue = p.catch(() => {});
  queue.then(() => {
    busy -= 1;
    kick();
  });
  return p;
}

// ---------------------------------------------------------------- adaptive (docs/adaptive.md)
// Once a case's paper picture is drawn and the pool has been idle for IDLE_MS, the case's adaptive
// study runs in the background, one output after another (the one its first card showed first,
// then every other output its PDF figures show: the loop refines one output); the cards then
// draw each refined output from it and say its stated error ("μ_total: stated error ≤ E
// (N runs)"). Any card that needs the pool stops it (it starts again later): the paper's
// pictures come first.
const IDLE_MS = 1500;
let busy = 0; // pool work queued or running (enqueue)
const toRefine = []; // [preset, output] waiting for an idle pool
const refinedCases = new Map(); // refineKey(preset, output) -> {charts, summary} | {error}
const refineKey = (preset, output) => `${preset}|${output}`;
let background = null; // {preset, handle} while a refinement runs
let idleTimer = null;
let refinedCount = 0;
Object.defineProperty(window.wheelrailGallery, 'refined', { get: () => refinedCount });

function scheduleRefine(preset, output) {
  if (refinedCases.has(refineKey(preset, output)) || toRefine.some(([p, o]) => p === preset && o === output)) return;
  toRefine.push([preset, output]);
  statedText(preset);
}

function kick() {
  clearTimeout(idleTimer);
  if (busy || background || !toRefine.length) return;
  idleTimer = setTimeout(() => {
    if (!busy && !background && toRefine.length) refineCase(...toRefine.shift()).catch(() => {});
  }, IDLE_MS);
}

async function refineCase(preset, output) {
  const config = toConfig(normalize({ preset, uncertain: presets[preset].map((id) => ({ id, delta: 0.5, alpha: 1 })), output, adaptive: true }));
  const { pool, fitter } = workers;
  const probe = new engine.Study(config);
  const Q = probe.nPoints;
  probe.free();
  const job = nextJob();
  const handle = startStudy({ pool, fitter, config, job, Q });
  background = { preset, output, handle };
  try {
    const { refined } = await handle.promise;
    fitter.call('drop', { job }).catch(() => {});
    refinedCases.set(refineKey(preset, output), { charts: chartsOf(refined), summary: refined.summary });
    refinedCount += 1;
    statedText(preset);
    for (const f of FIGURES) {
      if (f.kind === 'pdf' && f.preset === preset && f.outputs.includes(output) && drawn.has(f.id)) await drawn.get(f.id).then(() => drawPdfPanels(f, document.querySelector(`[data-figure="${f.id}"]`), output)).catch(() => {});
    }
  } catch (err) {
    if (err.name === 'AbortError') toRefine.unshift([preset, output]); // gave way: again later
    else {
      refinedCases.set(refineKey(preset, output), { error: err.message });
      statedText(preset);
    }
  } finally {
    background = null;
    kick();
  }
}

/** Whether the adaptive study of a case's output is done, failed, running or waiting. */
function refineKnown(preset, output) {
  const running = background && background.preset === preset && background.output === output;
  return running || refinedCases.has(refineKey(preset, output)) || toRefine.some(([p, o]) => p === preset && o === output);
}

/** The stated-error line of every PDF card of a case. */
function statedText(preset) {
  for (const f of FIGURES) if (f.kind === 'pdf' && f.preset === preset) statedLine(document.querySelector(`[data-figure="${f.id}"]`), statedOf(f));
}

/** What a PDF card says of its outputs' adaptive studies, e.g. "Adaptive study: total CoF
 *  μ_total: stated error ≤ E (N runs); stick CoF μ_stick: refining…." */
function statedOf(f) {
  const parts = [...new Set(f.outputs)].map((o) => {
    const r = refinedCases.get(refineKey(f.preset, o));
    if (r && r.summary) return `${label(o)}: stated error ≤ ${fmt(r.summary.pdf_error_max, 2)} (${r.summary.runs} runs)`;
    if (r && r.error) return `${label(o)}: not refined (${r.error})`;
    return `${label(o)}: refining…`;
  });
  return `Adaptive study: ${parts.join('; ')}.`;
}

/** The stated-error line of one card. */
function statedLine(c, text) {
  if (!c) return;
  let p = c.querySelector('.stated');
  if (!p) {
    p = el('p', { class: 'stated', 'aria-live': 'polite' });
    c.querySelector('.card-state').after(p);
  }
  p.textContent = text;
}

/** Draws a PDF card's panels of `only` (every panel when undefined) from the case's charts:
 *  the adaptive study's for its output once refined, else the paper's. */
async function drawPdfPanels(f, c, only) {
  let ms = 0;
  for (const p of panelsOf(f)) {
    if (only !== undefined && p.output !== only) continue;
    const r = refinedCases.get(refineKey(f.preset, p.output));
    const s = r && r.charts ? { charts: r.charts } : await caseCharts(f.preset, p.output);
    ms = s.ms || ms;
    const canvas = canvasOf(c, p.key);
    if (p.zoom) s.charts.drawHeatmapWindow(canvas, fitCanvas(canvas), p.zoom[0], p.zoom[1]);
    else drawChart(s.charts, 'heatmap', canvas);
  }
  if ([...new Set(f.outputs)].some((o) => refineKnown(f.preset, o))) statedLine(c, statedOf(f));
  return ms;
}

// ---------------------------------------------------------------- drawing
function render(id) {
  const f = byId.get(id);
  if (!f) return Promise.reject(new Error(`figure: no figure ${id} in the gallery (figures() lists them)`));
  if (!drawn.has(id)) {
    const c = document.querySelector(`[data-figure="${id}"]`);
    const state = c.querySelector('.card-state');
    state.textContent = f.preset ? `Computing ${f.cases.join(', ')}…` : 'Computing the deterministic run…';
    const t0 = performance.now();
    const p = draw(f, c).then(
      (ms) => {
        state.textContent = `Drawn ${((performance.now() - t0) / 1000).toFixed(2)} s after it was asked for${ms ? ` (its case’s study took ${(ms / 1000).toFixed(1)} s)` : ''}.`;
        c.dataset.drawn = 'true';
      },
      (err) => {
        state.textContent = `Could not draw: ${err.message}`;
        drawn.delete(id);
        throw err;
      },
    );
    drawn.set(id, p);
  }
  return drawn.get(id);
}

const canvasOf = (c, key) => c.querySelector(`canvas[data-panel="${CSS.escape(key)}"]`);

/** Values over a window of a run (the whole run for null). */
function cut(t, v, w) {
  if (!w) return [t, v];
  let a = 0;
  while (a < t.length && t[a] < w[0] - 1e-9) a++;
  let b = a;
  while (b < t.length && t[b] <= w[1] + 1e-9) b++;
  return [t.subarray(a, b), v.subarray(a, b)];
}

function statOf(t, v, s) {
  if (s.stat === 'first') return v[0];
  if (s.stat === 'maxabs') return v.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
  const [, w] = cut(t, v, [s.t0, s.t1]);
  return w.reduce((a, x) => a + x, 0) / w.length;
}

/** The strongest local maxima of a spectrum between 1 and 100 Hz, as "f Hz" text. */
function peaksText(freq, amp, k = 4) {
  const idx = [];
  for (let i = 1; i < amp.length - 1; i++) if (freq[i] >= 1 && freq[i] <= 100 && amp[i] > amp[i - 1] && amp[i] >= amp[i + 1]) idx.push(i);
  idx.sort((a, b) => amp[b] - amp[a]);
  return idx
    .slice(0, k)
    .map((i) => freq[i])
    .sort((a, b) => a - b)
    .map((x) => fmt(x, 3))
    .join(', ') + ' Hz';
}

async function draw(f, c) {
  const ours = (k, text) => {
    const td = c.querySelector(`[data-ours="${k}"]`);
    if (td) td.textContent = text;
  };
  if (f.kind === 'series' || (f.kind === 'spectrum' && !f.preset)) {
    const run = await deterministicRun();
    for (const p of panelsOf(f)) {
      const canvas = canvasOf(c, p.key);
      const [t, v] = cut(run.t, run.series(p.output), f.kind === 'series' ? p.zoom || f.window : null);
      if (f.kind === 'series') engine.drawOutput(canvas, fitCanvas(canvas), p.output, t, v);
      else {
        const peaks = engine.drawOutputSpectrum(canvas, fitCanvas(canvas), p.output, t, v, f.window[0], f.window[1]);
        f.paper.forEach((n, k) => n.ours.output === p.output && ours(k, `${peaks.map(([x]) => fmt(x, 3)).sort((a, b) => a - b).join(', ')} Hz`));
      }
    }
    f.paper.forEach((n, k) => n.ours.stat && ours(k, `${fmt(statOf(run.t, run.series(n.ours.output), n.ours))} ${n.unit}`.trim()));
    return 0;
  }
  if (f.kind === 'spectrum') {
    const studies = await Promise.all(f.cases.map((k) => caseCharts(k, f.outputs[0] === 'z_r' ? outputsOfCase(k)[0] : f.outputs[0])));
    for (const p of panelsOf(f)) drawChart(studies[f.cases.indexOf(p.case || f.preset)].charts, 'fft', canvasOf(c, p.key));
    f.paper.forEach((n, k) => {
      const s = studies[f.cases.indexOf(n.ours.case || f.preset)];
      ours(k, `stochastic mean: ${peaksText(s.fft.freq, s.fft.stochastic.mean)}`);
    });
    return studies.reduce((a, s) => a + s.ms, 0);
  }
  // the outputs one after another: the first panel draws as soon as its fit is in
  return drawPdfPanels(f, c);
}

async function drawEvery() {
  const t0 = performance.now();
  $('draw-all').disabled = true;
  try {
    for (const f of FIGURES) await render(f.id);
    status(`Every figure drawn in ${((performance.now() - t0) / 1000).toFixed(1)} s.`);
  } finally {
    $('draw-all').disabled = false;
  }
}

// last: main() uses the constants above
main().catch((err) => {
  status(`The engine could not start: ${err.message || err}`);
  rejectReady(err);
});
