// The model page: docs/MODEL.md (copied into the site by the build) rendered
// with marked, its TeX between $…$ / $$…$$ turned into MathML by temml (both
// shipped with the page in vendor/, so it works offline; temml's minified
// build is a classic script that model.html loads first), an anchor per
// section (model.html#s12 is section 12, as the code's comments cite
// `docs/MODEL.md §12`) and a table of contents.
import { Marked } from './vendor/marked.esm.js';

const box = document.getElementById('model');
const toc = document.getElementById('toc');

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

export function render(md) {
  const marked = new Marked({ gfm: true });
  marked.use({
    extensions: [blockMath, inlineMath],
    renderer: {
      heading({ tokens, depth, text }) {
        const id = anchor(text);
        const label = text.replace(/[`*]/g, '');
        return `<h${depth} id="${id}">${this.parser.parseInline(tokens)} <a class="anchor" href="#${id}" aria-label="Link to ${label.replace(/"/g, '&quot;')}">#</a></h${depth}>\n`;
      },
    },
  });
  return marked.parse(md);
}

/** Wide tables scroll inside their own box on a phone; the box is focusable so a keyboard can scroll it. */
function wrapTables() {
  box.querySelectorAll('table').forEach((t, k) => {
    const wrap = document.createElement('div');
    wrap.className = 'table';
    wrap.tabIndex = 0;
    wrap.setAttribute('role', 'region');
    const head = t.closest('div.table') ? null : t.previousElementSibling;
    wrap.setAttribute('aria-label', `Table ${k + 1}${head && /^H\d$/.test(head.tagName) ? `: ${head.textContent.replace(/\s*#$/, '')}` : ''}`);
    t.replaceWith(wrap);
    wrap.append(t);
  });
}

function contents() {
  const items = [...box.querySelectorAll('h2')].map((h) => {
    const text = h.textContent.replace(/\s*#$/, '');
    return `<li><a href="#${h.id}">${text}</a></li>`;
  });
  toc.innerHTML = `<h2 class="toc-title">Contents</h2><ol>${items.join('')}</ol>`;
}

async function show() {
  let res = null;
  try {
    res = await fetch('MODEL.md', { cache: 'no-cache' });
  } catch {
    res = null;
  }
  if (!res || !res.ok) {
    box.innerHTML =
      '<h1>The model description is missing from this copy of the site</h1>' +
      '<p>It is <code>docs/MODEL.md</code> in the repository; <code>make web-build</code> copies it into the site.</p>';
    document.body.dataset.model = 'missing';
    return;
  }
  box.innerHTML = render(await res.text());
  wrapTables();
  contents();
  const h1 = box.querySelector('h1');
  if (h1) document.title = `${h1.textContent.replace(/\s*#$/, '')} — wheel–rail friction under uncertainty`;
  document.body.dataset.model = 'shown';
  if (location.hash) document.getElementById(decodeURIComponent(location.hash.slice(1)))?.scrollIntoView();
}

show();
