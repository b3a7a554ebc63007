// The lessons as files: lessons/index.json names them in order (the build writes it from
// lessons/*.md), each a Markdown file with front matter, read by the engine's own parser
// (`lessonParse`, the same code as `wheelrail lesson check`), so the page and the CLI read a
// lesson the same way.

/** A lesson block's JSON object: the engine gives it parsed or as its text. */
function blockJson(b) {
  const j = b.json;
  return typeof j === 'string' ? JSON.parse(j) : j instanceof Map ? Object.fromEntries(j) : j;
}

/** `lessonParse`'s answer as plain objects: {meta, blocks: [{kind, line, json}]}. */
function plain(parsed) {
  const p = parsed instanceof Map ? Object.fromEntries(parsed) : parsed;
  const meta = p.meta instanceof Map ? Object.fromEntries(p.meta) : p.meta;
  const blocks = [...p.blocks].map((b) => {
    const o = b instanceof Map ? Object.fromEntries(b) : b;
    return { kind: o.kind, line: o.line, json: blockJson(o) };
  });
  return { meta: { prerequisites: null, model: [], ...meta }, blocks };
}

/** The lesson's Markdown body: the file without its front matter. */
export function bodyOf(text) {
  return text.replace(/^\uFEFF?---\r?\n[\s\S]*?\r?\n---[ \t]*(?:\r?\n|$)/, '');
}

/** Reads every lesson of lessons/index.json with `parse` (the engine's lessonParse). Resolves to
 *  [{file, text, meta, blocks} or {file, error}] in the index's order. */
export async function loadLessons(parse, base = 'lessons/') {
  const res = await fetch(`${base}index.json`, { cache: 'no-cache' });
  if (!res.ok) throw new Error(`${base}index.json: ${res.status} ${res.statusText} (make web-build writes it from lessons/*.md)`);
  const files = await res.json();
  return Promise.all(files.map((file) => loadLesson(parse, base, file)));
}

async function loadLesson(parse, base, file) {
  try {
    const res = await fetch(base + file, { cache: 'no-cache' });
    if (!res.ok) throw new Error(`${res.status} ${res.statusText}`);
    const text = await res.text();
    return { file, text, ...plain(parse(text)) };
  } catch (err) {
    return { file, error: `${file}: ${err && err.message ? err.message : err}` };
  }
}
