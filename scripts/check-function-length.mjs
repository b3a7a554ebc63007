// The length of every function in the page's scripts (www/*.js): from the line of its `function`
// keyword, method name or arrow parameters to the line of its closing brace, nested functions
// counted in their parent too. `node scripts/check-function-length.mjs [MAX]` lists the functions
// over MAX lines (80 by default) and exits 1 if there is one. A small lexer (strings, templates,
// comments, regular expressions skipped) is enough for the page's plain ES modules, which need no
// parser dependency.
import { readdirSync, readFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

export const MAX_LINES = 80;
const NOT_CALLS = new Set(['if', 'for', 'while', 'switch', 'catch', 'with', 'return', 'typeof', 'await', 'in', 'of']);
const REGEX_AFTER = new Set(['return', 'typeof', 'case', 'do', 'else', 'in', 'of', 'new', 'delete', 'void', 'throw', 'yield', 'await']);

/** The source's tokens that matter here: punctuation, names and `=>`, each with its line. */
function tokens(src) {
  const out = [];
  let line = 1;
  let i = 0;
  const templates = []; // brace depth at each open template's `${`
  let depth = 0;
  const push = (t) => out.push({ t, line });
  const regexAllowed = () => {
    const prev = out[out.length - 1];
    if (!prev) return true;
    if (/^[A-Za-z_$][\w$]*$/.test(prev.t)) return REGEX_AFTER.has(prev.t);
    return !/^[)\]}]$/.test(prev.t) && prev.t !== 'num' && prev.t !== 'str';
  };
  const skipString = (q) => {
    for (i++; i < src.length && src[i] !== q; i++) {
      if (src[i] === '\\') i++;
      else if (src[i] === '\n') line++;
    }
    i++;
  };
  // a template's text from i (just after ` or }) to its end or its next `${`
  const skipTemplate = () => {
    for (; i < src.length; i++) {
      if (src[i] === '\\') i++;
      else if (src[i] === '\n') line++;
      else if (src[i] === '`') return (i++, false);
      else if (src[i] === '$' && src[i + 1] === '{') return ((i += 2), true);
    }
    return false;
  };
  while (i < src.length) {
    const c = src[i];
    if (c === '\n') (line++, i++);
    else if (/\s/.test(c)) i++;
    else if (c === '/' && src[i + 1] === '/') while (i < src.length && src[i] !== '\n') i++;
    else if (c === '/' && src[i + 1] === '*') {
      const end = src.indexOf('*/', i + 2);
      const stop = end < 0 ? src.length : end + 2;
      for (; i < stop; i++) if (src[i] === '\n') line++;
    } else if (c === '"' || c === "'") (skipString(c), push('str'));
    else if (c === '`') {
      i++;
      if (skipTemplate()) (templates.push(depth), push('('));
      else push('str');
    } else if (c === '/' && regexAllowed()) {
      let cls = false;
      for (i++; i < src.length && (cls || src[i] !== '/'); i++) {
        if (src[i] === '\\') i++;
        else if (src[i] === '[') cls = true;
        else if (src[i] === ']') cls = false;
      }
      for (i++; /[a-z]/.test(src[i] || ''); i++);
      push('str');
    } else if (/[A-Za-z_$]/.test(c)) {
      const m = /^[\w$]+/.exec(src.slice(i, i + 200));
      push(m[0]);
      i += m[0].length;
    } else if (/[0-9]/.test(c)) {
      const m = /^[\w.]+/.exec(src.slice(i, i + 100));
      push('num');
      i += m[0].length;
    } else if (c === '=' && src[i + 1] === '>') (push('=>'), (i += 2));
    else if (c === '}' && templates.length && templates[templates.length - 1] === depth) {
      templates.pop();
      i++;
      if (skipTemplate()) templates.push(depth);
      else push(')');
    } else {
      if (c === '{') depth++;
      if (c === '}') depth--;
      push(c);
      i++;
    }
  }
  return out;
}

/** Every function of `src`: [{name, start, end, lines}], in source order of their closing braces. */
export function functionLengths(src) {
  const toks = tokens(src);
  const found = [];
  const parens = []; // indices of the open `(`
  const match = new Map(); // index of `)` -> index of its `(`
  const braces = []; // {fn: {name, start} | null}
  toks.forEach((tok, k) => {
    if (tok.t === '(') parens.push(k);
    else if (tok.t === ')') match.set(k, parens.pop());
    else if (tok.t === '{') braces.push({ fn: functionAt(toks, k, match) });
    else if (tok.t === '}') {
      const b = braces.pop();
      if (b && b.fn) found.push({ ...b.fn, end: tok.line, lines: tok.line - b.fn.start + 1 });
    }
  });
  return found;
}

/** The function whose body the `{` at k opens ({name, start}), or null for a block or an object. */
function functionAt(toks, k, match) {
  const prev = toks[k - 1];
  if (!prev) return null;
  if (prev.t === '=>') {
    const params = toks[k - 2];
    const open = params && params.t === ')' ? match.get(k - 2) : k - 2;
    return { name: nameBefore(toks, open) || '(arrow)', start: toks[Math.max(open, 0)].line };
  }
  if (prev.t !== ')') return null;
  const open = match.get(k - 1);
  if (open === undefined || open === 0) return null;
  const before = toks[open - 1].t;
  if (before === 'function') return { name: '(anonymous)', start: toks[open - 1].line };
  if (!/^[A-Za-z_$][\w$]*$/.test(before) || NOT_CALLS.has(before)) return null;
  // `function name(`, or a method `name(` (with `async`, `get`, `set` or `static` before it)
  const kw = toks[open - 2];
  const start = kw && kw.t === 'function' ? kw.line : toks[open - 1].line;
  return { name: before, start };
}

/** The name an arrow function is bound to (`const name = (…) =>`, `name: (…) =>`), if any. */
function nameBefore(toks, open) {
  let j = open - 1;
  if (toks[j] && toks[j].t === 'async') j--;
  if (toks[j] && (toks[j].t === '=' || toks[j].t === ':') && toks[j - 1]) return toks[j - 1].t;
  return null;
}

/** The functions over `max` lines in every .js file directly in `dir`: [{file, name, start, lines}]. */
export function longFunctions(dir, max = MAX_LINES) {
  const long = [];
  for (const file of readdirSync(dir).filter((f) => f.endsWith('.js')).sort()) {
    for (const f of functionLengths(readFileSync(join(dir, file), 'utf8'))) if (f.lines > max) long.push({ file, ...f });
  }
  return long;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const max = Number(process.argv[2] || MAX_LINES);
  const www = join(dirname(fileURLToPath(import.meta.url)), '..', 'www');
  const long = longFunctions(www, max).sort((a, b) => b.lines - a.lines);
  for (const f of long) console.log(`www/${f.file}:${f.start} ${f.name}: ${f.lines} lines (max ${max})`);
  if (long.length) process.exit(1);
  console.log(`every function in www/*.js is at most ${max} lines`);
}
