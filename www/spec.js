// Shows SPEC.md (copied into the site by `make web-build` from ../shared/SPEC.md
// beside the repository) as HTML, with an anchor per section: spec.html#s12 is
// section 12. Headings, paragraphs, lists, tables, code blocks and the inline
// marks SPEC.md uses (`code`, **bold**, *italic*) — nothing more. If the site has
// no SPEC.md, says where the specification lives instead.
const box = document.getElementById('spec');

const esc = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;');
function inline(s) {
  return esc(s)
    .split(/(`[^`]*`)/)
    .map((part) =>
      part.startsWith('`') && part.endsWith('`') && part.length > 1
        ? `<code>${part.slice(1, -1)}</code>`
        : part.replace(/\*\*([^*]+)\*\*/g, '<strong>$1</strong>').replace(/(^|[\s(])\*([^*\s][^*]*)\*/g, '$1<em>$2</em>'),
    )
    .join('');
}

/** The anchor of a heading: "12. Polynomial chaos…" -> "s12", "12.3 …" -> "s12.3", else a slug. */
function anchor(text) {
  const m = text.match(/^(\d+(?:\.\d+)*)\.?\s/);
  return m ? `s${m[1]}` : text.toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-|-$/g, '');
}

export function render(md) {
  const lines = md.replace(/\r\n?/g, '\n').split('\n');
  const out = [];
  let para = [];
  const flush = () => {
    if (para.length) out.push(`<p>${inline(para.join(' '))}</p>`);
    para = [];
  };
  for (let i = 0; i < lines.length; i++) {
    const line = lines[i];
    if (/^```/.test(line)) {
      flush();
      const code = [];
      while (++i < lines.length && !/^```/.test(lines[i])) code.push(lines[i]);
      out.push(`<pre><code>${esc(code.join('\n'))}</code></pre>`);
    } else if (/^#{1,4}\s/.test(line)) {
      flush();
      const level = line.match(/^#+/)[0].length;
      const text = line.replace(/^#+\s*/, '');
      const id = anchor(text);
      out.push(`<h${level} id="${id}">${inline(text)} <a class="anchor" href="#${id}" aria-label="link to this section">#</a></h${level}>`);
    } else if (/^\|/.test(line)) {
      flush();
      const rows = [];
      for (; i < lines.length && /^\|/.test(lines[i]); i++) rows.push(lines[i]);
      i--;
      const cells = (r) => r.replace(/^\||\|$/g, '').split('|').map((c) => c.trim());
      const body = rows.filter((r) => !/^\|[\s:|-]+\|?$/.test(r));
      const [head, ...rest] = body;
      out.push(
        `<div class="table"><table><thead><tr>${cells(head).map((c) => `<th>${inline(c)}</th>`).join('')}</tr></thead><tbody>` +
          rest.map((r) => `<tr>${cells(r).map((c) => `<td>${inline(c)}</td>`).join('')}</tr>`).join('') +
          '</tbody></table></div>',
      );
    } else if (/^\s*[-*]\s/.test(line)) {
      flush();
      const items = [];
      for (; i < lines.length && /^\s*([-*]\s|\s{2,}\S)/.test(lines[i]); i++) {
        if (/^\s*[-*]\s/.test(lines[i])) items.push(lines[i].replace(/^\s*[-*]\s/, ''));
        else items[items.length - 1] += ' ' + lines[i].trim();
      }
      i--;
      out.push(`<ul>${items.map((x) => `<li>${inline(x)}</li>`).join('')}</ul>`);
    } else if (line.trim() === '') {
      flush();
    } else {
      para.push(line.trim());
    }
  }
  flush();
  return out.join('\n');
}

async function show() {
  let res;
  try {
    res = await fetch('SPEC.md', { cache: 'no-cache' });
  } catch {
    res = null;
  }
  if (!res || !res.ok) {
    box.innerHTML =
      '<h1>The specification is not part of this site</h1>' +
      '<p>The model specification is <code>SPEC.md</code> in the project\'s shared folder, <code>../shared/SPEC.md</code> ' +
      'beside the repository. <code>make web-build</code> copies it into the site (<code>www/SPEC.md</code>) when it is there; ' +
      'this copy of the site was built without it.</p>' +
      '<p>Section 15 of it is the contract of this page: <code>window.wheelrail</code> (<code>ready</code>, <code>run(config)</code>, ' +
      '<code>getState</code>, <code>setState</code>) and the chart canvases <code>#pdf-heatmap</code>, <code>#fft-plot</code>, ' +
      '<code>#time-series</code>, <code>#sobol-plot</code>.</p>';
    document.body.dataset.spec = 'missing';
    return;
  }
  box.innerHTML = render(await res.text());
  const h1 = box.querySelector('h1');
  if (h1) document.title = h1.textContent.replace(/\s*#$/, '');
  document.body.dataset.spec = 'shown';
  if (location.hash) document.getElementById(decodeURIComponent(location.hash.slice(1)))?.scrollIntoView();
}

show();
