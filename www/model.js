// The model page: docs/MODEL.md (copied into the site by the build) rendered
// by the shared renderer (markdown.js: marked, temml's MathML, an anchor per
// section: model.html#s12 is section 12, as the code's comments cite
// `docs/MODEL.md §12`), with a table of contents.
import { render } from './markdown.js';

const box = document.getElementById('model');
const toc = document.getElementById('toc');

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
