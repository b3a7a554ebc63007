// The gallery's catalogue: every figure of the paper's chapter 4 that the model produces, in one
// place. It is page content (captions in our words, the paper's zoom windows and stated numbers)
// that only the gallery reads, so it lives beside the gallery as a JS module rather than in the
// engine: editing a caption needs no wasm build, and tests/e2e/catalogue.test.mjs checks it
// against the paper's figure table without a browser.
//
// A figure: {id, kind, caption, preset, cases, outputs, window, zoom, paper, note}
//   kind     'series' (a deterministic run), 'pdf' (a study's PDF over time), 'spectrum'
//   preset   the case (a preset name), or null for the deterministic run
//   cases    every case the figure compares (4.78 has three); [preset] otherwise
//   outputs  the sub-panels, in the paper's order (output ids)
//   window   the time span drawn [t0, t1] in s (null: the whole run)
//   zoom     the paper's zoomed window [t0, t1] in s, drawn as a second panel, or null
//   early    the paper's panel of the first moments [0, t1] in s (its sub-figure "for 0.1 sec"), or null
//   paper    the numbers the paper states: [{what, paper, unit, ours: {output, stat, t0, t1}}]
//            stat: 'mean' over [t0, t1], 'first' value, 'maxabs' over the run; or {peaks} for spectra
//   note     what to keep in mind when comparing

const CREEP_NOTE =
  'Known mismatch: this model’s steady creep forces are F_long ≈ 0, F_lat ≈ −400 N and M_spin ≈ −14 N·m, and its steady ξ_long is near 0. ' +
  'The paper’s values agree with each other through its own yaw and lateral equilibria, but they need a contact ellipse with a/b ≈ 0.64, ' +
  'which the paper’s own Hertz equations and table reject at its radii (they give a/b ≈ 0.18); the cause cannot be recovered from the text, so the model keeps its equations.';
const MU_NOTE = 'The CoF coefficients are uncalibrated in the paper, so values of μ are relative: compare the trends.';

const LABEL = {
  r: 'roughness r', z_b: 'body displacement z_b', z_w: 'wheel displacement z_w', z_r: 'rail displacement z_r', y: 'lateral displacement y', psi: 'yaw angle ψ',
  R_w: 'wheel radius of curvature R_w', R_r: 'rail radius of curvature R_r', K_H: 'Hertzian stiffness K_H', F_n: 'normal contact force F_n',
  h_o: 'relative wheel–rail displacement h_o', a: 'semi-axis a', b: 'semi-axis b', xi_long: 'longitudinal creepage ξ_long', xi_lat: 'lateral creepage ξ_lat',
  xi_spin: 'spin creepage ξ_spin', F_long: 'longitudinal creep force', F_lat: 'lateral creep force', M_spin: 'spin creep moment',
  mu_total: 'total CoF μ_total', mu_slip: 'slip CoF μ_slip', mu_stick: 'stick CoF μ_stick',
};
export const label = (o) => LABEL[o] || o;
const list = (outs) => outs.map(label).join(', ').replace(/, ([^,]*)$/, ' and $1');
const steady = (output) => ({ output, stat: 'mean', t0: 2, t1: 4 });

const CASE_WORDS = {
  a_over_b: 'an uncertain ratio a/b', lateral: 'an uncertain lateral displacement', marr: 'an uncertain roughness amplitude (MARR)',
  sleeper_distance: 'an uncertain sleeper distance', track_stiffness: 'an uncertain track stiffness', track_damping: 'an uncertain track damping',
  'marr+lateral': 'uncertain MARR and lateral displacement', 'a+b': 'uncertain semi-axes a and b', 'marr+sleeper_distance': 'uncertain MARR and sleeper distance',
  'track_stiffness+track_damping': 'uncertain track stiffness and damping', 'a+b+lateral': 'uncertain a, b and lateral displacement',
  'marr+track_stiffness+sleeper_distance': 'uncertain MARR, track stiffness and sleeper distance',
};
export const caseWords = (preset) => (preset ? CASE_WORDS[preset] || preset : 'the deterministic run');

const det = (id, outputs, caption, extra = {}) => ({ id, kind: 'series', preset: null, cases: [], outputs, window: null, zoom: null, early: null, paper: [], note: '', caption, ...extra });

const DETERMINISTIC = [
  det('4.1', ['r'], 'The rail roughness, the model’s only excitation: a sinusoid of wavelength 0.5 m passed at 20 m/s (40 Hz), over the first 0.1 s.', { window: [0, 0.1] }),
  det('4.2', ['z_b', 'z_w', 'z_r'], 'Vertical displacements of the body, the wheel and the rail. The body settles within about 2 s; wheel and rail follow the 40 Hz roughness.', {
    paper: [
      { what: 'mean wheel displacement', paper: 1.3e-5, unit: 'm', ours: steady('z_w') },
      { what: 'mean rail displacement', paper: -5.6e-7, unit: 'm', ours: steady('z_r') },
      { what: 'largest body displacement (under)', paper: 0.05, unit: 'm', ours: { output: 'z_b', stat: 'maxabs' } },
    ],
  }),
  det('4.3', ['y', 'psi'], 'Lateral displacement and yaw angle of the wheelset: started by the initial velocities, they die away within about 2 s.', {
    paper: [
      { what: 'largest lateral displacement', paper: 2.2e-3, unit: 'm', ours: { output: 'y', stat: 'maxabs' } },
      { what: 'largest yaw angle (0.283°)', paper: (0.283 * Math.PI) / 180, unit: 'rad', ours: { output: 'psi', stat: 'maxabs' } },
    ],
  }),
  det('4.4', ['R_w', 'R_r'], 'Radii of curvature of the wheel and the rail at the contact point: they depend on the lateral displacement only, not on the roughness.', {
    paper: [
      { what: 'R_w at t = 0', paper: 0.46, unit: 'm', ours: { output: 'R_w', stat: 'first' } },
      { what: 'R_r at t = 0', paper: 7.259, unit: 'm', ours: { output: 'R_r', stat: 'first' } },
    ],
  }),
  det('4.5', ['K_H', 'F_n', 'h_o'], 'Hertzian stiffness, normal contact force and the relative wheel–rail displacement that drives it; F_n follows h_o at 40 Hz.', {
    paper: [{ what: 'Hertzian stiffness', paper: 1.54484e11, unit: 'N/m^1.5', ours: steady('K_H') }],
    note: 'The model uses (Γ/2)^(−1/2) in K_H, which gives 1.550e11 N/m at the paper’s radii.',
  }),
  det('4.6', ['a', 'b'], 'Semi-axes of the contact ellipse: they follow the normal force; b is the longer since R_r is much larger than R_w.'),
  det('4.7', ['xi_long', 'xi_lat', 'xi_spin'], 'Creepages: longitudinal, lateral and spin. Each settles to a nearly constant value with small oscillations.', {
    paper: [
      { what: 'steady ξ_long', paper: 1.9e-5, unit: '', ours: steady('xi_long') },
      { what: 'steady ξ_lat', paper: 2e-6, unit: '', ours: steady('xi_lat') },
      { what: 'steady ξ_spin', paper: 0.11, unit: '', ours: steady('xi_spin') },
    ],
    note: CREEP_NOTE,
  }),
  det('4.8', ['F_long', 'F_lat', 'M_spin'], 'Creep forces and the spin moment, from Kalker’s linear theory: they follow the creepages.', {
    paper: [
      { what: 'steady F_long', paper: -109, unit: 'N', ours: steady('F_long') },
      { what: 'steady F_lat', paper: -807, unit: 'N', ours: steady('F_lat') },
      { what: 'steady M_spin', paper: -5.21, unit: 'N·m', ours: steady('M_spin') },
    ],
    note: CREEP_NOTE,
  }),
  det('4.9', ['mu_total', 'mu_slip', 'mu_stick'], 'The coefficient of friction and its two parts: μ_stick peaks at the start, μ_slip is near zero for the first 0.3 s, and both settle after about 2 s.', { note: MU_NOTE }),
  det('4.10', ['mu_total', 'mu_slip', 'mu_stick'], 'The same over the first 0.5 s: the initial stick peak, loss of contact (μ = 0) at times, and the onset of slip near 0.3 s.', { window: [0, 0.5], note: MU_NOTE }),
];

/** The PDF figures of one case: its first figure number and its outputs, a panel group per entry. */
const PDF_CASES = [
  ['marr+lateral', 12, [['mu_total']]],
  ['a_over_b', 13, [['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['lateral', 16, [['R_w', 'R_r'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['marr', 21, [['h_o'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['sleeper_distance', 27, [['h_o'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['track_stiffness', 33, [['h_o'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['track_damping', 39, [['R_w'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['marr+lateral', 45, [['h_o'], ['F_n'], ['R_w', 'R_r'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['a+b', 52, [['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['marr+sleeper_distance', 55, [['h_o'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['track_stiffness+track_damping', 61, [['h_o'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['a+b+lateral', 67, [['mu_stick'], ['mu_slip'], ['mu_total']]],
  ['marr+track_stiffness+sleeper_distance', 70, [['h_o'], ['F_n'], ['a', 'b'], ['mu_stick'], ['mu_slip'], ['mu_total']]],
];

/** The paper's panels of the first moments (its sub-captions "… for 0.1 sec"), by figure. */
const EARLY = {
  4.28: 0.05, 4.34: 0.1, 4.36: 0.1, 4.39: 0.08, '4.40': 0.15, 4.41: 0.15, 4.42: 0.1, 4.47: 1, 4.53: 0.75,
  4.55: 0.1, 4.56: 0.1, 4.61: 0.1, 4.62: 0.15, 4.63: 0.1, 4.68: 0.75, '4.70': 0.15, 4.71: 0.15,
};

/** The paper's zoomed windows (its captions and sub-captions), by figure. */
const ZOOM = {
  4.15: [2.7, 3], 4.16: [2, 3], 4.21: [2.5, 3], 4.22: [2.5, 3], 4.23: [2.5, 3], 4.27: [2.5, 3], 4.28: [2.5, 3],
  '4.30': [2, 2.5], 4.31: [2, 2.5], 4.32: [2.3, 2.5], 4.33: [2.5, 3], 4.34: [2.5, 3], 4.35: [2.5, 3], 4.36: [2.5, 3],
  4.37: [2.5, 3], 4.38: [2.5, 3], 4.39: [2.5, 3], '4.40': [2.5, 3], 4.41: [2.5, 3], 4.42: [2.8, 3], 4.43: [2.8, 3.1],
  4.44: [2.8, 3.1], 4.45: [2.5, 3], 4.46: [2.5, 3], 4.47: [2, 3], 4.48: [2.5, 3], 4.55: [2.5, 3], 4.56: [2, 3],
  4.61: [2.2, 2.8], 4.62: [2, 3], 4.63: [2.5, 3], 4.64: [2.5, 3], 4.65: [2.5, 3], 4.66: [2.5, 3], '4.70': [2.4, 3], 4.71: [2.4, 3],
};

function pdfFigures() {
  const out = [];
  for (const [preset, first, groups] of PDF_CASES) {
    groups.forEach((outputs, k) => {
      const id = `4.${first + k}`;
      const intro = id === '4.12' ? ' The introductory example of the PDF pictures: each column is the histogram of μ_total at one time.' : '';
      out.push({
        id,
        kind: 'pdf',
        caption: `How the ${list(outputs)} spread over time with ${caseWords(preset)} (δ = 50 %, Beta(2, 2)): the probability of each value at each time, with the deterministic run as a line.${intro}`,
        preset,
        cases: [preset],
        outputs,
        window: null,
        zoom: ZOOM[id] || null,
        early: EARLY[id] ? [0, EARLY[id]] : null,
        paper: [],
        note: outputs.some((o) => o.startsWith('mu_')) ? MU_NOTE : '',
      });
    });
  }
  return out;
}

const SPECTRA = [
  {
    id: '4.76', kind: 'spectrum', preset: null, cases: [], outputs: ['mu_total', 'z_w', 'z_r'], window: [1.7, 4], zoom: null, early: null,
    caption: 'Amplitude spectra of the deterministic μ_total, wheel and rail displacements over 1.7–4 s (Hann window): the 40 Hz roughness and the sleeper passing at 33.3 Hz.',
    paper: [{ what: 'μ_total peaks', paper: [40.25, 80.5], unit: 'Hz', ours: { output: 'mu_total', peaks: true } }],
    note: 'The paper reads 40.25 Hz for the 40 Hz roughness (its frequency resolution over 2.3 s is 0.43 Hz).',
  },
  {
    id: '4.77', kind: 'spectrum', preset: 'sleeper_distance', cases: ['sleeper_distance'], outputs: ['z_r'], window: [1.7, 4], zoom: null, early: null,
    caption: 'Spectrum of the rail displacement: the deterministic run against the stochastic mean and 5–95 % band with an uncertain sleeper distance, whose spread broadens the sleeper line.',
    paper: [{ what: 'stochastic: wheel rotation line and side band', paper: [11.81, 46.81], unit: 'Hz', ours: { output: 'z_r', peaks: true } }],
    note: 'The paper reports the wheel’s rotational line moving from 7 Hz to 11.81 Hz and a side band right of the sleeper line.',
  },
  {
    id: '4.78', kind: 'spectrum', preset: 'sleeper_distance', cases: ['sleeper_distance', 'marr+sleeper_distance', 'marr+track_stiffness+sleeper_distance'], outputs: ['z_r'], window: [1.7, 4], zoom: null, early: null,
    caption: 'Spectrum of the rail displacement with one, two and three uncertain quantities (sleeper distance; with MARR; with MARR and track stiffness), each against the deterministic run.',
    paper: [
      { what: 'side band, sleeper distance', paper: [46.81], unit: 'Hz', ours: { case: 'sleeper_distance', peaks: true } },
      { what: 'side band, MARR + sleeper distance', paper: [32.38], unit: 'Hz', ours: { case: 'marr+sleeper_distance', peaks: true } },
      { what: 'side band, MARR + track stiffness + sleeper distance', paper: [28], unit: 'Hz', ours: { case: 'marr+track_stiffness+sleeper_distance', peaks: true } },
    ],
    note: 'The paper overlays the four spectra in one plot; here each case has its own panel. Its sleeper line reads 40.25 Hz.',
  },
];

export const FIGURES = [...DETERMINISTIC, ...pdfFigures(), ...SPECTRA];

/** The figures as window.wheelrailGallery.figures() lists them. */
export function figureList() {
  return FIGURES.map((f) => ({ id: f.id, caption: f.caption, preset: f.preset, outputs: [...f.outputs], zoom: f.zoom ? [...f.zoom] : null }));
}

/** The view state (www/state.js) that opens a figure's case and first output in the simulator. */
export function simulatorState(fig, presets) {
  const preset = fig.preset || 'marr'; // the deterministic run is drawn in every study; marr is the quickest
  const s = { preset, uncertain: (presets[preset] || []).map((id) => ({ id, delta: 0.5, alpha: 1 })), output: fig.outputs[0] };
  if (fig.kind === 'spectrum') s.fft = { series: fig.outputs[fig.outputs.length - 1], t0: fig.window[0], t1: fig.window[1], window: 'hann' };
  return s;
}
