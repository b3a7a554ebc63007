// The page: controls <-> view state <-> URL, a worker pool that runs the
// collocation points, a fit worker that fits the surrogate, and the charts
// (drawn in Rust into the canvases: the one job the main thread keeps, since
// plotters-canvas measures text through the document), and window.wheelrail
// (docs/MODEL.md §15).
import init, * as engine from './pkg/wheelrail.js';
import { Pool } from './pool.js';
import { Fitter } from './fit.js';
import { DEFAULTS, clone, normalize, toQuery, fromQuery, toConfig, fromConfig, basisSize, defaultPoints } from './state.js';
import './embed.js';
import { describeCharts } from './chart-text.js';

const $ = (id) => document.getElementById(id);
const CHARTS = ['pdf-heatmap', 'time-series', 'fft-plot', 'sobol-plot', 'loo-plot'];
const PAPER_UNCERTAIN = ['marr', 'a_over_b', 'a', 'b', 'lateral', 'track_stiffness', 'track_damping', 'sleeper_distance'];
// The run's progress bar and status are updated at most this often (ms): 10 Hz reads as smooth.
const PROGRESS_MS = 100;
// After the first provisional heatmap (drawn with the first run), redraws follow at most this
// often (ms): each costs this thread ~10 ms and the page a frame, taken from the workers'
// two cores (measured: 120 -> 250 ms took ~15 ms off the marr preset, ~30 ms off 70 runs).
const PROVISIONAL_MS = 250;
let LOO_WARN = 0.05; // replaced by the engine's study::LOO_WARNING

let info = null; // engine.describe()
let presets = {}; // name -> [ids]
let pool = null;
let fitter = null; // the fit worker (www/fit-worker.js)
let state = normalize(DEFAULTS);
let lastRun = null; // { job, charts, config, summary, mc } of the last finished run (its data lives in the fit worker)
let running = null; // { cancel } while a run (simulations and fit) or a Monte Carlo check is in flight
let jobs = 0; // run ids shared with the fit worker

// ---------------------------------------------------------------- public API
let resolveReady, rejectReady;
const ready = new Promise((res, rej) => {
  resolveReady = res;
  rejectReady = rej;
});
ready.catch(() => {});
window.wheelrail = {
  ready,
  /** Runs a study (config: the CLI's pce option names) through the page; resolves to a summary. */
  run: (config) => ready.then(() => runConfig(config, { fromApi: true })),
  getState: () => clone(state),
  /** Sets the view state (controls and URL) and shows it (runs the study). */
  setState: (s) => ready.then(() => setState(s)),
  cancel: () => cancel(),
};

// ---------------------------------------------------------------- start
main().catch((err) => {
  showError(`The engine could not start: ${err.message || err}`);
  setStatus('Engine failed to load.');
  rejectReady(err);
});

/** The engine compiled once; the workers get the compiled module and only instantiate it. */
async function compileEngine() {
  const url = new URL('./pkg/wheelrail_bg.wasm', import.meta.url);
  try {
    return await WebAssembly.compileStreaming(fetch(url));
  } catch {
    // a host that serves .wasm without application/wasm: compile from the bytes
    return WebAssembly.compile(await (await fetch(url)).arrayBuffer());
  }
}

async function main() {
  const t0 = performance.now();
  const module = await compileEngine();
  await init({ module_or_path: module });
  info = engine.describe();
  presets = Object.fromEntries(info.presets.map((p) => [p.name, p.uncertain]));
  if (Number.isFinite(info.loo_warning)) LOO_WARN = info.loo_warning;
  buildControls();
  const q = fromQuery(location.search);
  state = normalize({ ...q.partial, ...(q.hasView ? q.partial : {}) });
  document.body.classList.toggle('embed', state.embed);
  writeControls(state);
  const cores = navigator.hardwareConcurrency || 2;
  pool = new Pool(Math.min(Math.max(cores, 1), 8), module);
  fitter = new Fitter(module);
  wireEvents();
  window.wheelrail.startup_ms = performance.now() - t0;
  window.wheelrail.interactive_at_ms = performance.now(); // since navigation start
  setStatus('Ready.');
  resolveReady();
  // A first picture (or the view the link describes) without a click.
  runState(state).catch(() => {});
}

// ---------------------------------------------------------------- controls
function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const kid of kids) e.append(kid);
  return e;
}

function paramRow(p) {
  const id = p.id;
  const row = el('div', { class: 'uparam', 'data-param': id });
  const cb = el('input', { type: 'checkbox', id: `u-${id}`, 'data-role': 'on' });
  const name = el('label', { for: `u-${id}`, class: 'name' });
  id.split('_').forEach((part, k, all) => {
    name.append(part + (k < all.length - 1 ? '_' : ''));
    if (k < all.length - 1) name.append(el('wbr'));
  });
  name.append(el('small', { text: p.meaning || '', title: p.meaning || '' }));
  row.title = p.meaning || '';
  const d = el('div', { class: 'sub' }, el('label', { for: `d-${id}`, text: 'δ' }));
  d.append(el('input', { type: 'number', id: `d-${id}`, min: '0', max: '0.99', step: '0.05', value: '0.5', inputmode: 'decimal', 'aria-label': `δ (relative spread) of ${id}`, 'data-role': 'delta' }));
  const a = el('div', { class: 'sub' }, el('label', { for: `a-${id}`, text: 'α = β' }));
  a.append(el('input', { type: 'number', id: `a-${id}`, min: '-0.9', step: '0.5', value: '1', inputmode: 'decimal', 'aria-label': `α = β (Beta shape) of ${id}`, 'data-role': 'alpha' }));
  row.append(cb, name, d, a);
  return row;
}

function buildControls() {
  const sel = $('preset');
  for (const p of info.presets) sel.append(el('option', { value: p.name, text: p.name }));
  const known = new Map(info.uncertain.map((u) => [u.id, u]));
  const first = PAPER_UNCERTAIN.filter((id) => known.has(id)).concat(info.uncertain.map((u) => u.id).filter((id) => !PAPER_UNCERTAIN.includes(id)));
  for (const id of first) $('uncertain').append(paramRow(known.get(id)));
  for (const p of info.params) {
    if (known.has(p.id) || p.default === null || p.default === undefined) continue;
    $('uncertain-more').append(paramRow({ id: p.id, symbol: p.symbol, meaning: `${p.meaning}${p.unit ? ` [${p.unit}]` : ''}` }));
  }
  for (const target of [$('output'), $('fft-series')]) {
    for (const o of info.outputs) target.append(el('option', { value: o.id, text: o.unit ? `${o.id} [${o.unit}]` : o.id, title: o.meaning || '' }));
  }
}

function rows() {
  return [...document.querySelectorAll('.uparam')];
}

/** The state the controls describe. Empty numbers become NaN so the engine names the field. */
function readControls() {
  const n = (id) => {
    const v = $(id).value.trim();
    return v === '' ? null : Number(v);
  };
  const uncertain = rows()
    .filter((r) => r.querySelector('[data-role=on]').checked)
    .map((r) => ({
      id: r.dataset.param,
      delta: Number(r.querySelector('[data-role=delta]').value || NaN),
      alpha: Number(r.querySelector('[data-role=alpha]').value || NaN),
    }));
  const lo = n('range-lo');
  const hi = n('range-hi');
  return normalize({
    preset: $('preset').value,
    uncertain,
    order: n('order'),
    points: n('points'),
    scheme: $('scheme').value,
    seed: n('seed'),
    bins: n('bins'),
    samples: n('samples'),
    range: lo === null && hi === null ? null : [lo, hi],
    output: $('output').value,
    fft: { series: $('fft-series').value, t0: n('t0'), t1: n('t1'), window: $('window').value },
    // no controls of their own yet: carried from the view state (URL, setState)
    set: state.set,
    adaptive: state.adaptive,
    target_error: state.target_error,
    max_runs: state.max_runs,
    embed: state.embed,
  });
}

function writeControls(s) {
  // only what differs is written: each write of a form control's value makes Chrome's autofill
  // agent re-scan the form (a forced layout, ~13 ms measured), and a run through the API writes
  // the whole view state while the simulations are starting
  const put = (elem, key, v) => {
    if (elem[key] !== v) elem[key] = v;
  };
  put($('preset'), 'value', presets[s.preset] ? s.preset : '');
  const on = new Map(s.uncertain.map((u) => [u.id, u]));
  for (const r of rows()) {
    const u = on.get(r.dataset.param);
    put(r.querySelector('[data-role=on]'), 'checked', !!u);
    r.classList.toggle('on', !!u);
    if (u) {
      put(r.querySelector('[data-role=delta]'), 'value', String(u.delta));
      put(r.querySelector('[data-role=alpha]'), 'value', String(u.alpha));
      if (r.closest('details')) put(r.closest('details'), 'open', true);
    }
  }
  const setv = (id, v) => put($(id), 'value', v === null || v === undefined ? '' : String(v));
  setv('order', s.order);
  setv('points', s.points);
  setv('scheme', s.scheme);
  setv('seed', s.seed);
  setv('bins', s.bins);
  setv('samples', s.samples);
  setv('range-lo', s.range ? s.range[0] : null);
  setv('range-hi', s.range ? s.range[1] : null);
  setv('output', s.output);
  setv('fft-series', s.fft.series);
  setv('t0', s.fft.t0);
  setv('t1', s.fft.t1);
  setv('window', s.fft.window);
  updateBasisInfo();
}

function updateBasisInfo() {
  const n = rows().filter((r) => r.querySelector('[data-role=on]').checked).length;
  const p = Number($('order').value) || 0;
  const S = basisSize(n, p);
  const qv = $('points').value.trim();
  const Q = qv === '' ? defaultPoints(n, p, $('scheme').value) : Number(qv);
  $('basis-size').textContent = S;
  $('points-used').textContent = Number.isFinite(Q) ? Q : '?';
  $('points').placeholder = `auto (${defaultPoints(n, p, $('scheme').value)})`;
  $('points-warning').hidden = !(Number.isFinite(Q) && Q < S);
}

function syncUrl() {
  const url = location.pathname + toQuery(state) + location.hash;
  // a replaceState costs the browser a navigation-entry update and a redraw of its own UI
  // (~15 ms of CPU measured, mostly outside this thread), so an unchanged URL is left alone
  if (url !== location.pathname + location.search + location.hash) history.replaceState(null, '', url);
}

function wireEvents() {
  const form = $('controls');
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    runState(readControls()).catch(() => {});
    // on a phone the settings are below the charts: show what the Run does (or the setting at fault)
    if (window.matchMedia('(max-width: 899px)').matches && !state.embed) {
      const target = $('error').hidden ? $('charts') : document.querySelector('[aria-invalid=true]') || $('error');
      target.scrollIntoView({ block: $('error').hidden ? 'start' : 'center' });
    }
  });
  $('cancel').addEventListener('click', () => cancel());
  $('preset').addEventListener('change', () => {
    const ids = presets[$('preset').value];
    if (!ids) return;
    const cur = readControls();
    const keep = new Map(cur.uncertain.map((u) => [u.id, u]));
    writeControls({ ...cur, preset: $('preset').value, uncertain: ids.map((id) => keep.get(id) || { id, delta: 0.5, alpha: 1 }) });
  });
  form.addEventListener('input', (e) => {
    const row = e.target.closest('.uparam');
    if (row) {
      row.classList.toggle('on', row.querySelector('[data-role=on]').checked);
      if (e.target.dataset.role === 'on') {
        // a hand-made selection is no longer the preset unless it matches one
        const ids = rows().filter((r) => r.querySelector('[data-role=on]').checked).map((r) => r.dataset.param);
        const match = Object.entries(presets).find(([, p]) => p.length === ids.length && p.every((x) => ids.includes(x)));
        $('preset').value = match ? match[0] : '';
      }
    }
    e.target.removeAttribute('aria-invalid');
    updateBasisInfo();
  });
  $('output').addEventListener('change', () => {
    // another output of the same runs: refit (fit worker and pool) and redraw without simulating
    // again; a refit still under way gives way to this one
    if (running && running.refit) {
      running.cancel();
      running = null;
    }
    if (lastRun && !running) refitOutput($('output').value).catch(() => {});
  });
  $('mc-run').addEventListener('click', () => runMonteCarlo().catch(() => {}));
  document.querySelectorAll('[data-download]').forEach((b) => b.addEventListener('click', () => download(b.dataset.download)));
  $('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      setStatus('Link copied.');
    } catch {
      setStatus(`Link: ${location.href}`);
    }
  });
  let timer = null;
  new ResizeObserver(() => {
    clearTimeout(timer);
    timer = setTimeout(redraw, 150);
  }).observe($('charts'));
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape' && running) cancel();
  });
}

// ---------------------------------------------------------------- status
function setStatus(text) {
  $('status').textContent = text;
}
function showError(msg, field) {
  const box = $('error');
  box.textContent = msg;
  box.hidden = false;
  document.querySelectorAll('[aria-invalid]').forEach((x) => x.removeAttribute('aria-invalid'));
  const ctl = field && controlFor(field);
  if (ctl) {
    ctl.setAttribute('aria-invalid', 'true');
    ctl.setAttribute('aria-describedby', 'error');
  }
}
function clearError() {
  $('error').hidden = true;
  $('error').textContent = '';
  document.querySelectorAll('[aria-invalid]').forEach((x) => x.removeAttribute('aria-invalid'));
}
function controlFor(field) {
  const f = String(field).replace(/^(fft|config)\./, '');
  const direct = { order: 'order', points: 'points', scheme: 'scheme', seed: 'seed', bins: 'bins', samples: 'samples', range: 'range-lo', output: 'output', series: 'fft-series', t0: 't0', t1: 't1', window: 'window', preset: 'preset', uncertain: 'uncertain' };
  if (direct[f]) return $(direct[f]);
  const m = f.match(/^([A-Za-z0-9_]+)(?:\.(delta|alpha|beta))?$/);
  if (m && $(`u-${m[1]}`)) return $(m[2] ? `${m[2] === 'delta' ? 'd' : 'a'}-${m[1]}` : `d-${m[1]}`);
  return null;
}
const fieldOf = (msg) => (String(msg).match(/^([A-Za-z0-9_.\[\]]+):/) || [])[1];
function fmt(x, digits = 4) {
  if (x === null || x === undefined || Number.isNaN(x)) return '–';
  const a = Math.abs(x);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(2) : Number(x.toPrecision(digits)).toString();
}

// ---------------------------------------------------------------- canvases
/** Sizes a canvas's bitmap to its CSS box × devicePixelRatio (crisp on high-DPI screens). */
function fit(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  return dpr;
}

/** Draws every chart from a Charts object (the numbers the fit worker sent). */
function drawAll(charts) {
  charts.drawHeatmap($('pdf-heatmap'), fit($('pdf-heatmap')));
  charts.drawSeries($('time-series'), fit($('time-series')));
  charts.drawFft($('fft-plot'), fit($('fft-plot')));
  charts.drawSobol($('sobol-plot'), fit($('sobol-plot')));
  charts.drawLoo($('loo-plot'), fit($('loo-plot')), LOO_WARN);
  if (charts.hasMonteCarlo && !$('mc-plot').hidden) charts.drawMonteCarlo($('mc-plot'), fit($('mc-plot')));
  describeCharts(charts, LOO_WARN);
}

function redraw() {
  if (!lastRun || running) return;
  try {
    drawAll(lastRun.charts);
  } catch (err) {
    showError(err.message);
  }
}

/** Whether the fit worker still holds the run's data (it is replaced after an engine failure). */
function held(run) {
  if (run.gen === fitter.generation) return true;
  showError('The fit worker was restarted after an engine failure, so this run’s data is gone: run it again.');
  $('mc-run').disabled = true;
  setDownloads(false);
  return false;
}

/** The fit worker's {summary, charts: {meta, data}} as a Charts object to draw from. */
function chartsOf(reply) {
  return new engine.Charts(reply.charts.meta, reply.charts.data);
}

function abortError() {
  const e = new Error('cancelled');
  e.name = 'AbortError';
  return e;
}

/** A promise that rejects when `stop(err)` is called: raced against the work, so Cancel and errors win at once. */
function stopper() {
  let stop;
  const p = new Promise((_, reject) => (stop = reject));
  p.catch(() => {});
  return { promise: p, stop: (err) => stop(err) };
}

// ---------------------------------------------------------------- running
function cancel() {
  if (!running) return;
  running.cancel();
}

async function setState(partial) {
  const next = normalize({ ...clone(state), ...partial, fft: { ...state.fft, ...(partial.fft || {}) } });
  if ('embed' in partial) document.body.classList.toggle('embed', !!partial.embed);
  writeControls(next);
  return runState(next);
}

async function runState(s) {
  const st = normalize(s);
  return runConfig(toConfig(st), { viewState: st });
}

/** Fits `output` (undefined: the config's) of run `job` in the fit worker, with the PDF, the bulk
 *  of a fit, spread over the pool's (idle) workers by blocks of times; resolves to the fit worker's
 *  {summary, charts}, the same numbers a fit in one piece gives. `onPoolJob(id)` learns the pool's
 *  job, so that Cancel can stop it; `stop` (a stopper) aborts the waiting. */
async function fitSpread(job, config, output, stop, onPoolJob = () => {}) {
  const t0 = performance.now();
  const race = (p) => Promise.race([p, stop.promise]);
  const { rows, lo, hi, blocks, coef } = await race(fitter.call('pdf-inputs', { job, output, parts: pool.size }));
  const t1 = performance.now();
  const tasks = blocks.map(([first, count], i) => ({ kind: 'pdf', i, rows, lo, hi, coef: coef.slice(first * rows, (first + count) * rows) }));
  const parts = new Array(tasks.length);
  const done = pool.run(config, tasks, (task, flat) => (parts[task.i] = flat));
  onPoolJob(pool.job);
  await race(done);
  const t2 = performance.now();
  const all = new Float64Array(parts.reduce((n, p) => n + p.length, 0));
  parts.reduce((at, p) => (all.set(p, at), at + p.length), 0);
  // not raced: once sent, the fit worker holds the new fit, so the page must take it too
  const reply = await fitter.call('finish', { job, output, parts: all }, [all.buffer]);
  reply.summary.fit_ms = performance.now() - t0;
  reply.summary.inputs_ms = t1 - t0;
  reply.summary.parts_ms = t2 - t1;
  return reply;
}

/** Runs one study; resolves to the docs/MODEL.md §15 summary or rejects with the engine's Error.
 *  The pool runs the simulations; each trajectory goes on (transferred) to the fit worker, and
 *  its chosen output stays here for the provisional heatmap; the fit worker fits and sends back
 *  the chart data, and this thread draws. */
async function runConfig(config, { fromApi = false, viewState = null } = {}) {
  if (running) running.cancel();
  clearError();
  let study; // this thread's: checks the config, S, Q, cond, the provisional picture
  try {
    if (config === null || typeof config !== 'object' || Array.isArray(config)) throw new Error('config: expected an object with the pce options');
    study = new engine.Study(config);
  } catch (err) {
    const e = err instanceof Error ? err : new Error(String(err));
    showError(e.message, fieldOf(e.message));
    setStatus('Not run: fix the highlighted setting.');
    throw e;
  }
  // the view follows the run: the controls now, the URL when the run ends (see cleanUp)
  state = viewState ? normalize(viewState) : normalize({ ...fromConfig(config, presets), embed: state.embed });
  if (fromApi) writeControls(state);

  const job = ++jobs;
  const gen = fitter.generation;
  const t0 = performance.now();
  const Q = study.nPoints;
  const total = Q + 1;
  let done = 0;
  let firstPicture = null;
  let drawScheduled = false;
  let progressAt = -Infinity;
  let provisionalAt = -Infinity;
  let provisionalTimer = null;
  let over = false;
  const stop = stopper();
  const fail = (err) => stop.stop(err);
  const tasks = [{ kind: 'det' }, ...Array.from({ length: Q }, (_, i) => ({ kind: 'point', i }))];
  $('run').disabled = false;
  $('cancel').disabled = false;
  $('mc-run').disabled = true;
  setDownloads(false);
  $('progress').max = total;
  $('progress').value = 0;
  $('sum-S').textContent = study.basisSize;
  $('sum-Q').textContent = Q;
  $('sum-cond').textContent = fmt(study.cond);
  $('sum-loo').textContent = '…';
  $('sum-time').textContent = '…';
  $('quality').textContent = '';
  $('quality').className = 'quality';
  setStatus(`Running ${total} simulations on ${pool.size} worker${pool.size > 1 ? 's' : ''}…`);
  const heat = $('pdf-heatmap');
  const provisional = () => {
    drawScheduled = false;
    if (over || study.noted === 0) return;
    const note = study.drawProvisional(heat, fit(heat));
    provisionalAt = performance.now();
    if (firstPicture === null) firstPicture = provisionalAt - t0;
    $('heatmap-note').textContent = `provisional: histogram of ${note} of ${total} runs so far`;
    $('heatmap-note').className = 'note provisional';
  };
  fitter.call('begin', { job, config }).catch(fail);
  const runMs = []; // each simulation's own time in its worker
  const sims = pool.run(config, tasks, (task, flat, ms) => {
    runMs.push(ms);
    // keep the chosen output here (a copy), then hand the whole run to the fit worker (no copy)
    if (task.kind === 'det') study.noteDeterministic(flat);
    else study.notePoint(task.i, flat);
    fitter.call(task.kind === 'det' ? 'det' : 'point', { job, i: task.i, flat }, [flat.buffer]).catch(fail);
    done += 1;
    // the picture before the progress text: drawing reads the canvas's size, which after a text
    // change would force a layout first
    if (!drawScheduled && done < total) {
      drawScheduled = true;
      if (firstPicture === null) provisional();
      else provisionalTimer = setTimeout(provisional, PROVISIONAL_MS);
    }
    // progress at most every PROGRESS_MS: each update costs the page a frame (layout, paint,
    // commit), and the frames compete with the workers for the cores
    const now = performance.now();
    if (now - progressAt >= PROGRESS_MS || done === total) {
      progressAt = now;
      $('progress').value = done;
      const eta = ((now - t0) / done) * (total - done);
      setStatus(`${done} of ${total} simulations · ${((now - t0) / 1000).toFixed(1)} s · ETA ${(eta / 1000).toFixed(1)} s`);
    }
  });
  let poolJob = pool.job; // the simulations, then the fit's PDF parts
  running = {
    cancel: () => {
      pool.cancelJob(poolJob); // rejects `sims` (or the PDF parts) with an AbortError
      fail(abortError()); // and stops waiting for the fit, if it is under way (the worker's result is dropped)
    },
  };
  const cleanUp = () => {
    over = true;
    if (running && running.job === job) running = null;
    study.free();
    // the URL is written once the runs are over: its browser-side cost would otherwise be taken
    // from the simulations' cores at their start
    syncUrl();
  };
  running.job = job;
  let reply;
  let simulationsDone = null;
  try {
    await Promise.race([sims, stop.promise]);
    simulationsDone = performance.now() - t0;
    clearTimeout(provisionalTimer); // the picture after the runs is decided below
    // every run is in: the fit starts, and once its PDF parts are out on the pool (not before:
    // their dispatch waits on this thread) this thread draws the whole provisional picture,
    // unless one was drawn within PROVISIONAL_MS (a short fit: the exact one is near, and the
    // draw would slow the parts)
    setStatus(`Fitting the surrogate to ${total} runs…`);
    reply = await fitSpread(job, config, undefined, stop, (id) => {
      poolJob = id;
      if (performance.now() - provisionalAt >= PROVISIONAL_MS) provisional();
    });
  } catch (err) {
    cleanUp();
    pool.cancelJob(poolJob); // a failed fit or a forwarding error: stop the simulations too
    fitter.call('drop', { job }).catch(() => {});
    if (running) throw err; // a newer run or check took over the page: leave its status alone
    $('cancel').disabled = true;
    if (lastRun) {
      $('mc-run').disabled = false;
      setDownloads(true);
    }
    if (err.name === 'AbortError') {
      setStatus(`Cancelled after ${done} of ${total} simulations${done === total ? ' (during the fit)' : ''}.`);
      $('progress').value = 0;
    } else {
      showError(err.message, fieldOf(err.message));
      setStatus(done === total ? 'The fit failed.' : 'The run failed.');
    }
    throw err;
  }
  cleanUp();
  $('cancel').disabled = true;
  let summary;
  try {
    const charts = chartsOf(reply);
    summary = reply.summary;
    if (lastRun) lastRun.charts.free();
    lastRun = { job, gen, charts, config, summary: null };
    fitter.call('keep', { job }).catch(() => {});
    $('mc-plot').hidden = true;
    $('mc-result').textContent = '';
    const td = performance.now();
    drawAll(charts);
    summary.draw_ms = performance.now() - td;
    if (firstPicture === null) firstPicture = performance.now() - t0;
  } catch (err) {
    showError(err.message, fieldOf(err.message));
    setStatus('Drawing the charts failed.');
    throw err;
  }
  const elapsed = performance.now() - t0;
  summary.elapsed_ms = elapsed;
  summary.first_picture_ms = firstPicture;
  // where the time went: all simulations in (wall clock), and one simulation's mean time in its worker
  summary.simulations_ms = simulationsDone;
  summary.run_mean_ms = runMs.reduce((a, b) => a + b, 0) / runMs.length;
  summary.workers = pool.size;
  lastRun.summary = summary;
  showSummary(summary);
  setStatus(`Done: ${total} simulations and the fit in ${(elapsed / 1000).toFixed(2)} s.`);
  $('mc-run').disabled = false;
  setDownloads(true);
  return summary;
}

function showSummary(s) {
  $('sum-S').textContent = s.S;
  $('sum-Q').textContent = s.Q;
  $('sum-cond').textContent = fmt(s.cond);
  $('sum-loo').textContent = fmt(s.loo_max);
  $('sum-time').textContent = `${(s.elapsed_ms / 1000).toFixed(2)} s`;
  const notes = [];
  if (s.loo_max > LOO_WARN) notes.push(`The surrogate is poor where the leave-one-out error exceeds ${LOO_WARN} (max ${fmt(s.loo_max)} at t = ${fmt(s.loo_max_t)} s): raise the order or check with Monte Carlo.`);
  if (s.cond > 1e6) notes.push(`cond(A) = ${fmt(s.cond)} is large: the design is nearly singular.`);
  $('quality').textContent = notes.length ? notes.join(' ') : `Surrogate looks good: leave-one-out error ≤ ${fmt(s.loo_max)}.`;
  $('quality').className = notes.length ? 'quality bad' : 'quality';
  const clip = s.clipped ? `, ${s.clipped} of ${s.samples_total} samples outside the range (clipped)` : '';
  $('heatmap-note').textContent = `surrogate, ${s.samples} samples per time${clip}`;
  $('heatmap-note').className = 'note';
}

/** Another output of the same runs: refit (fit worker and pool), this thread redraws. It holds
 *  the pool, so it is a running job: Cancel (or a new run, or another output) stops it. */
async function refitOutput(output) {
  const run = lastRun;
  clearError();
  if (!held(run)) return;
  const stop = stopper();
  let poolJob = null;
  const mine = {
    refit: true,
    cancel: () => {
      if (poolJob !== null) pool.cancelJob(poolJob);
      stop.stop(abortError());
    },
  };
  running = mine;
  $('cancel').disabled = false;
  $('mc-run').disabled = true;
  const release = () => {
    if (running !== mine) return false; // something newer has the page
    running = null;
    $('cancel').disabled = true;
    $('mc-run').disabled = false;
    return true;
  };
  setStatus(`Fitting ${output} to the same runs…`);
  try {
    const reply = await fitSpread(run.job, run.config, output, stop, (id) => (poolJob = id));
    const ours = release();
    if (lastRun !== run) return; // a newer run replaced it meanwhile
    // the fit worker now holds this fit, so the run's data follows; the view only if it is still ours
    const charts = chartsOf(reply);
    run.charts.free();
    run.charts = charts;
    Object.assign(run.summary, reply.summary);
    run.config = { ...run.config, output };
    if (!ours && running) return;
    state = normalize({ ...state, output });
    $('output').value = output;
    syncUrl();
    $('mc-plot').hidden = true; // the check compared the previous output
    $('mc-result').textContent = '';
    drawAll(charts);
    showSummary(run.summary);
    setStatus(`Done: refitted for ${output} in ${(reply.summary.fit_ms / 1000).toFixed(2)} s.`);
  } catch (err) {
    const mineStill = release();
    if (err.name === 'AbortError') {
      // cancelled by the user: the charts still show the previous output, and so does the control
      if (mineStill) {
        $('output').value = state.output;
        setStatus(`Cancelled the refit for ${output}; the charts show ${state.output}.`);
      }
      return;
    }
    if (lastRun === run) showError(err.message, fieldOf(err.message));
    throw err;
  }
}

async function runMonteCarlo() {
  if (!lastRun || running) return;
  const N = Number($('mc-runs').value);
  const run = lastRun;
  const job = run.job;
  clearError();
  if (!held(run)) return;
  if (!(Number.isInteger(N) && N >= 2 && N <= 100000)) {
    const e = new Error(`runs: ${$('mc-runs').value} is not a whole number of runs in 2..=100000`);
    showError(e.message, 'mc-runs');
    throw e;
  }
  const stop = stopper();
  const fail = (err) => stop.stop(err);
  try {
    await Promise.race([fitter.call('mc-start', { job, runs: N }), stop.promise]);
  } catch (err) {
    showError(err.message);
    throw err;
  }
  const t0 = performance.now();
  let done = 0;
  $('progress').max = N;
  $('progress').value = 0;
  $('cancel').disabled = false;
  $('mc-run').disabled = true;
  const tasks = Array.from({ length: N }, (_, i) => ({ kind: 'mc', i }));
  const sims = pool.run({ ...run.config, runs: N }, tasks, (task, flat) => {
    fitter.call('mc', { job, k: task.i, flat }, [flat.buffer]).catch(fail);
    done += 1;
    $('progress').value = done;
    const e = performance.now() - t0;
    setStatus(`Monte Carlo: ${done} of ${N} · ETA ${(((e / done) * (N - done)) / 1000).toFixed(1)} s`);
  });
  const simsJob = pool.job;
  running = { cancel: () => (pool.cancelJob(simsJob), fail(abortError())) };
  const mine = running;
  let reply;
  try {
    await Promise.race([sims, stop.promise]);
    setStatus(`Monte Carlo: comparing ${N} direct runs with the surrogate…`);
    reply = await Promise.race([fitter.call('mc-finish', { job }), stop.promise]);
  } catch (err) {
    pool.cancelJob(simsJob);
    if (running !== mine) throw err; // a run took over the page
    running = null;
    $('cancel').disabled = true;
    $('mc-run').disabled = false;
    if (err.name === 'AbortError') setStatus(`Monte Carlo cancelled after ${done} of ${N} runs.`);
    else showError(err.message);
    throw err;
  }
  if (running === mine) running = null;
  $('cancel').disabled = true;
  $('mc-run').disabled = false;
  if (lastRun !== run) return reply.cmp;
  const cmp = reply.cmp;
  run.charts.setMonteCarlo(reply.chart.meta, reply.chart.data);
  run.mc = cmp;
  $('mc-plot').hidden = false;
  run.charts.drawMonteCarlo($('mc-plot'), fit($('mc-plot')));
  $('mc-result').textContent =
    `${N} direct runs in ${((performance.now() - t0) / 1000).toFixed(1)} s. Largest difference from the surrogate over time: ` +
    `mean ${fmt(cmp.mean_max_abs_diff)} (${fmt(cmp.mean_rel_diff)} × the largest std), std ${fmt(cmp.std_max_abs_diff)}; ` +
    `Wasserstein-1 ≤ ${fmt(cmp.wasserstein_max)}, KS ≤ ${fmt(cmp.ks_max)}, RMS error at the same ζ ≤ ${fmt(cmp.rmse_max)}.`;
  setStatus('Monte Carlo check done.');
  return cmp;
}

// ---------------------------------------------------------------- downloads
function setDownloads(on) {
  document.querySelectorAll('[data-download]').forEach((b) => (b.disabled = !on));
}

function save(name, blob) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

async function download(kind) {
  if (!lastRun) return;
  const run = lastRun;
  if (kind !== 'png' && !held(run)) return;
  const base = `wheelrail-${state.preset || 'custom'}-${state.output}`;
  try {
    if (kind === 'stats-csv') save(`${base}-stats.csv`, new Blob([await fitter.call('export', { job: run.job, kind })], { type: 'text/csv' }));
    else if (kind === 'heatmap-csv') save(`${base}-heatmap.csv`, new Blob([await fitter.call('export', { job: run.job, kind })], { type: 'text/csv' }));
    else if (kind === 'json') {
      const { pce, fft } = await fitter.call('export', { job: run.job, kind: 'json' });
      const whole = { state, config: run.config, summary: run.summary, pce, fft };
      save(`${base}.json`, new Blob([JSON.stringify(whole)], { type: 'application/json' }));
    } else if (kind === 'png') {
      for (const id of CHARTS.concat(run.charts.hasMonteCarlo && !$('mc-plot').hidden ? ['mc-plot'] : [])) $(id).toBlob((b) => b && save(`${base}-${id}.png`, b), 'image/png');
    }
  } catch (err) {
    showError(err.message);
  }
}
