// The project's Markdown renderer, shared by the model page (model.js renders docs/MODEL.md) and
// the lessons (lessons.js renders lessons/*.md): marked with GitHub's flavour, TeX between $…$ /
// $$…$$ turned into MathML by temml (both vendored in vendor/, so the pages work offline; temml's
// minified build is a classic script that the page loads first, window.temml), and an anchor per
// heading (model.html#s12 is section 12, as the code's comments cite `docs/MODEL.md §12`).
import { Marked } from './vendor/marked.esm.js';

const math = (tex, displayMode) => window.temml.renderToString(tex, { displayMode, throwOnError: false });

/** $$…$$ on lines of their own: display math. */
const blockMath = {
  name: 'blockMath',
  level: 'block',
  start: (src) => src.match(/^\$\$/m)?.index,
  tokenizer(src) {
    const m = /^\$\$([\s\S]+?)\$\$[ \t]*(?:\n|$)/.exec(src);
    if (m) return { type: 'blockMath', raw: m[0], text: m[1].trim() };
    return undefined;
  },
  renderer: (token) => `<div class="math">${math(token.text, true)}</div>\n`,
};

/** $…$ within a line: inline math. */
const inlineMath = {
  name: 'inlineMath',
  level: 'inline',
  start: (src) => {
    const i = src.indexOf('$');
    return i < 0 ? undefined : i;
  },
  tokenizer(src) {
    const m = /^\$([^$\n]+?)\$/.exec(src);
    if (m) return { type: 'inlineMath', raw: m[0], text: m[1] };
    return undefined;
  },
  renderer: (token) => math(token.text, false),
};

/** The anchor of a heading: "12. Polynomial chaos…" -> "s12", else a slug. */
export function anchor(text) {
  const m = text.match(/^(\d+(?:\.\d+)*)\.?\s/);
  return m ? `s${m[1]}` : text.toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '');
}

/** `md` as HTML. `code(lang, text)`, if given, may render a fenced block itself (a string of
 *  HTML), or return null to leave it to marked (the lessons turn their predict/setup/claim blocks
 *  into placeholders this way). */
export function render(md, { code = null } = {}) {
  const marked = new Marked({ gfm: true });
  const renderer = {
    heading({ tokens, depth, text }) {
      const id = anchor(text);
      const label = text.replace(/[`*]/g, '');
      return `<h${depth} id="${id}">${this.parser.parseInline(tokens)} <a class="anchor" href="#${id}" aria-label="Link to ${label.replace(/"/g, '&quot;')}">#</a></h${depth}>\n`;
    },
  };
  if (code) {
    renderer.code = (token) => {
      const html = code((token.lang || '').trim(), token.text);
      return html === null || html === undefined ? false : html;
    };
  }
  marked.use({ extensions: [blockMath, inlineMath], renderer });
  return marked.parse(md);
}
