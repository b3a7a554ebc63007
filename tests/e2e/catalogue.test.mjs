// The gallery's catalogue (www/catalogue.js) against the paper's chapter-4 figure table: every
// figure the model produces, its case and its outputs in the paper's order. The expected table
// is written out here, from the paper's list of figures, so that the two are independent.
// Run: cd tests/e2e && node --test catalogue.test.mjs  (no browser, no build)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { FIGURES, figureList, simulatorState } from '../../www/catalogue.js';
import { normalize, toQuery, fromQuery } from '../../www/state.js';

const D = null; // the deterministic run
const STICK_SLIP_TOTAL = [['mu_stick'], ['mu_slip'], ['mu_total']];
const SIX = [['h_o'], ['F_n'], ['a', 'b'], ...STICK_SLIP_TOTAL];
// [first figure, case, outputs of each figure in turn]
const TABLE = [
  [1, D, [['r'], ['z_b', 'z_w', 'z_r'], ['y', 'psi'], ['R_w', 'R_r'], ['K_H', 'F_n', 'h_o'], ['a', 'b'], ['xi_long', 'xi_lat', 'xi_spin'], ['F_long', 'F_lat', 'M_spin'], ['mu_total', 'mu_slip', 'mu_stick'], ['mu_total', 'mu_slip', 'mu_stick']]],
  // 4.11 is a schematic of PDF slices: no model output
  [12, 'marr+lateral', [['mu_total']]],
  [13, 'a_over_b', STICK_SLIP_TOTAL],
  [16, 'lateral', [['R_w', 'R_r'], ['a', 'b'], ...STICK_SLIP_TOTAL]],
  [21, 'marr', SIX],
  [27, 'sleeper_distance', SIX],
  [33, 'track_stiffness', SIX],
  [39, 'track_damping', [['R_w'], ['F_n'], ['a', 'b'], ...STICK_SLIP_TOTAL]],
  [45, 'marr+lateral', [['h_o'], ['F_n'], ['R_w', 'R_r'], ['a', 'b'], ...STICK_SLIP_TOTAL]],
  [52, 'a+b', STICK_SLIP_TOTAL],
  [55, 'marr+sleeper_distance', SIX],
  [61, 'track_stiffness+track_damping', SIX],
  [67, 'a+b+lateral', STICK_SLIP_TOTAL],
  [70, 'marr+track_stiffness+sleeper_distance', SIX],
  [76, D, [['mu_total', 'z_w', 'z_r']]],
  [77, 'sleeper_distance', [['z_r']]],
  [78, 'sleeper_distance', [['z_r']]],
];
const EXPECTED = TABLE.flatMap(([first, preset, groups]) => groups.map((outputs, k) => ({ id: `4.${first + k}`, preset, outputs })));

test('the catalogue lists exactly the paper’s model figures, with their cases and outputs in order', () => {
  assert.equal(EXPECTED.length, 77);
  const got = figureList().map(({ id, preset, outputs }) => ({ id, preset, outputs }));
  assert.deepEqual(got, EXPECTED);
});

test('each figure has a caption, a kind that fits its case, and zoom windows inside the run', () => {
  for (const f of FIGURES) {
    assert.ok(f.caption.length > 40, `${f.id}: caption`);
    const n = Number(f.id.slice(2));
    const kind = n <= 10 ? 'series' : n <= 75 ? 'pdf' : 'spectrum';
    assert.equal(f.kind, kind, `${f.id}: kind`);
    if (f.zoom) assert.ok(f.zoom[0] >= 0 && f.zoom[0] < f.zoom[1] && f.zoom[1] <= 4, `${f.id}: zoom ${f.zoom}`);
    assert.ok(f.kind === 'pdf' || !f.zoom, `${f.id}: only PDF figures have zoom windows`);
    if (f.preset) assert.equal(f.cases[0], f.preset);
  }
  // the paper's zoom windows that differ from the usual 2.5–3 s
  const zoom = Object.fromEntries(FIGURES.map((f) => [f.id, f.zoom]));
  assert.deepEqual([zoom['4.15'], zoom['4.30'], zoom['4.31'], zoom['4.32'], zoom['4.43'], zoom['4.44']], [[2.7, 3], [2, 2.5], [2, 2.5], [2.3, 2.5], [2.8, 3.1], [2.8, 3.1]]);
  const early = Object.fromEntries(FIGURES.map((f) => [f.id, f.early]));
  assert.deepEqual([early['4.28'], early['4.53'], early['4.71'], early['4.26']], [[0, 0.05], [0, 0.75], [0, 0.15], null]);
  for (const f of FIGURES) if (f.early) assert.equal(f.kind, 'pdf', `${f.id}: early panels are PDF panels`);
  assert.deepEqual(FIGURES.find((f) => f.id === '4.78').cases, ['sleeper_distance', 'marr+sleeper_distance', 'marr+track_stiffness+sleeper_distance']);
});

test('the paper’s stated numbers are shown where it states them, with the creep-force mismatch noted', () => {
  const f = (id) => FIGURES.find((x) => x.id === id);
  assert.deepEqual(f('4.7').paper.map((n) => n.paper), [1.9e-5, 2e-6, 0.11]);
  assert.deepEqual(f('4.8').paper.map((n) => n.paper), [-109, -807, -5.21]);
  assert.deepEqual(f('4.78').paper.map((n) => n.paper), [[46.81], [32.38], [28]]);
  for (const id of ['4.7', '4.8']) assert.match(f(id).note, /mismatch/i);
});

test('a figure’s simulator link carries its case and output through the URL state', () => {
  const presets = { marr: ['marr'], 'a+b': ['a', 'b'], sleeper_distance: ['sleeper_distance'] };
  const back = (fig) => normalize(fromQuery(toQuery(normalize(simulatorState(fig, presets)))).partial);
  const s = back(FIGURES.find((x) => x.id === '4.53'));
  assert.equal(s.preset, 'a+b');
  assert.deepEqual(s.uncertain.map((u) => u.id), ['a', 'b']);
  assert.equal(s.output, 'mu_slip');
  const spec = back(FIGURES.find((x) => x.id === '4.77'));
  assert.equal(spec.fft.series, 'z_r');
});
