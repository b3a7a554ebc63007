// The simulator page's wiring: the view state (www/state.js) <-> controls (controls.js) <-> URL, a
// study's run (run.js: its states and events, over runner.js's pool + fit worker) onto the page,
// the charts (charts.js), the live preview (preview.js:
// sliders rerun the deterministic model), the Monte Carlo check, the downloads (exports.js) and
// window.wheelrail (api.js). Drawing stays on this thread, the one job
// it keeps, since plotters-canvas measures text through the document.
import { engineModule, loadEngine, startWorkers } from './engine.js';
import { $, el, fmt, abortError, stopper, fieldOf } from './dom.js';
import { installApi } from './api.js';
import { buildControls, readControls, writeControls, updateBasisInfo, matchPreset, setStatus, showError, clearError, readSet, writeSet, applyGroup, paramOf } from './controls.js';
import { Previewer, drawPreview, stepsOf } from './preview.js';
import { GROUPS, fromPosition, rangeOf } from './sliders.js';
import { fitSpread } from './runner.js';
import { StudyRun } from './run.js';
import { chartsOf, drawSimulator, drawChart, SIMULATOR_CANVASES } from './charts.js';
import { download, setDownloads } from './exports.js';
import { DEFAULTS, clone, normalize, toQuery, fromQuery, toConfig, fromConfig } from './state.js';
import { embedChart, embedRefusal, embedRuns, nominalOnly, drawNominal, tell, tellRunState, embedQuery } from './embed.js';
import { describeCharts, describeHeatmap } from './chart-text.js';
import { FirstPicture } from './first-picture.js';

let LOO_WARN = 0.05; // replaced by the engine's study::LOO_WARNING

let presets = {}; // name -> [ids]
let pool = null;
let fitter = null; // the fit worker (www/fit-worker.js)
let state = normalize(DEFAULTS);
let lastRun = null; // { job, charts, config, summary, mc } of the last finished run (its data lives in the fit worker)
let running = null; // { cancel } while a run (simulations and fit) or a Monte Carlo check is in flight
let previewer = null; // the preview worker (preview.js), started by startPreviewer()
let prepaint = null; // the load's first picture (first-picture.js): the build-time one, checked
let startPreviewer = () => null;
// The preview's picture: the run the time-series chart shows ({run, set, output}), the pinned one,
// and whether the chart shows the preview or the study.
const preview = { shown: null, pinned: null, owner: 'study', draws: 0, error: false };

// ---------------------------------------------------------------- public API
const api = installApi({
  run: (config) => runConfig(withDefaultMode(config), { fromApi: true }),
  getState: () => clone(state),
  setState: (s) => setState(s),
  preview: (req) => previewApi(req),
  cancel: () => cancel(),
});

// ---------------------------------------------------------------- start
main().catch((err) => {
  showError(`The engine could not start: ${err.message || err}`);
  setStatus('Engine failed to load.');
  api.reject(err);
});

async function main() {
  const t0 = performance.now();
  // the engine's compile and the workers were started by boot.js as the page began to load
  performance.mark('wheelrail-main');
  const compiling = engineModule();
  compiling.then(() => performance.mark('wheelrail-compiled'));
  ({ pool, fitter } = startWorkers(compiling));
  const loaded = await loadEngine(compiling);
  prepaint = new FirstPicture($('pdf-heatmap'));
  window.wheelrail.firstPicture = prepaint.promise;
  presets = loaded.presets;
  if (Number.isFinite(loaded.info.loo_warning)) LOO_WARN = loaded.info.loo_warning;
  buildControls(loaded.info);
  const q = fromQuery(location.search);
  state = normalize({ ...q.partial, ...(q.hasView ? q.partial : {}) });
  document.body.classList.toggle('embed', state.embed);
  writeControls(state, presets);
  const refused = embedRefusal(state, presets); // an embed's link the page refuses (embed.js)
  if (refused) refuse(refused);
  // the preview worker starts once the first run is over (or at the first preview asked before):
  // its start-up would take a core from the first run's simulations
  startPreviewer = () => (previewer ||= new Previewer(loaded.module, showPreview));
  Object.defineProperty(window.wheelrail, 'previewShown', { get: () => (preview.owner === 'preview' && preview.shown ? { set: clone(preview.shown.set), output: preview.shown.output, idle: !previewer || previewer.idle } : null) });
  Object.defineProperty(window.wheelrail, 'previewDraws', { get: () => preview.draws });
  Object.defineProperty(window.wheelrail, 'workerStartup', { get: () => pool.startup });
  Object.defineProperty(window.wheelrail, 'poolWorkers', { get: () => ({ size: pool.size, live: pool.workers.length, computing: pool.computing }) });
  wireEvents();
  window.wheelrail.startup_ms = performance.now() - t0;
  window.wheelrail.interactive_at_ms = performance.now(); // since navigation start
  setStatus('Ready.');
  api.resolve();
  // the default view's picture computed at build time by this engine, checked against the study
  // computed below (first-picture.js): after the controls, whose layout its canvas's size then
  // includes, before the run's start, which waits for its file at most PICTURE_WAIT_MS (the
  // workers are simulating the boot job meanwhile); a file later than that is drawn when it comes
  await prepaint.arrival(PICTURE_WAIT_MS);
  prepaint.show(showBuildPicture);
  // A first picture (or the view the link describes) without a click; its summary is
  // wheelrail.firstRun (null if something newer took over), its span marked for traces. With the
  // adaptive study (the default) that picture is the paper's surrogate, and the refinement that
  // follows is wheelrail.firstRefined: the refined summary, or a cancelled one (`cancelled`) when
  // it was stopped; null when the load ran the paper's method alone or failed.
  performance.mark('wheelrail-first-run-start');
  let shown;
  const firstShown = new Promise((resolve) => (shown = resolve));
  const first = refused ? Promise.reject(new Error(refused)) : firstPicture(shown, loaded.info.outputs.map((o) => o.id));
  first.then(shown, () => shown(null)); // the paper's method alone: its end is its first picture
  first.finally(stopBuildPicture).catch(() => {});
  window.wheelrail.firstRun = firstShown.then((s) => (s && performance.mark('wheelrail-first-run-end'), s));
  window.wheelrail.firstRefined = first.then(
    (s) => (s.picture === 'adaptive' || s.cancelled ? s : null),
    (err) => (err && err.summary) || null,
  );
  // the preview's worker once the load's study is over: its start-up would take a core from the
  // refinement (a drag before that starts it, and stops the refinement); an embed, which has no
  // sliders unless its controls show, starts it only when a drag asks
  if (!state.embed) first.finally(startPreviewer).catch(() => {});
}

/** The load's first picture: the study, or in an embed of a nominal-run chart that run alone; an
 *  embed with lazy=1 waits for its parent's start, and a stop cancels it (embed.js). */
function firstPicture(onFirst, outputIds) {
  const nominal = () =>
    drawNominal(pool, state, outputIds).then(
      (s) => (setStatus('Done: the nominal run.'), s),
      (err) => {
        if (err.name === 'AbortError') setStatus('Stopped.');
        else refuse(err.message);
        throw err;
      },
    );
  return embedRuns(nominalOnly ? nominal : () => runState(state, { onFirst, prepaint }), () => (nominalOnly ? pool.cancel() : cancel()));
}

const BUILD_PICTURE = 'The picture shown was computed at build time by this engine';
// How long the load's run waits, once the page is ready, for the build-time picture's file
// (fetched as the page was parsed, its bytes reach this thread in tasks of their own) before it
// starts without: the picture is then drawn when it comes, unless the computed one came first.
const PICTURE_WAIT_MS = 200;

/** The build-time picture is drawn (first-picture.js): what the page says of it until it is checked. */
function showBuildPicture() {
  $('heatmap-note').textContent = "the paper's surrogate, computed at build time by this engine; the page is computing it to check it…";
  $('heatmap-note').className = 'note build';
  describeHeatmap(prepaint.charts, 'Computed at build time by this engine, not yet checked against the page’s own computation: ');
  setStatus(`${BUILD_PICTURE}; checking it…`);
}

/** The load's study is over (or stopped): a build-time picture never checked says so. */
function stopBuildPicture() {
  prepaint.stop();
  if (prepaint.state !== 'stopped' || running) return;
  $('heatmap-note').textContent = "the paper's surrogate, computed at build time by this engine; not checked: the study was stopped";
  $('heatmap-note').className = 'note';
}

/** The page cannot show its link: the error, and (in an embed) the parent is told. */
function refuse(message) {
  showError(message, fieldOf(message));
  setStatus('Not run: fix the highlighted setting.');
  tell('wheelrail:error', { error: message });
}

/** wheelrail.run(config): a config that does not say `adaptive` runs the adaptive study, the page's
 *  default; `adaptive: false` the paper's method alone. */
function withDefaultMode(config) {
  if (config === null || typeof config !== 'object' || Array.isArray(config)) return config;
  return config.adaptive === undefined || config.adaptive === null ? { ...config, adaptive: DEFAULTS.adaptive } : config;
}

function syncUrl() {
  // the embed's frame (embed.js: its chart, theme, controls) is fixed at load: keep it in the URL
  const frame = embedQuery(state.embed);
  const url = location.pathname + toQuery(state) + frame + location.hash;
  // a replaceState costs the browser a navigation-entry update and a redraw of its own UI,
  // so an unchanged URL is left alone
  if (url !== location.pathname + location.search + location.hash) history.replaceState(null, '', url);
}

// During a drag the URL follows at most every URL_EVERY_MS, the last value always: each
// replaceState costs the browser CPU that on 2 cores the preview's worker needs.
const URL_EVERY_MS = 250;
let urlSyncedAt = -Infinity;
let urlTimer = 0;
function syncUrlThrottled() {
  clearTimeout(urlTimer);
  const wait = urlSyncedAt + URL_EVERY_MS - performance.now();
  const sync = () => ((urlSyncedAt = performance.now()), syncUrl());
  if (wait <= 0) sync();
  else urlTimer = setTimeout(sync, wait);
}

function wireEvents() {
  wireForm();
  wireButtons();
}

/** The settings form: Run, the preset, a drag or a new setting, another output, a typed value. */
function wireForm() {
  const form = $('controls');
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    runState(readControls(state)).catch(() => {});
    // on a phone the settings are below the charts: show what the Run does (or the setting at fault)
    if (window.matchMedia('(max-width: 899px)').matches && !state.embed) {
      const target = $('error').hidden ? $('charts') : document.querySelector('[aria-invalid=true]') || $('error');
      target.scrollIntoView({ block: $('error').hidden ? 'start' : 'center' });
    }
  });
  $('preset').addEventListener('change', () => {
    const ids = presets[$('preset').value];
    if (!ids) return;
    const cur = readControls(state);
    const keep = new Map(cur.uncertain.map((u) => [u.id, u]));
    writeControls({ ...cur, preset: $('preset').value, uncertain: ids.map((id) => keep.get(id) || { id, delta: 0.5, alpha: 1 }) }, presets);
  });
  form.addEventListener('input', (e) => {
    // a drag or a new setting: the refinement on screen is of the old values, stop it at once
    stopRefining(e.target.dataset.role === 'slide' ? 'preview' : 'setting');
    if (e.target.dataset.role === 'slide') return onSlide(e.target);
    const row = e.target.closest('.uparam');
    if (row) {
      row.classList.toggle('on', row.querySelector('[data-role=on]').checked);
      // a hand-made selection is no longer the preset unless it matches one
      if (e.target.dataset.role === 'on') matchPreset(presets);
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
    // an adaptive study refined one output: another one is a study of its own (one still refining
    // gives way to it at once)
    const refining = running && running.refining === true;
    if (refining || (lastRun && !running && lastRun.summary && lastRun.summary.adaptive)) runState(readControls(state)).catch(() => {});
    else if (lastRun && !running) refitOutput($('output').value).catch(() => {});
  });
  // a typed value previews once it is complete (on change, not on every keystroke)
  form.addEventListener('change', (e) => {
    if (e.target.dataset.role !== 'value') return;
    const id = e.target.closest('.uparam').dataset.param;
    if (GROUPS[id]) applyGroup(id, e.target.value.trim() === '' ? 1 : Number(e.target.value));
    else writeSet(readSet(state.set));
    requestPreview(readSet(state.set)).catch(() => {});
  });
}

/** The page's buttons (Cancel and Escape, Pin, the adaptive study's offer, Monte Carlo, the
 *  downloads and the link) and the charts' resize. */
function wireButtons() {
  $('cancel').addEventListener('click', () => cancel());
  $('pin').addEventListener('click', () => togglePin().catch(() => {}));
  // the warning beside a picture without a stated error offers the adaptive study
  $('quality').addEventListener('click', (e) => {
    if (e.target.id !== 'run-adaptive') return;
    $('adaptive').checked = true;
    runState(readControls(state)).catch(() => {});
  });
  $('stale-run').addEventListener('click', () => $('controls').requestSubmit());
  $('mc-run').addEventListener('click', () => runMonteCarlo().catch(() => {}));
  document.querySelectorAll('[data-download]').forEach((b) => b.addEventListener('click', () => downloadKind(b.dataset.download, b.dataset.chart)));
  $('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      setStatus('Link copied.');
    } catch {
      setStatus(`Link: ${location.href}`);
    }
  });
  let timer = null;
  let width = null;
  new ResizeObserver(([entry]) => {
    // the charts follow the column's width (a canvas's height is its aspect ratio's): a taller
    // column (a longer note, the summary's warning after a picture) redraws nothing
    if (entry.contentRect.width === width) return;
    width = entry.contentRect.width;
    clearTimeout(timer);
    timer = setTimeout(redraw, 150);
  }).observe($('charts'));
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape' && running) cancel();
  });
}

// ---------------------------------------------------------------- charts
/** A finished study's charts; the time series becomes the study's again. */
function drawAll(charts, { keepPreview = false, heatmap = true } = {}) {
  const skip = (keepPreview && preview.owner === 'preview' ? ['series'] : []).concat(heatmap ? [] : ['heatmap']);
  if (!skip.length) {
    preview.owner = 'study';
    const note = 'deterministic, mean ± std';
    if ($('series-note').textContent !== note) $('series-note').textContent = note;
  }
  drawSimulator(charts, LOO_WARN, { mc: !$('mc-plot').hidden, skip });
  describeCharts(charts, LOO_WARN);
}

function redraw() {
  try {
    const charts = running && running.shown ? running.shown : lastRun && !running ? lastRun.charts : null;
    if (charts) drawSimulator(charts, LOO_WARN, { mc: !running && !$('mc-plot').hidden, skip: preview.owner === 'preview' ? ['series'] : [] });
    else if (prepaint) prepaint.redraw(); // the build-time picture, before the computed one
    if (preview.owner === 'preview' && preview.shown) drawShown();
  } catch (err) {
    showError(err.message);
  }
}

// ---------------------------------------------------------------- live preview
/** A slider moved: its value into the field (a group's factor into its members), then a preview. */
function onSlide(slider) {
  const id = slider.closest('.uparam').dataset.param;
  const v = fromPosition(rangeOf(slider), Number(slider.value));
  if (GROUPS[id]) {
    $(`v-${id}`).value = v === 1 ? '' : String(v);
    applyGroup(id, v);
  } else {
    $(`v-${id}`).value = v === paramOf(id).value ? '' : String(v);
  }
  requestPreview(readSet(state.set)).catch(() => {});
}

/** Asks the preview worker for a run with `set`; a bad value is shown at its field and rejects. */
async function requestPreview(set) {
  stopRefining('preview');
  try {
    return await startPreviewer().request(set, state.output);
  } catch (err) {
    if (err.name !== 'AbortError') {
      const field = fieldOf(err.message);
      showError(err.message, field && `set.${field}`);
      preview.error = true;
      setStatus('Preview not run: fix the highlighted value.');
    }
    throw err;
  }
}

/** The preview worker's answer: draw it (this is what wheelrail.preview waits for), then the view
 *  state follows the values and the study on screen is marked stale. */
function showPreview(req, run, ms) {
  const td = performance.now();
  preview.shown = { run, set: req.set, output: req.output };
  preview.owner = 'preview';
  drawShown();
  preview.draws += 1;
  const done = performance.now();
  const steps = stepsOf(run);
  $('series-note').textContent = `preview: deterministic run, ${steps} steps${preview.pinned ? '; grey: pinned' : ''}`;
  if (preview.error) {
    preview.error = false;
    clearError();
  }
  state = normalize({ ...state, set: req.set });
  syncUrlThrottled();
  showStale();
  return { elapsed_ms: done - req.t0, steps, run_ms: ms, draw_ms: done - td };
}

function drawShown() {
  const { run, output } = preview.shown;
  const pinned = preview.pinned && preview.pinned.output === output ? preview.pinned.run : null;
  drawPreview($('time-series'), output, run, pinned);
}

/** Whether the study on screen was computed with the values the controls now hold. */
function showStale() {
  const key = (set) => JSON.stringify(Object.keys(set || {}).sort().map((k) => [k, set[k]]));
  $('stale').hidden = !lastRun || key(lastRun.config.set) === key(state.set);
}

/** Pin keeps the curve on screen (a fresh preview of the current values if the chart shows the
 *  study) as a grey reference; pressed again, it lets go. */
async function togglePin() {
  if (preview.pinned) {
    preview.pinned = null;
  } else {
    if (preview.owner !== 'preview' || !preview.shown || preview.shown.output !== state.output) await requestPreview(readSet(state.set));
    preview.pinned = { ...preview.shown, run: preview.shown.run.slice() };
  }
  $('pin').setAttribute('aria-pressed', String(!!preview.pinned));
  $('pin').textContent = preview.pinned ? 'Unpin' : 'Pin curve';
  if (preview.owner === 'preview' && preview.shown) drawShown();
}

/** wheelrail.preview({set: {id: value}}): the values over the current ones, shown once drawn. */
async function previewApi(req) {
  if (!req || typeof req !== 'object' || !req.set || typeof req.set !== 'object' || Array.isArray(req.set)) {
    throw new Error('set: expected {set: {parameter id: value, …}}');
  }
  const result = await requestPreview({ ...readSet(state.set), ...req.set });
  writeSet(state.set);
  return result;
}

/** Whether the fit worker still holds the run's data (it is replaced after an engine failure). */
function held(run) {
  if (run.gen === fitter.generation) return true;
  showError('The fit worker was restarted after an engine failure, so this run’s data is gone: run it again.');
  $('mc-run').disabled = true;
  setDownloads(false);
  return false;
}

// ---------------------------------------------------------------- running
function cancel() {
  if (!running) return;
  running.cancel();
}

/** A drag (`preview`) or a new setting (`setting`) while an adaptive study refines: the refinement
 *  stops at once, and the best so far (or the paper's picture, if no fresh run had arrived) stays. */
function stopRefining(reason) {
  if (running && running.refining === true) running.cancel(reason);
}

async function setState(partial) {
  const next = normalize({ ...clone(state), ...partial, fft: { ...state.fft, ...(partial.fft || {}) } });
  if ('embed' in partial) document.body.classList.toggle('embed', !!partial.embed);
  writeControls(next, presets);
  return runState(next);
}

async function runState(s, { onFirst = null, prepaint = null } = {}) {
  const st = normalize(s);
  return runConfig(toConfig(st), { viewState: st, onFirst, prepaint });
}

/** Runs one study (a StudyRun, www/run.js) and shows it; resolves to the summary of the page's
 *  interface or rejects with the engine's Error. An adaptive study's first picture's summary goes
 *  to `onFirst`. */
async function runConfig(config, { fromApi = false, viewState = null, onFirst = null, prepaint = null } = {}) {
  if (running) running.abort ? running.abort() : running.cancel(); // a newer run: the older stops at once
  clearError();
  // no provisional heatmap over a build-time picture (the load's run, `prepaint`)
  const run = new StudyRun({ pool, fitter, config, heatmap: prepaint && prepaint.expected ? null : $('pdf-heatmap') });
  run.on('state', (d) => onRunState(run, d, { config, fromApi, viewState }));
  run.on('state', (d) => tellRunState(run, d, pool.size));
  run.on('error', ({ error }) => tell('wheelrail:error', { error: error.message }));
  run.on('progress', (d) => showProgress(d, prepaint));
  run.on('picture', (d) => showRunPicture(d, prepaint));
  run.on('summary', (d) => showRunSummary(d, onFirst, prepaint));
  run.on('error', showRunError);
  return run.start();
}

/** A run's transition: at its start the view follows it (the controls now, the URL at its end). */
function onRunState(run, d, { config, fromApi, viewState }) {
  if (d.state === 'simulating') {
    state = viewState ? normalize(viewState) : normalize({ ...fromConfig(config, presets), embed: state.embed });
    if (fromApi) writeControls(state, presets);
    running = run;
    showRunStart(d);
  }
  if (!['done', 'cancelled', 'failed'].includes(d.state) || d.from === 'idle') return;
  if (running === run) running = null;
  // the URL is written once the runs are over: its browser-side cost would otherwise be taken
  // from the simulations' cores at their start
  syncUrl();
  // a stopped or failed study leaves the last run's check and downloads (a failed draw has none)
  if (d.state === 'done' || d.during === 'drawing' || running) return; // (a newer run or check has the page)
  $('cancel').disabled = true;
  if (lastRun) {
    $('mc-run').disabled = false;
    setDownloads(true);
  }
  if (d.state !== 'cancelled') return;
  setStatus(d.status);
  $('progress').value = 0;
}

/** The summary's boxes before a run's numbers are in. */
function showRunStart({ S, Q, cond, adaptive }) {
  $('run').disabled = false;
  $('cancel').disabled = false;
  $('mc-run').disabled = true;
  setDownloads(false);
  $('sum-S').textContent = S;
  $('sum-Q').textContent = Q;
  $('sum-cond').textContent = fmt(cond);
  $('sum-loo').textContent = '…';
  $('sum-time').textContent = '…';
  $('sum-runs-box').hidden = !adaptive;
  $('sum-runs').textContent = '…';
  $('sum-err').textContent = '…';
  $('quality').textContent = '';
  $('quality').className = 'quality';
}

function showProgress({ value, max, status }, prepaint) {
  if (max !== undefined) $('progress').max = max;
  if (value !== undefined) $('progress').value = value;
  if (status !== undefined) setStatus(prepaint && prepaint.state === 'shown' ? `${status} (checking the picture computed at build time)` : status);
}

/** A run's picture: the provisional heatmap's note, the paper's first picture, or the final one,
 *  which becomes the page's last run (its data held by the fit worker's `job`). The load's first
 *  computed picture is checked against a build-time one on screen (`prepaint`), whose heatmap is
 *  not drawn again when it is the same bits. */
function showRunPicture(d, prepaint) {
  if (d.kind === 'provisional') {
    $('heatmap-note').textContent = `provisional: histogram of ${d.note} of ${d.total} runs so far`;
    $('heatmap-note').className = 'note provisional';
    return;
  }
  const heatmap = !prepaint || !d.charts || prepaint.check(d.charts).redraw;
  if (d.kind === 'paper') return (drawAll(d.charts, { heatmap }), prepaint && prepaint.drawn());
  if (lastRun) lastRun.charts.free();
  lastRun = { job: d.job, gen: d.generation, charts: d.charts, config: d.config, summary: null };
  fitter.call('keep', { job: d.job }).catch(() => {});
  // the page's writes after the drawing, which reads each canvas's size (a write first would force
  // a layout), and only where they change something
  try {
    // a refinement stopped by a drag leaves the time series to the preview being dragged
    if (d.draw) drawAll(d.charts, { keepPreview: d.stoppedBy === 'preview', heatmap });
    if (d.draw && prepaint) prepaint.drawn();
  } finally {
    $('cancel').disabled = true;
    if (!$('mc-plot').hidden) $('mc-plot').hidden = true;
    if ($('mc-result').textContent) $('mc-result').textContent = '';
  }
}

function showRunSummary({ summary, first, status }, onFirst, prepaint) {
  if (prepaint && prepaint.verdict) summary.first_picture = prepaint.verdict;
  if (first) {
    showSummary(summary);
    showVerdict(summary);
    if (onFirst) onFirst(summary);
    return;
  }
  lastRun.summary = summary;
  showSummary(summary);
  showVerdict(summary);
  showStale();
  setStatus(status);
  $('mc-run').disabled = false;
  setDownloads(true);
}

/** What the check of a build-time picture found (the summary's first_picture), beside the heatmap
 *  and in the status; the console has a mismatch's first differing number (first-picture.js). */
function showVerdict(s) {
  if (!s.first_picture || s.first_picture === 'engine' || s.picture === 'adaptive') return;
  const same = s.first_picture === 'build, verified';
  $('heatmap-note').textContent += same ? '; the picture computed at build time is this one, bit for bit' : '; the picture computed at build time differed from this one: redrawn (see the console)';
  setStatus(`${$('status').textContent} (${same ? 'checked: the picture computed at build time is the page’s own, bit for bit' : 'the picture computed at build time differed from the page’s own: redrawn from it'})`);
}

function showRunError({ error, status, during }) {
  if (during === 'run' && running) return; // a newer run or check has the page
  showError(error.message, fieldOf(error.message));
  setStatus(status);
}

// How often the nominal run leaves the rail: there μ is no friction level (the charts shade it;
// docs/MODEL.md §10, "Near loss of contact").
function showContactLoss(s) {
  const lost = s.contact_lost || [];
  const ms = (t) => (t * 1000).toFixed(1);
  $('sum-contact').textContent = lost.length ? `${lost.length}×` : 'never';
  $('sum-contact').title = lost.length
    ? `the nominal run is off the rail over ${lost.map(([a, b]) => `${ms(a)}–${ms(b)} ms`).join(', ')}; ` +
      `${(s.off_rail || []).length} stretch(es) with F_n under 5 % of the static force are shaded in the charts`
    : 'the nominal run keeps contact throughout';
}

function showSummary(s) {
  $('sum-S').textContent = s.S;
  $('sum-Q').textContent = s.Q;
  $('sum-cond').textContent = fmt(s.cond);
  $('sum-loo').textContent = fmt(s.loo_max);
  $('sum-time').textContent = `${(s.elapsed_ms / 1000).toFixed(2)} s`;
  $('sum-runs-box').hidden = !s.adaptive;
  showContactLoss(s);
  if (s.picture === 'adaptive') return showAdaptiveSummary(s);
  if (s.adaptive) $('sum-runs').textContent = s.runs ?? '…';
  // the largest stated error of the picture on screen: the paper's surrogate states none
  $('sum-err').textContent = s.refining ? 'none yet' : 'none';
  $('sum-err').title = "the paper's surrogate states no error of its PDF";
  const notes = [];
  if (s.loo_max > LOO_WARN) notes.push(`The surrogate misses its own runs where the leave-one-out error exceeds ${LOO_WARN} (max ${fmt(s.loo_max)} at t = ${fmt(s.loo_max_t)} s).`);
  if (s.cond > 1e6) notes.push(`cond(A) = ${fmt(s.cond)} is large: the design is nearly singular.`);
  const q = $('quality');
  q.className = notes.length ? 'quality bad' : 'quality';
  const clip = s.clipped ? `, ${s.clipped} of ${s.samples_total} samples outside the range (clipped)` : '';
  if (s.refining) {
    q.textContent = `${notes.join(' ')} The paper's surrogate: fresh runs are checking its PDF, which states no error until they are in.`.trim();
    $('heatmap-note').textContent = `the paper's surrogate (${s.Q + 1} runs); checking it with fresh runs…`;
    $('heatmap-note').className = 'note provisional';
    return;
  }
  // no stated error: the leave-one-out error is no measure of the PDF's (docs/MODEL.md §12), and a
  // higher order can make it worse (sleeper distance); the adaptive study states one
  const loo = notes.length ? '' : `Leave-one-out error ≤ ${fmt(s.loo_max)}, but that measures the surrogate at its design points, not its PDF. `;
  const button = el('button', { type: 'button', id: 'run-adaptive', text: 'Run the adaptive study' });
  q.replaceChildren(`${notes.join(' ')} ${loo}This picture states no error of its PDF. `.trimStart(), button, ' states each time’s error (or check with Monte Carlo below).');
  q.className = 'quality bad';
  $('heatmap-note').textContent = `the paper's surrogate, ${s.samples} samples per time, no stated error${clip}`;
  $('heatmap-note').className = 'note';
}

/** An adaptive study's summary: its runs and largest stated error; the warnings are the report's
 *  notes (what is shown: which times come from direct runs, which miss the target). */
function showAdaptiveSummary(s) {
  $('sum-runs').textContent = s.runs;
  $('sum-err').textContent = fmt(s.pdf_error_max);
  $('sum-err').title = 'the largest Kolmogorov–Smirnov error stated for a time of the picture (≈ 95 % confidence)';
  const within = s.over_target === 0;
  $('quality').textContent = s.notes.length
    ? s.notes.map((n) => n.charAt(0).toUpperCase() + n.slice(1).replace('--max-runs', 'the budget') + '.').join(' ')
    : `Every time's PDF is within the stated error ≤ ${fmt(s.pdf_error_max)} (target ${s.target_error}).`;
  $('quality').className = within ? 'quality' : 'quality bad';
  const from = s.sampled ? `, ${s.sampled} times from direct runs` : '';
  const marked = within ? '' : `; ${s.over_target} times above the target, marked along the top`;
  $('heatmap-note').textContent = `adaptive: ${s.runs} runs${from}, stated error ≤ ${fmt(s.pdf_error_max)} (target ${s.target_error})${marked}`;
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
    const reply = await fitSpread({ pool, fitter, job: run.job, config: run.config, output, stop, onPoolJob: (id) => (poolJob = id) });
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
  drawChart(run.charts, 'mc', $('mc-plot'));
  $('mc-result').textContent =
    `${N} direct runs in ${((performance.now() - t0) / 1000).toFixed(1)} s. Largest difference from the surrogate over time: ` +
    `mean ${fmt(cmp.mean_max_abs_diff)} (${fmt(cmp.mean_rel_diff)} × the largest std), std ${fmt(cmp.std_max_abs_diff)}; ` +
    `Wasserstein-1 ≤ ${fmt(cmp.wasserstein_max)}, KS ≤ ${fmt(cmp.ks_max)}, RMS error at the same ζ ≤ ${fmt(cmp.rmse_max)}.`;
  setStatus('Monte Carlo check done.');
  return cmp;
}

// ---------------------------------------------------------------- downloads
async function downloadKind(kind, chart) {
  if (!lastRun) return;
  const run = lastRun;
  // the charts (PNG, SVG) are drawn from the chart data this thread holds; the rest asks the fit worker
  if (kind !== 'png' && kind !== 'svg' && !held(run)) return;
  const canvases = Object.values(SIMULATOR_CANVASES).concat(run.charts.hasMonteCarlo && !$('mc-plot').hidden ? ['mc-plot'] : []);
  try {
    await download(kind, { run, state, fitter, canvases, chart, looWarn: LOO_WARN });
  } catch (err) {
    showError(err.message);
  }
}
