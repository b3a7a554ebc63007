// The simulator's settings form: built from the engine's describe() table, read into and written
// from the view state (www/state.js), and the status line and error box beside it.
import { $, el } from './dom.js';
import { DEFAULTS, normalize, basisSize, defaultPoints } from './state.js';
import { GROUPS, sliderRange, valueControls, toPosition, groupFactor } from './sliders.js';

export const PAPER_UNCERTAIN = ['marr', 'a_over_b', 'a', 'b', 'lateral', 'track_stiffness', 'track_damping', 'sleeper_distance'];

let params = new Map(); // id -> describe()'s parameter row

/** The parameter row of describe() for an id, or undefined. */
export const paramOf = (id) => params.get(id);

/** A row's value and slider: a parameter's own, a group's scale factor, or a note why there is none. */
function valueBox(id) {
  const p = params.get(id);
  if (p) return valueControls(id, { range: sliderRange(p), placeholder: String(p.value), unit: p.unit, title: `${id}: slide to preview the deterministic run` });
  if (GROUPS[id]) return valueControls(id, { range: { lo: 0.1, hi: 10, log: true }, placeholder: '1', title: `scales ${GROUPS[id].join(', ')} together (their own sliders are under Other model parameters)` });
  return el('small', { class: 'pnote', text: 'a result of the contact model: no slider' });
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
  row.append(cb, name, d, a, valueBox(id));
  return row;
}

/** Fills the preset, uncertain-parameter and output controls from describe(). */
export function buildControls(info) {
  params = new Map(info.params.filter((p) => p.default !== null && p.default !== undefined).map((p) => [p.id, p]));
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

export function rows() {
  return [...document.querySelectorAll('.uparam')];
}

/** The state the controls describe. Empty numbers become NaN so the engine names the field.
 *  `state`: the current view state, for the fields without controls of their own. */
export function readControls(state) {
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
    set: readSet(state.set),
    adaptive: $('adaptive').checked,
    // an empty field is the default; anything else goes to the engine, which names a bad one
    target_error: n('target-error') ?? DEFAULTS.target_error,
    max_runs: n('max-runs') ?? DEFAULTS.max_runs,
    sobol_total: $('sobol-total').checked,
    embed: state.embed,
  });
}

/** Writes a view state into the controls. `presets`: {name: [ids]}. */
export function writeControls(s, presets) {
  // only what differs is written: each write of a form control's value makes Chrome's autofill
  // agent re-scan the form (a forced layout), and a run through the API writes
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
  writeSet(s.set);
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
  put($('adaptive'), 'checked', !!s.adaptive);
  setv('target-error', s.target_error);
  setv('max-runs', s.max_runs);
  put($('sobol-total'), 'checked', !!s.sobol_total);
  updateBasisInfo();
}

/** The parameter values the value fields hold ({id: value}); empty fields and defaults are left out,
 *  a field that is not a number becomes NaN so that the engine names it. Ids of `carried` without a
 *  field of their own (e.g. m_rail from a link) are kept. */
export function readSet(carried = {}) {
  const set = {};
  for (const [id, v] of Object.entries(carried)) if (!$(`v-${id}`)) set[id] = v;
  for (const [id, p] of params) {
    const f = $(`v-${id}`);
    const v = f ? f.value.trim() : '';
    if (v === '') continue;
    const x = Number(v);
    if (x !== p.value) set[id] = x;
  }
  return set;
}

/** Writes a set into the value fields and sliders (groups show their factor). */
export function writeSet(set) {
  for (const [id, p] of params) {
    const f = $(`v-${id}`);
    if (!f) continue;
    const v = id in set ? String(set[id]) : '';
    if (f.value !== v) f.value = v;
    placeSlider(id, id in set ? set[id] : p.value);
  }
  for (const g of Object.keys(GROUPS)) {
    const f = $(`v-${g}`);
    if (!f) continue;
    const k = groupFactor(g, set, params);
    const v = GROUPS[g].some((m) => m in set) ? String(Number(k.toPrecision(3))) : '';
    if (f.value !== v) f.value = v;
    placeSlider(g, k);
  }
}

function placeSlider(id, value) {
  const s = $(`s-${id}`);
  if (!s || !Number.isFinite(value)) return;
  const pos = String(toPosition({ lo: Number(s.dataset.lo), hi: Number(s.dataset.hi), log: s.dataset.log === '1' }, value));
  if (s.value !== pos) s.value = pos;
}

/** A group's factor (from its slider or field) written into its members' value fields and sliders. */
export function applyGroup(group, factor) {
  for (const m of GROUPS[group]) {
    const p = params.get(m);
    const v = Number((p.value * factor).toPrecision(3));
    $(`v-${m}`).value = v === p.value ? '' : String(v);
    placeSlider(m, v);
  }
}

export function updateBasisInfo() {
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

/** After a checkbox change: the preset whose ids the selection matches, or custom. */
export function matchPreset(presets) {
  const ids = rows().filter((r) => r.querySelector('[data-role=on]').checked).map((r) => r.dataset.param);
  const match = Object.entries(presets).find(([, p]) => p.length === ids.length && p.every((x) => ids.includes(x)));
  $('preset').value = match ? match[0] : '';
}

// ---------------------------------------------------------------- status and errors
export function setStatus(text) {
  $('status').textContent = text;
}

export function showError(msg, field) {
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

export function clearError() {
  $('error').hidden = true;
  $('error').textContent = '';
  document.querySelectorAll('[aria-invalid]').forEach((x) => x.removeAttribute('aria-invalid'));
}

/** The control an engine error's field names (the first setting at fault). */
export function controlFor(field) {
  const f = String(field).replace(/^(fft|config)\./, '');
  const direct = { order: 'order', points: 'points', scheme: 'scheme', seed: 'seed', bins: 'bins', samples: 'samples', range: 'range-lo', output: 'output', series: 'fft-series', t0: 't0', t1: 't1', window: 'window', preset: 'preset', uncertain: 'uncertain', adaptive: 'adaptive', target_error: 'target-error', max_runs: 'max-runs', sobol_total: 'sobol-total' };
  if (direct[f]) return $(direct[f]);
  const set = f.match(/^set\.([A-Za-z0-9_]+)$/);
  if (set && $(`v-${set[1]}`)) return $(`v-${set[1]}`);
  const m = f.match(/^([A-Za-z0-9_]+)(?:\.(delta|alpha|beta))?$/);
  if (m && $(`u-${m[1]}`)) return $(m[2] ? `${m[2] === 'delta' ? 'd' : 'a'}-${m[1]}` : `d-${m[1]}`);
  return null;
}
