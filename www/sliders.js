// The preview sliders: each model parameter's value as a number field and a slider over a
// sensible range (log scale where the range spans decades), and the track's stiffness and
// damping as one scale factor over their three springs or dampers. The values live in the view
// state's `set` ({id: value}); a parameter at its default is not in it.
import { el } from './dom.js';

/** Slider positions: fine enough for a smooth drag, coarse enough that an arrow key moves visibly. */
export const STEPS = 200;

/** The quantities scaled together by one slider (the paper's uncertain track quantities). */
export const GROUPS = {
  track_stiffness: ['k_pad', 'k_sleeper', 'k_ballast'],
  track_damping: ['c_pad', 'c_sleeper', 'c_ballast'],
};

/** The range a slider covers for a parameter row of describe(): a decade either side of the
 *  value in use, within the allowed range; log when that spans more than a factor 20 and stays
 *  positive; the whole allowed range, linear, for a value of zero. */
export function sliderRange(p) {
  const v = p.value;
  if (!(v > 0)) return { lo: p.min, hi: p.max, log: false };
  const lo = Math.max(p.min, v / 10);
  const hi = Math.min(p.max, v * 10);
  return { lo, hi, log: lo > 0 && hi / lo > 20 };
}

export function toPosition(r, x) {
  const f = r.log ? Math.log(x / r.lo) / Math.log(r.hi / r.lo) : (x - r.lo) / (r.hi - r.lo);
  return Math.round(Math.min(1, Math.max(0, f)) * STEPS);
}

/** The value at a slider position, to three significant digits (short URLs, steady labels). */
export function fromPosition(r, pos) {
  const f = pos / STEPS;
  const x = r.log ? r.lo * Math.pow(r.hi / r.lo, f) : r.lo + f * (r.hi - r.lo);
  return Number(x.toPrecision(3));
}

/** The value field and slider of a parameter row (or of a group's factor). */
export function valueControls(id, { range, placeholder, title, unit = '' }) {
  const box = el('div', { class: 'pvalue' });
  box.append(
    el('input', { type: 'number', id: `v-${id}`, step: 'any', placeholder, inputmode: 'decimal', 'aria-label': `value of ${id}${unit ? ` [${unit}]` : ''} (empty: the default)`, 'data-role': 'value' }),
    el('input', { type: 'range', id: `s-${id}`, min: '0', max: String(STEPS), step: '1', value: String(toPosition(range, Number(placeholder.replace(/^×/, '')))), 'aria-label': `slide ${id} to preview (${range.log ? 'log scale' : 'linear'}, ${range.lo} to ${range.hi})`, title, 'data-role': 'slide', 'data-lo': range.lo, 'data-hi': range.hi, 'data-log': range.log ? '1' : '0' }),
  );
  return box;
}

/** The range a slider element covers. */
export function rangeOf(slider) {
  return { lo: Number(slider.dataset.lo), hi: Number(slider.dataset.hi), log: slider.dataset.log === '1' };
}

/** A group's factor from the state's set (the first member's value over its default), 1 if unset. */
export function groupFactor(group, set, params) {
  const first = GROUPS[group][0];
  return first in set ? set[first] / params.get(first).value : 1;
}
