// One lesson on the page: its goals, level and time at the top, its Markdown rendered by the
// shared renderer (markdown.js) with its fenced blocks turned into the interactive parts
// (lesson-blocks.js), and the gate: everything from `## Set up` on is `hidden` until every
// prediction is committed. The student's work is kept in this browser (lesson-store.js).
import { render } from './markdown.js';
import { bodyOf } from './lesson-source.js';
import { el, formatValue, predictForm, predictionValue, setPredictionValue, setupButton, claimStatement, askForm, feedback } from './lesson-blocks.js';
import { loadWork, saveWork, clearWork } from './lesson-store.js';
import { LessonSimulator } from './lesson-sim.js';

export const LEVELS = { introductory: 'Introductory', intermediate: 'Intermediate', advanced: 'Advanced' };

/** The top of the lesson: title, level and time, goals, prerequisites, the model's sections. */
function header(meta, onStartOver) {
  const goals = el('ul', { class: 'goals' }, ...meta.goals.map((g) => el('li', { text: g })));
  const facts = el('p', { class: 'facts' }, `${LEVELS[meta.level] || meta.level} · about ${meta.minutes} minutes`);
  const model = (meta.model || []).length
    ? el('p', { class: 'model-links' }, 'The model behind it: ', ...meta.model.flatMap((s, k) => [k ? ', ' : '', el('a', { href: `model.html#${s}`, text: `§${s.replace(/^s/, '')}` })]), ' of the model description.')
    : null;
  const pre = meta.prerequisites ? el('p', { class: 'prerequisites' }, el('strong', { text: 'Before you start: ' }), meta.prerequisites) : null;
  const restart = el('button', { type: 'button', class: 'start-over', text: 'Start over' });
  restart.addEventListener('click', onStartOver);
  return el(
    'header',
    { class: 'lesson-head' },
    el('h1', { id: 'lesson-title', tabindex: '-1', text: meta.title }),
    facts,
    el('h2', { class: 'goals-title', text: 'Goals' }),
    goals,
    pre,
    model,
    el('p', { class: 'print-only name-line', text: 'Name: ______________________________   Date: ______________' }),
    el('div', { class: 'lesson-tools' }, restart, el('p', { class: 'hint', text: 'Your predictions and answers stay in this browser; Start over clears them.' })),
  );
}

/** The lesson's body as HTML nodes, its predict/setup/claim blocks as numbered placeholders. */
function bodyNodes(lesson) {
  let k = 0;
  const kinds = new Set(['predict', 'setup', 'claim']);
  const html = render(bodyOf(lesson.text), { code: (lang) => (kinds.has(lang) ? `<div class="lesson-block" data-block="${k++}"></div>` : null) });
  const body = el('div', { class: 'lesson-body' });
  body.innerHTML = html;
  if (k !== lesson.blocks.length) throw new Error(`${lesson.file}: the page found ${k} lesson blocks where the engine read ${lesson.blocks.length}`);
  return body;
}

/** Each placeholder replaced by its block's element; returns them by kind. */
function fillBlocks(body, lesson) {
  const parts = { predict: [], setup: [], claim: [], ask: [] };
  for (const ph of body.querySelectorAll('.lesson-block')) {
    const b = lesson.blocks[Number(ph.dataset.block)];
    let e;
    if (b.kind === 'predict') parts.predict.push((e = predictForm(b.json)));
    else if (b.kind === 'setup') parts.setup.push((e = setupButton(b.json)));
    else if (b.json.ask) parts.ask.push((e = askForm(b.json)));
    else parts.claim.push((e = claimStatement(b.json)));
    ph.replaceWith(e);
  }
  return parts;
}

/** The body split at its level-2 headings: the introduction and Predict shown, the rest in the
 *  reveal (hidden), the teacher notes in a <details>. Returns {reveal, setUp}. */
function arrange(body) {
  const groups = [{ slug: 'intro', nodes: [] }];
  for (const n of [...body.childNodes]) {
    if (n.nodeType === 1 && n.tagName === 'H2') groups.push({ slug: n.id, nodes: [n] });
    else groups[groups.length - 1].nodes.push(n);
  }
  const reveal = el('div', { class: 'reveal', id: 'reveal', hidden: true });
  let gated = false;
  let setUp = null;
  body.replaceChildren();
  for (const g of groups) {
    if (g.slug === 'set-up') gated = true;
    let box;
    if (g.slug === 'teacher-notes') box = el('details', { class: 'teacher-notes' }, el('summary', { text: 'Teacher notes: time, prerequisites, misconceptions, answers' }), ...g.nodes.slice(1));
    else box = el('section', { class: `part part-${g.slug}`, 'aria-labelledby': g.nodes[0] && g.nodes[0].id ? g.nodes[0].id : null }, ...g.nodes);
    if (g.slug === 'set-up') setUp = box;
    (gated ? reveal : body).append(box);
  }
  body.append(reveal);
  return { reveal, setUp };
}

export class LessonView {
  constructor(lesson, root, { checker, onStartOver }) {
    this.lesson = lesson;
    this.id = lesson.meta.id;
    this.checker = checker;
    this.work = loadWork(this.id);
    this.root = root;
    const body = bodyNodes(lesson);
    this.parts = fillBlocks(body, lesson);
    const { reveal, setUp } = arrange(body);
    this.reveal = reveal;
    const host = el('div', { class: 'simulator', hidden: true, role: 'region', 'aria-label': 'The live simulator' });
    (setUp || reveal).append(host);
    this.sim = new LessonSimulator(host);
    root.replaceChildren(header(lesson.meta, () => onStartOver(this)), body);
    this.wire();
    if (this.allCommitted()) this.open();
  }

  wire() {
    for (const form of this.parts.predict) this.wirePredict(form);
    for (const box of this.parts.setup) box.querySelector('button').addEventListener('click', () => this.runSetup(box));
    for (const form of this.parts.ask) this.wireAsk(form);
  }

  save() {
    saveWork(this.id, this.work);
  }

  allCommitted() {
    return this.parts.predict.every((f) => this.work.committed[f.prediction.id]);
  }

  wirePredict(form) {
    const p = form.prediction;
    if (p.id in this.work.predictions) setPredictionValue(form, this.work.predictions[p.id]);
    form.addEventListener('change', () => {
      this.work.predictions[p.id] = predictionValue(form);
      this.save();
    });
    form.addEventListener('submit', (ev) => {
      ev.preventDefault();
      this.commit(form);
    });
    if (this.work.committed[p.id]) this.showCommitted(form);
  }

  commit(form) {
    const p = form.prediction;
    const value = predictionValue(form);
    const note = form.querySelector('.note');
    if (value === '' || (!p.choices && !Number.isFinite(Number(value)))) {
      note.textContent = p.choices ? 'Choose one of the answers first.' : 'Type a number first.';
      form.querySelector('input').focus();
      return;
    }
    this.work.predictions[p.id] = value;
    this.work.committed[p.id] = true;
    this.save();
    this.showCommitted(form);
    if (this.allCommitted()) {
      this.open();
      const first = this.reveal.querySelector('h2');
      if (first) {
        first.tabIndex = -1;
        first.focus();
      }
    } else {
      const next = this.parts.predict.find((f) => !this.work.committed[f.prediction.id]);
      next.querySelector('input').focus();
    }
  }

  showCommitted(form) {
    const p = form.prediction;
    form.querySelector('fieldset').disabled = true;
    form.querySelector('.commit-bar').hidden = true;
    form.classList.add('committed');
    const unit = p.number && p.number.unit ? ` ${p.number.unit}` : '';
    form.querySelector('.note').textContent = `Committed: ${this.work.predictions[p.id]}${p.choices ? '' : unit}.`;
  }

  /** The reveal: shown, its claims checked, the predictions' answers and the saved answers shown. */
  open() {
    this.reveal.hidden = false;
    this.root.classList.add('revealed');
    for (const box of this.parts.claim) this.showClaim(box);
    for (const form of this.parts.predict) this.showAnswer(form);
    for (const form of this.parts.ask) this.checker.check(form.claim, this.id).catch(() => {});
    for (const form of this.parts.ask) if (this.work.answers[form.claim.id]?.asked) this.ask(form);
  }

  claimJson(id) {
    const b = this.lesson.blocks.find((x) => x.kind === 'claim' && x.json.id === id);
    return b ? b.json : null;
  }

  async showClaim(box) {
    const out = box.querySelector('.claim-value');
    out.textContent = '(checking against the model…)';
    try {
      const r = await this.checker.check(box.claim, this.id);
      const v = formatValue(r.value, r.unit || box.claim.unit);
      out.textContent = r.holds ? `checked: ${v}` : `the model gives ${v}, not ${r.expected}: this statement does not hold`;
      box.classList.add(r.holds ? 'holds' : 'fails');
    } catch (err) {
      if (err.message !== 'dropped') out.textContent = `(could not be checked: ${err.message})`;
    }
  }

  async showAnswer(form) {
    const claim = form.prediction.answer && this.claimJson(form.prediction.answer);
    if (!claim) return;
    const out = form.querySelector('.model-answer');
    out.hidden = false;
    out.textContent = 'The model’s answer: (checking…)';
    try {
      const r = await this.checker.check(claim, this.id);
      out.textContent = `The model’s answer: ${formatValue(r.value, r.unit || claim.unit)}. ${claim.text}`;
    } catch (err) {
      if (err.message !== 'dropped') out.textContent = `The model’s answer could not be checked: ${err.message}`;
    }
  }

  wireAsk(form) {
    const c = form.claim;
    const input = form.querySelector('input');
    const saved = this.work.answers[c.id];
    if (saved) input.value = saved.value;
    input.addEventListener('input', () => {
      this.work.answers[c.id] = { value: input.value, asked: false };
      this.save();
    });
    form.addEventListener('submit', (ev) => {
      ev.preventDefault();
      this.work.answers[c.id] = { value: input.value, asked: true };
      this.save();
      this.ask(form);
    });
  }

  async ask(form) {
    const out = form.querySelector('.feedback');
    const given = Number(form.querySelector('input').value);
    if (form.querySelector('input').value.trim() === '' || !Number.isFinite(given)) {
      out.textContent = 'Type a number first.';
      return;
    }
    out.textContent = 'Checking against the model…';
    try {
      const f = feedback(form.claim, given, await this.checker.check(form.claim, this.id));
      out.textContent = f.text;
      form.classList.toggle('right', f.right);
      form.classList.toggle('wrong', !f.right);
    } catch (err) {
      if (err.message !== 'dropped') out.textContent = `Your answer could not be checked: ${err.message}`;
    }
  }

  async runSetup(box) {
    const note = box.querySelector('.note');
    note.textContent = 'Setting up the simulator and running it…';
    this.sim.host.scrollIntoView({ block: 'nearest' });
    try {
      await this.sim.show(box.setup.state || {});
      note.textContent = `Done: the simulator below shows “${box.setup.label || box.setup.id}”.`;
    } catch (err) {
      note.textContent = `The simulator could not be set up: ${err && err.message ? err.message : err}`;
    }
  }

  /** The lesson's work forgotten; the page opens it again as new. */
  clear() {
    clearWork(this.id);
    this.destroy();
  }

  destroy() {
    this.checker.drop(this.id);
    this.sim.remove();
  }
}
