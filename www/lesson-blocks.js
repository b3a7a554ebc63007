// The interactive parts of a lesson, built from its fenced blocks (lessons/*.md, docs/lessons.md):
// a `predict` block becomes a prediction form with a Commit button, a `setup` block a button that
// puts the embedded simulator in its state, a `claim` block a statement that shows its measured
// value once checked, or, with an `ask`, a check question. Plain DOM, no engine: lesson-view.js
// wires them to the student's saved work, the checker and the simulator.

let serial = 0;
const uid = (what) => `lesson-${what}-${++serial}`;

export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  e.append(...children.filter((c) => c !== null && c !== undefined));
  return e;
}

/** A measured value as the lesson shows it: 4 significant digits, its unit. */
export function formatValue(value, unit) {
  if (typeof value !== 'number' || !Number.isFinite(value)) return String(value);
  const v = Number(value.toPrecision(4)).toString();
  return unit ? `${v} ${unit}` : v;
}

/** Ruled lines for a handwritten answer: shown on paper only (lessons.css). */
const answerSpace = (lines = 3) => el('div', { class: 'answer-space', 'aria-hidden': 'true' }, ...Array.from({ length: lines }, () => el('span')));

function choicesInput(p, name) {
  return p.choices.map((c, k) => {
    const id = `${name}-${k}`;
    return el('div', { class: 'choice' }, el('input', { type: 'radio', name, id, value: c }), el('label', { for: id, text: c }));
  });
}

function numberInput(p, name) {
  const unit = p.number && p.number.unit ? p.number.unit : '';
  return [
    el('label', { for: name, text: unit ? `Your answer, in ${unit}` : 'Your answer' }),
    el('input', { type: 'number', step: 'any', id: name, name, inputmode: 'decimal', class: 'number' }),
  ];
}

/** A `predict` block: a form whose submit (Commit) records the prediction. */
export function predictForm(p) {
  const name = uid('predict');
  const inputs = Array.isArray(p.choices) ? choicesInput(p, name) : numberInput(p, name);
  const legend = el('legend', {}, el('span', { class: 'tag', text: 'Predict: ' }), p.question);
  const form = el(
    'form',
    { class: 'predict', 'data-id': p.id, novalidate: true },
    el('fieldset', {}, legend, ...inputs, answerSpace(2)),
    el('div', { class: 'commit-bar' }, el('button', { type: 'submit', class: 'primary', text: 'Commit' })),
    el('p', { class: 'note', role: 'status' }),
    el('p', { class: 'model-answer', hidden: true, 'aria-live': 'polite' }),
  );
  form.prediction = p;
  return form;
}

/** The prediction the form holds now, as text ('' if none). */
export function predictionValue(form) {
  const picked = form.querySelector('input[type=radio]:checked');
  if (picked) return picked.value;
  const n = form.querySelector('input[type=number]');
  return n ? n.value.trim() : '';
}

export function setPredictionValue(form, value) {
  for (const r of form.querySelectorAll('input[type=radio]')) r.checked = r.value === value;
  const n = form.querySelector('input[type=number]');
  if (n) n.value = value ?? '';
}

/** A `setup` block: its button, and a line that says what the simulator is doing. */
export function setupButton(s) {
  const box = el(
    'div',
    { class: 'setup', 'data-id': s.id },
    el('button', { type: 'button', class: 'primary', text: s.label || 'Set up the simulator' }),
    el('p', { class: 'print-only', text: `In the simulator: ${s.label || s.id}` }),
    el('p', { class: 'note', role: 'status' }),
  );
  box.setup = s;
  return box;
}

/** A `claim` block without `ask`: its statement, and its value once checked. */
export function claimStatement(c) {
  const box = el(
    'p',
    { class: 'claim', 'data-id': c.id },
    el('span', { class: 'claim-text', text: c.text }),
    ' ',
    el('span', { class: 'claim-value', role: 'status', text: '' }),
  );
  box.claim = c;
  return box;
}

/** A `claim` block with `ask`: a check question answered with a number. */
export function askForm(c) {
  const id = uid('ask');
  const unit = c.unit ? ` (${c.unit})` : '';
  const form = el(
    'form',
    { class: 'ask', 'data-id': c.id, novalidate: true },
    el('label', { for: id }, el('span', { class: 'tag', text: 'Check: ' }), `${typeof c.ask === 'string' ? c.ask : c.text}${unit}`),
    el('div', { class: 'row' }, el('input', { type: 'number', step: 'any', id, inputmode: 'decimal', class: 'number' }), el('button', { type: 'submit', text: 'Check my answer' })),
    answerSpace(2),
    el('p', { class: 'feedback', role: 'status' }),
  );
  form.claim = c;
  return form;
}

/** The words for a check question's answer `given` against the engine's `result`. */
export function feedback(c, given, result) {
  const unit = result.unit || c.unit || '';
  const value = formatValue(result.value, unit);
  const tol = Number.isFinite(c.tol) ? c.tol : Math.abs(result.value) * 0.02;
  const off = Math.abs(given - result.value);
  if (off <= tol) return { right: true, text: `Right: the model gives ${value}, and your ${formatValue(given, unit)} is within ${formatValue(tol, unit)} of it. ${c.text}` };
  const side = given < result.value ? 'low' : 'high';
  return { right: false, text: `Not yet: your ${formatValue(given, unit)} is ${formatValue(off, unit)} too ${side}; the model gives ${value} (an answer within ${formatValue(tol, unit)} counts). ${c.text}` };
}
