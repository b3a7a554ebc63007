// The lessons page (lessons.html): the index of the lessons, and one lesson with `?lesson=ID`.
// The engine is compiled here once: this thread reads the lesson files with its parser
// (`lessonParse`), and the lessons' worker (lesson-worker.js, through lesson-checker.js) gets the
// compiled module to check claims with `lessonCheckClaim`, so a claim's studies never block the
// page. window.wheelrailLessons = {ready, lessons(), open(id), check(id)} is the page's interface.
import init, * as wasm from './pkg/wheelrail.js';
import { loadLessons } from './lesson-source.js';
import { ClaimChecker } from './lesson-checker.js';
import { LessonView, LEVELS } from './lesson-view.js';
import { el } from './lesson-blocks.js';

const main = document.getElementById('lessons');
const status = document.getElementById('lessons-status');
const TITLE = 'Lessons — wheel–rail friction under uncertainty';

/** Compiles the engine; resolves to the WebAssembly.Module. */
async function compileEngine() {
  const url = new URL('./pkg/wheelrail_bg.wasm', import.meta.url);
  try {
    return await WebAssembly.compileStreaming(fetch(url));
  } catch {
    // a host that serves .wasm without application/wasm: compile from the bytes
    return WebAssembly.compile(await (await fetch(url)).arrayBuffer());
  }
}

const compiled = compileEngine();
const checker = new ClaimChecker(compiled);
let all = []; // every lesson of the index: {file, text, meta, blocks} or {file, error}
let view = null; // the lesson on show

async function load() {
  await init({ module_or_path: await compiled });
  if (typeof wasm.lessonParse !== 'function') throw new Error('this build of the engine has no lessonParse: rebuild it (make web-build)');
  all = await loadLessons((text) => wasm.lessonParse(text));
}

const find = (id) => all.find((l) => l.meta && l.meta.id === id);

function lessonCard(l) {
  if (l.error) return el('li', { class: 'lesson-card broken' }, el('p', { class: 'error', text: `This lesson could not be read: ${l.error}` }));
  const m = l.meta;
  return el(
    'li',
    { class: 'lesson-card' },
    el('h2', {}, el('a', { href: `?lesson=${encodeURIComponent(m.id)}`, text: m.title })),
    el('p', { class: 'facts', text: `${LEVELS[m.level] || m.level} · about ${m.minutes} minutes` }),
    el('ul', { class: 'goals' }, ...m.goals.map((g) => el('li', { text: g }))),
  );
}

function showIndex() {
  if (view) view.destroy();
  view = null;
  document.title = TITLE;
  main.replaceChildren(
    el('h1', { tabindex: '-1', text: 'Lessons' }),
    el('p', { class: 'tagline', text: 'Guided explorations with the live simulator. Each starts with a prediction; every statement a lesson makes about the model is checked against it, here in your browser.' }),
    el('ol', { class: 'lesson-list' }, ...all.map(lessonCard)),
  );
  document.body.dataset.view = 'index';
}

/** Shows lesson `id`; `push`: the address becomes ?lesson=ID (a new history entry). */
function showLesson(id, { push = false, focus = false } = {}) {
  const lesson = find(id);
  if (!lesson) throw new Error(`no lesson with the id "${id}" (the lessons: ${all.filter((l) => l.meta).map((l) => l.meta.id).join(', ')})`);
  if (view) view.destroy();
  view = new LessonView(lesson, main, { checker, onStartOver: startOver });
  document.title = `${lesson.meta.title} — ${TITLE}`;
  document.body.dataset.view = 'lesson';
  if (push) history.pushState({ lesson: id }, '', `?lesson=${encodeURIComponent(id)}`);
  if (focus) document.getElementById('lesson-title').focus();
}

function startOver(v) {
  v.clear();
  view = null;
  showLesson(v.id, { focus: true });
  status.textContent = 'Started over: your predictions and answers for this lesson are cleared.';
}

function route() {
  const id = new URLSearchParams(location.search).get('lesson');
  if (!id) return showIndex();
  try {
    showLesson(id);
  } catch (err) {
    showIndex();
    main.prepend(el('p', { class: 'error', role: 'alert', text: `That lesson cannot be opened: ${err.message}` }));
  }
}

/** Checks every claim of lesson `id` in the worker: [{id, text, kind, value, expected, unit, holds}]. */
async function check(id) {
  await ready;
  const lesson = find(id);
  if (!lesson) throw new Error(`no lesson with the id "${id}"`);
  const claims = lesson.blocks.filter((b) => b.kind === 'claim').map((b) => b.json);
  return Promise.all(claims.map((c) => checker.check(c, `check:${id}`)));
}

const ready = load().then(
  () => {
    route();
    status.textContent = '';
    document.body.dataset.lessons = 'ready';
  },
  (err) => {
    status.textContent = '';
    main.replaceChildren(el('h1', { text: 'The lessons cannot be shown' }), el('p', { class: 'error', role: 'alert', text: err.message }));
    document.body.dataset.lessons = 'failed';
    throw err;
  },
);
ready.catch(() => {});
window.addEventListener('popstate', () => ready.then(route));

window.wheelrailLessons = {
  ready,
  /** The lessons of the index, in order: [{id, title, goals, minutes, level, file}]. */
  lessons: () => all.filter((l) => l.meta).map(({ meta, file }) => ({ id: meta.id, title: meta.title, goals: [...meta.goals], minutes: meta.minutes, level: meta.level, file })),
  /** Opens lesson `id`; resolves once it is rendered. */
  open: (id) => ready.then(() => showLesson(id, { push: true })),
  check,
};
