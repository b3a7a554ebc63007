// `make single`: the site in dist/ as one HTML file that runs from file:// with no network
// (dist/wheelrail-offline.html), for a classroom without a server or a USB stick.
//
// Browsers refuse module scripts, module workers and fetch on file://. So every page of the
// site (each top-level *.html of dist/) goes into the file as HTML whose stylesheets are
// inlined (fonts as data: URLs) and whose modules are one classic script, bundled by esbuild
// (a real module linker: import order, live bindings and `export *` as the browser does them,
// which a hand-written concatenation would get wrong); each worker (*worker.js) is bundled the
// same way and started from a blob: URL; the site's other files (the wasm, MODEL.md, the
// lessons) are inlined as text, or gzipped and base64, and served to the page's fetch().
// scripts/single-shim.js, inlined after the data, picks the page from `?page=NAME`, writes it
// into the document and stands in for the server (fetch, Worker, links, iframes).
//
// The page's code is unchanged: its bundles differ only where the build rewrites them:
// `import.meta.url` becomes the file's URL in the site, and `location` and `history` become
// `wheelrailSingle.location` and `.history` (the shim's: the page's own query without
// `page=`). The wasm is the same file, so the numbers are the served page's.
//
//   node scripts/single.mjs [DIST] [OUT]   (defaults: dist, DIST/wheelrail-offline.html)
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const esbuild = createRequire(path.join(root, 'tests/e2e/package.json'))('esbuild');

export const SINGLE = 'wheelrail-offline.html';
// marks a shared asset's place in a page's HTML (scripts/single-shim.js writes the asset there)
const ASSET_MARK = '@@wheelrail-single@@';
const TEXT_TYPES = { md: 'text/markdown', json: 'application/json', txt: 'text/plain', csv: 'text/csv' };
const BINARY_TYPES = { wasm: 'application/wasm', woff2: 'font/woff2', png: 'image/png', svg: 'image/svg+xml' };

/** A script's text made safe inside an HTML <script> element (valid wherever these occur in JS:
 *  in strings, regular expressions and comments). */
const scriptSafe = (js) => js.replace(/<\/(script)/gi, '<\\/$1').replace(/<!--/g, '<\\!--');

function attrsOf(tag) {
  const out = {};
  for (const m of tag.matchAll(/\s([\w-]+)(?:="([^"]*)")?/g)) out[m[1]] = m[2] ?? '';
  return out;
}

function filesUnder(dir, base = dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = path.join(dir, e.name);
    return e.isDirectory() ? filesUnder(p, base) : [path.relative(base, p).split(path.sep).join('/')];
  });
}

/** esbuild: `import.meta.url` of each of the site's files as that file's URL in the site. */
function importMetaPlugin(dist) {
  return {
    name: 'wheelrail-import-meta',
    setup(build) {
      build.onLoad({ filter: /\.js$/ }, (args) => {
        const rel = path.relative(dist, args.path).split(path.sep).join('/');
        const text = fs.readFileSync(args.path, 'utf8');
        return { contents: text.replace(/\bimport\.meta\.url\b/g, `(wheelrailSingle.base + ${JSON.stringify(rel)})`), loader: 'js' };
      });
    },
  };
}

/** One classic script from the modules `entries` (site paths, run in this order). */
async function bundle(dist, entries, page) {
  const out = await esbuild.build({
    stdin: { contents: entries.map((e) => `import ${JSON.stringify(`./${e}`)};`).join('\n'), resolveDir: dist, sourcefile: `${page}-modules.js` },
    bundle: true,
    format: 'iife',
    target: 'es2022',
    write: false,
    charset: 'utf8',
    legalComments: 'inline',
    logLevel: 'warning',
    plugins: [importMetaPlugin(dist)],
    // the page reads its URL through the shim (not on a worker: workers read neither)
    define: page.endsWith('-worker.js') || page === 'worker.js' ? {} : { location: 'wheelrailSingle.location', history: 'wheelrailSingle.history' },
  });
  return `"use strict";\n${out.outputFiles[0].text}`;
}

/** A stylesheet inlined, its url(file) references as data: URLs. */
function inlineCss(dist, rel) {
  const dir = path.posix.dirname(rel);
  const URL_REF = /url\(\s*(?:"([^"]*)"|'([^']*)'|([^)'"\s]+))\s*\)/g;
  return fs.readFileSync(path.join(dist, rel), 'utf8').replace(URL_REF, (all, dq, sq, bare) => {
    const ref = dq ?? sq ?? bare;
    if (/^(data|https?|blob):/i.test(ref) || ref.startsWith('#')) return all;
    const file = path.join(dist, dir, ref);
    const ext = path.extname(ref).slice(1).toLowerCase();
    if (!fs.existsSync(file)) throw new Error(`single: ${rel} refers to ${ref}, which dist/ lacks`);
    return `url("data:${BINARY_TYPES[ext] || 'application/octet-stream'};base64,${fs.readFileSync(file).toString('base64')}")`;
  });
}

/** A page's HTML for the single file: stylesheets and classic scripts inlined, its modules one
 *  bundle at the end of the body (modules run after the parse, as deferred scripts do). A
 *  stylesheet's or a classic script's text is kept once in `assets` (the pages share style.css,
 *  temml and its font), the page holding a mark the shim replaces with it. */
async function pageHtml(dist, page, assets) {
  const shared = (rel, text) => {
    assets[rel] ??= text();
    return `${ASSET_MARK}${rel}${ASSET_MARK}`;
  };
  let html = fs.readFileSync(path.join(dist, page), 'utf8');
  const modules = [];
  const deferred = [];
  const moduleAttrs = {};
  html = html.replace(/<link\b[^>]*>\n?/g, (tag) => {
    const a = attrsOf(tag);
    if (a.rel === 'modulepreload' || a.rel === 'preload') return '';
    if (a.rel !== 'stylesheet') return tag;
    return `<style${a.media ? ` media="${a.media}"` : ''}>\n${shared(a.href, () => inlineCss(dist, a.href))}</style>\n`;
  });
  html = html.replace(/<script\b([^>]*)\bsrc="([^"]+)"([^>]*)><\/script>\n?/g, (tag, pre, src) => {
    const a = attrsOf(tag);
    if (a.type === 'module') {
      modules.push(src);
      for (const [k, v] of Object.entries(a)) if (k.startsWith('data-')) moduleAttrs[k] = v;
      return '';
    }
    const inline = `<script>\n${shared(src, () => scriptSafe(fs.readFileSync(path.join(dist, src), 'utf8')))}\n</script>\n`;
    if (!('defer' in a)) return inline;
    deferred.push(inline);
    return '';
  });
  // an iframe of a page of the site is pointed into this file by the shim, before it loads
  html = html.replace(/(<iframe\b[^>]*?\s)src=/g, '$1data-single-src=');
  if (modules.length === 0 && deferred.length === 0) return html;
  const attrs = Object.entries(moduleAttrs).map(([k, v]) => ` ${k}${v ? `="${v}"` : ''}`).join('');
  const code = modules.length ? `<script${attrs}>\n${scriptSafe(await bundle(dist, modules, page))}\n</script>\n` : '';
  const at = html.lastIndexOf('</body>');
  if (at < 0) throw new Error(`single: ${page} has no </body>`);
  return html.slice(0, at) + deferred.join('') + code + html.slice(at);
}

/** The site's files a page may fetch (all but its pages, scripts and styles), inlined. */
function siteFiles(dist) {
  const files = {};
  for (const rel of filesUnder(dist)) {
    const ext = path.extname(rel).slice(1).toLowerCase();
    if (['html', 'js', 'mjs', 'css', 'map', 'woff2'].includes(ext)) continue;
    const buf = fs.readFileSync(path.join(dist, rel));
    // a binary file gzipped before base64: base64 of gzip is far smaller than base64 of the bytes,
    // which gzip compresses poorly (the shim gunzips it as it reads; README "Offline" has the sizes)
    files[rel] = TEXT_TYPES[ext] ? { type: TEXT_TYPES[ext], text: buf.toString('utf8') } : { type: BINARY_TYPES[ext] || 'application/octet-stream', gzip: true, base64: zlib.gzipSync(buf, { level: 9 }).toString('base64') };
  }
  return files;
}

export async function buildSingle(dist, out = path.join(dist, SINGLE)) {
  if (!fs.existsSync(path.join(dist, 'index.html'))) throw new Error(`single: ${dist}/index.html is missing: run make dist first`);
  const top = fs.readdirSync(dist).filter((f) => fs.statSync(path.join(dist, f)).isFile());
  const pageNames = top.filter((f) => f.endsWith('.html') && f !== SINGLE).sort((a, b) => (a === 'index.html' ? -1 : b === 'index.html' ? 1 : a.localeCompare(b)));
  const pages = {};
  const assets = {};
  for (const p of pageNames) pages[p] = await pageHtml(dist, p, assets);
  const workers = {};
  for (const w of top.filter((f) => /(^|-)worker\.js$/.test(f))) workers[w] = (await bundle(dist, [w], w)).replace(/^"use strict";\n/, '');
  const shim = fs.readFileSync(path.join(root, 'scripts/single-shim.js'), 'utf8');
  const data = { pages, assets, assetMark: ASSET_MARK, workers, files: siteFiles(dist), shim };
  // JSON in a data block: `<` escaped, so nothing in it ends the element
  const json = JSON.stringify(data).replace(/</g, '\\u003c');
  const html =
    '<!doctype html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n' +
    `<script id="wheelrail-single-data" type="application/json">${json}</script>\n` +
    `<script>\n${scriptSafe(shim)}</script>\n` +
    '<noscript><p>This offline copy of the wheel–rail simulator needs JavaScript: enable it, or open the page in another browser.</p></noscript>\n';
  fs.writeFileSync(out, html);
  return { out, bytes: Buffer.byteLength(html), pages: pageNames, workers: Object.keys(workers), files: Object.keys(data.files) };
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const dist = path.resolve(process.argv[2] || 'dist');
  const r = await buildSingle(dist, process.argv[3] ? path.resolve(process.argv[3]) : undefined);
  console.log(`single: ${path.relative(process.cwd(), r.out)} ${r.bytes} bytes: pages ${r.pages.join(' ')}; workers ${r.workers.join(' ')}; files ${r.files.join(' ')}`);
}
