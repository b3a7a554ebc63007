// The view state: what the controls hold, what the URL carries, what
// window.wheelrail.getState()/setState() read and write. Plain data, no DOM.
//
// URL (query string), e.g.
//   ?preset=marr&u=marr:0.5:1&order=4&scheme=hammersley&seed=1&bins=10&samples=5000
//    &output=mu_total&fft=z_r&t0=1.7&t1=4&window=hann[&points=30][&range=0,1]
//    [&set=train_speed:30,marr:4e-05][&target_error=0.02][&max_runs=2000][&sobol_total=1][&adaptive=0][&embed=1]
// u = uncertain parameters, comma separated, each id:delta:alpha (alpha = beta).
// set = model parameters away from their defaults, comma separated, each id:value (sorted by id).
// The adaptive study is the default (the picture on screen states its error): adaptive=0 asks for
// the paper's method alone; target_error and max_runs are carried only when adaptive is on and
// they differ from their defaults, so a default link stays short. (Links written before the
// default changed carry adaptive=1&target_error=…&max_runs=…, which read as they did.)
// sobol_total=1: the adaptive study's total Sobol indices from a pick-freeze design within max_runs
// (the box; off when absent, so older links read as they did).

export const DEFAULTS = Object.freeze({
  preset: 'marr',
  uncertain: [{ id: 'marr', delta: 0.5, alpha: 1 }],
  order: 4,
  points: null,
  scheme: 'hammersley',
  seed: 1,
  bins: 10,
  samples: 5000,
  range: null,
  output: 'mu_total',
  fft: { series: 'z_r', t0: 1.7, t1: 4, window: 'hann' },
  set: {},
  adaptive: true,
  target_error: 0.05,
  max_runs: 1000,
  sobol_total: false,
  embed: false,
});

export function clone(x) {
  return JSON.parse(JSON.stringify(x));
}

const num = (s) => (s === null || s === undefined || s === '' ? null : Number(s));

// The eight inputs of the preset `all`; every other preset's name is its ids joined by '+'
// (src/study/presets.rs).
const ALL_INPUTS = ['marr', 'a_over_b', 'a', 'b', 'lateral', 'track_stiffness', 'track_damping', 'sleeper_distance'];

/** The ids a preset studies, for a state that names a preset without its inputs; else null. */
function presetInputs(preset) {
  if (!preset) return null;
  return preset === 'all' ? ALL_INPUTS : preset.split('+');
}

/** Fill the missing fields of a (partial) state with the defaults; keeps unknown values as given
 *  so that the engine, not this file, decides what is valid (and names the field). */
export function normalize(partial = {}) {
  const d = clone(DEFAULTS);
  const s = { ...d, ...partial };
  s.fft = { ...d.fft, ...(partial.fft || {}) };
  s.set = { ...(partial.set || {}) };
  // absent (or null) is the default, as src/study/view_state.rs reads it
  s.adaptive = partial.adaptive === undefined || partial.adaptive === null ? d.adaptive : !!partial.adaptive;
  s.sobol_total = partial.sobol_total === undefined || partial.sobol_total === null ? d.sobol_total : !!partial.sobol_total;
  s.uncertain = (partial.uncertain ?? presetInputs(partial.preset) ?? d.uncertain).map((u) =>
    typeof u === 'string' ? { id: u, delta: 0.5, alpha: 1 } : { id: u.id, delta: u.delta ?? 0.5, alpha: u.alpha ?? u.beta ?? 1 },
  );
  if (!('preset' in partial) && 'uncertain' in partial) s.preset = '';
  s.preset = s.preset || '';
  s.embed = !!s.embed;
  return s;
}

export function toQuery(state) {
  const s = normalize(state);
  const q = new URLSearchParams();
  if (s.preset) q.set('preset', s.preset);
  q.set('u', s.uncertain.map((u) => `${u.id}:${u.delta}:${u.alpha}`).join(','));
  q.set('order', s.order);
  if (s.points !== null && s.points !== undefined) q.set('points', s.points);
  q.set('scheme', s.scheme);
  q.set('seed', s.seed);
  q.set('bins', s.bins);
  q.set('samples', s.samples);
  if (s.range) q.set('range', `${s.range[0]},${s.range[1]}`);
  q.set('output', s.output);
  q.set('fft', s.fft.series);
  q.set('t0', s.fft.t0);
  q.set('t1', s.fft.t1);
  q.set('window', s.fft.window);
  const set = Object.keys(s.set).sort();
  if (set.length) q.set('set', set.map((id) => `${id}:${s.set[id]}`).join(','));
  if (s.adaptive) {
    if (s.target_error !== DEFAULTS.target_error) q.set('target_error', s.target_error);
    if (s.max_runs !== DEFAULTS.max_runs) q.set('max_runs', s.max_runs);
    if (s.sobol_total) q.set('sobol_total', '1');
  } else q.set('adaptive', '0');
  if (s.embed) q.set('embed', '1');
  return '?' + q.toString().replace(/%2C/gi, ',').replace(/%3A/gi, ':');
}

/** Parse a query string; returns null when it carries no view state. */
export function fromQuery(search) {
  const q = new URLSearchParams(search);
  const keys = ['preset', 'u', 'order', 'points', 'scheme', 'seed', 'bins', 'samples', 'range', 'output', 'fft', 't0', 't1', 'window', 'set', 'adaptive', 'target_error', 'max_runs', 'sobol_total'];
  const has = keys.some((k) => q.has(k));
  const p = {};
  if (q.has('embed')) p.embed = q.get('embed') !== '0';
  if (!has) return { partial: p, hasView: false };
  if (q.has('preset')) p.preset = q.get('preset');
  if (q.has('u')) {
    p.uncertain = q
      .get('u')
      .split(',')
      .filter(Boolean)
      .map((tok) => {
        const [id, delta, alpha] = tok.split(':');
        return { id, delta: num(delta) ?? 0.5, alpha: num(alpha) ?? 1 };
      });
  }
  for (const k of ['order', 'points', 'seed', 'bins', 'samples']) if (q.has(k)) p[k] = num(q.get(k));
  if (q.has('scheme')) p.scheme = q.get('scheme');
  if (q.has('output')) p.output = q.get('output');
  if (q.has('range')) {
    const r = q.get('range').split(',').map(num);
    p.range = r.length === 2 ? r : null;
  }
  const fft = {};
  if (q.has('fft')) fft.series = q.get('fft');
  if (q.has('t0')) fft.t0 = num(q.get('t0'));
  if (q.has('t1')) fft.t1 = num(q.get('t1'));
  if (q.has('window')) fft.window = q.get('window');
  if (Object.keys(fft).length) p.fft = fft;
  if (q.has('set')) {
    p.set = {};
    for (const tok of q.get('set').split(',').filter(Boolean)) {
      const at = tok.lastIndexOf(':');
      p.set[at < 0 ? tok : tok.slice(0, at)] = at < 0 ? null : num(tok.slice(at + 1));
    }
  }
  if (q.has('adaptive')) p.adaptive = q.get('adaptive') !== '0';
  if (q.has('sobol_total')) p.sobol_total = q.get('sobol_total') !== '0';
  for (const k of ['target_error', 'max_runs']) if (q.has(k)) p[k] = num(q.get(k));
  return { partial: p, hasView: true };
}

/** The engine's StudyConfig (snake_case, the CLI's pce option names) for a state. */
export function toConfig(state) {
  const s = normalize(state);
  const c = {
    uncertain: s.uncertain.map((u) => ({ id: u.id, delta: u.delta, alpha: u.alpha, beta: u.alpha })),
    order: s.order,
    scheme: s.scheme,
    seed: s.seed,
    output: s.output,
    bins: s.bins,
    samples: s.samples,
    fft: { series: s.fft.series, t0: s.fft.t0, t1: s.fft.t1, window: s.fft.window },
  };
  if (s.points !== null && s.points !== undefined) c.points = s.points;
  if (s.range) c.range = s.range;
  if (Object.keys(s.set).length) c.set = { ...s.set };
  if (s.adaptive) {
    c.adaptive = true;
    c.target_error = s.target_error;
    c.max_runs = s.max_runs;
    if (s.sobol_total) c.sobol_total = true;
  }
  return c;
}

/** The paper's method's config of an (adaptive) config: the same study without the adaptive keys,
 *  as toConfig writes a state with adaptive off. */
export function paperConfig(config) {
  const { adaptive, target_error, max_runs, sobol_total, ...paper } = config;
  return paper;
}

/** Whether an adaptive state's first design is the paper's (so that its first picture comes from the
 *  paper's method itself: run.js, runner.js's `paperFirst`): with fewer than four uncertain inputs,
 *  or given points (from four on the adaptive study starts from the order-2 design, src/study/
 *  adaptive.rs SPARSE_FROM_DIMS). boot.js starts that study's runs as the page loads. */
export function paperFirst(state) {
  return !!state.adaptive && (state.points !== null && state.points !== undefined ? true : state.uncertain.length < 4);
}

/** Best-effort inverse of toConfig, for wheelrail.run(config): which view shows this config.
 *  presets: {name: [ids]} from the engine. */
export function fromConfig(config, presets) {
  const p = {};
  const dDelta = config.delta ?? 0.5;
  const dAlpha = config.alpha ?? config.beta ?? 1;
  if (config.preset) {
    p.preset = config.preset;
    p.uncertain = (presets[config.preset] || []).map((id) => ({ id, delta: dDelta, alpha: dAlpha }));
  }
  if (Array.isArray(config.uncertain) && config.uncertain.length) {
    p.uncertain = config.uncertain.map((u) =>
      typeof u === 'string'
        ? { id: u, delta: dDelta, alpha: dAlpha }
        : { id: u.id, delta: u.delta ?? dDelta, alpha: u.alpha ?? u.beta ?? dAlpha },
    );
    if (!config.preset) p.preset = '';
  }
  for (const k of ['order', 'points', 'scheme', 'seed', 'bins', 'samples', 'range', 'output', 'adaptive', 'target_error', 'max_runs', 'sobol_total']) if (k in config) p[k] = config[k];
  if (config.fft) p.fft = { ...config.fft };
  if (config.set && typeof config.set === 'object') p.set = { ...config.set };
  return p;
}

/** Number of basis terms S = (n+p)! / (n! p!). */
export function basisSize(n, p) {
  let s = 1;
  for (let k = 1; k <= n; k++) s = (s * (p + k)) / k;
  return Math.round(s);
}

/** Default Q: 3S for one parameter, 2S otherwise; Gauss: (p+1)^n. */
export function defaultPoints(n, p, scheme) {
  if (scheme === 'gauss') return Math.pow(p + 1, n);
  const s = basisSize(n, p);
  return n <= 1 ? 3 * s : 2 * s;
}
