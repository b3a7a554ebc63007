// The offline single file's runtime (scripts/single.mjs inlines it, as a classic script, right
// after the file's data). Browsers refuse module scripts, module workers and fetch on file://, so
// the single file carries every page of the site as HTML whose scripts are classic bundles
// (esbuild), and this script stands in for what a server gives:
//   - the page: `?page=NAME` picks a page of the site (none: the simulator); its HTML, with the
//     styles and classic scripts it shares with other pages put back at their marks, is written
//     into this document as it is parsed (document.write), so its inline scripts run in order;
//   - fetch() of a site file (docs, lessons, the wasm) answers from the inlined text or bytes;
//   - new Worker('worker.js', …) starts the inlined worker bundle from a blob: URL;
//   - the page's code reads `location` and `history` through `wheelrailSingle.location` and
//     `.history` (the bundles are built so): the page's own query, without `page=`; in an
//     embedded page (an iframe, whose document is a srcdoc) a virtual one;
//   - links and iframes to another page of the site (model.html#s12, ./, index.html?…) go to the
//     same page in this file.
// Run in the file's window, and again in each iframe of a page of the site, which borrows the
// data of the window above it.
(() => {
  'use strict';
  const own = document.getElementById('wheelrail-single-data');
  const up = own ? null : window.parent.wheelrailSingle;
  const data = own ? JSON.parse(own.textContent) : up.data;
  if (own) own.remove(); // a few MB of text the page's DOM need not keep
  // the single file itself (no query, no hash) and its folder, the base of the site's files
  const FILE = own ? location.href.replace(/[?#].*$/, '') : up.file;
  const BASE = FILE.replace(/[^/]*$/, '');
  const INDEX = 'index.html';
  const nameOf = (page) => page.replace(/\.html$/, '');

  /** A query's parameters but page=, as written (the page's links keep their own spelling). */
  const withoutPage = (search) => (search || '').replace(/^\?/, '').split('&').filter((p) => p && !/^page(=|$)/.test(p)).join('&');

  /** A URL in this file for a page of the site: {page, search (the page's own query), hash}. */
  function singleHref({ page, search, hash }) {
    const rest = withoutPage(search);
    const query = page === INDEX ? rest : `page=${nameOf(page)}${rest ? `&${rest}` : ''}`;
    return `${FILE}${query ? `?${query}` : ''}${hash || ''}`;
  }

  /** What a URL means in this file: {page, search, hash} for a page of the site or a URL of this
   *  file (`from`: the page a URL of this file without page= stays on), else null. */
  function routeOf(u, from) {
    const url = new URL(u, currentHref());
    if (url.href.replace(/[?#].*$/, '') === FILE) {
      const named = new URLSearchParams(url.search).get('page');
      const page = named ? `${named}.html` : from;
      const rest = withoutPage(url.search);
      return data.pages[page] === undefined ? null : { page, search: rest ? `?${rest}` : '', hash: url.hash };
    }
    if (!url.href.startsWith(BASE)) return null;
    const rel = url.href.slice(BASE.length).replace(/[?#].*$/, '') || INDEX;
    return data.pages[rel] === undefined ? null : { page: rel, search: url.search, hash: url.hash };
  }

  // the page shown here: the top window's from its query, an iframe's as its parent said
  const route = own ? routeOf(location.href, INDEX) || { page: INDEX, search: '', hash: '' } : window.wheelrailSingleRoute;
  function currentHref() {
    return own ? location.href : singleHref(route);
  }

  /** A site file (path relative to the site's root) inlined in this file: a Response, or null.
   *  A binary one is gzipped base64: the bytes are gunzipped as the page reads them (a wasm
   *  compiles from the stream). */
  const bytes = new Map();
  function siteFile(rel) {
    const f = data.files[rel];
    if (!f) return null;
    const headers = { 'content-type': f.type };
    if (f.base64 === undefined) return new Response(f.text, { status: 200, headers });
    if (!bytes.has(rel)) bytes.set(rel, Uint8Array.from(atob(f.base64), (c) => c.charCodeAt(0)));
    const body = f.gzip ? new Blob([bytes.get(rel)]).stream().pipeThrough(new DecompressionStream('gzip')) : bytes.get(rel);
    return new Response(body, { status: 200, headers });
  }
  const relOf = (u) => {
    const href = new URL(u, currentHref()).href.replace(/[?#].*$/, '');
    return href.startsWith(BASE) ? href.slice(BASE.length) : null;
  };
  const blobs = new Map();
  function blobOf(key, make, type) {
    if (!blobs.has(key)) blobs.set(key, URL.createObjectURL(new Blob([make()], { type })));
    return blobs.get(key);
  }

  // fetch: the site's files from the inlined ones; anything else as the browser would
  const nativeFetch = window.fetch.bind(window);
  window.fetch = (input, init) => {
    const rel = relOf(input instanceof Request ? input.url : String(input));
    const res = rel === null ? null : siteFile(rel);
    return res ? Promise.resolve(res) : nativeFetch(input, init);
  };

  // workers: the inlined bundles (classic scripts) from blob: URLs
  const NativeWorker = window.Worker;
  window.Worker = class Worker extends NativeWorker {
    constructor(url, options = {}) {
      const rel = relOf(String(url));
      const code = rel === null ? undefined : data.workers[rel];
      if (code === undefined) super(url, options);
      else {
        const prelude = `"use strict";\nvar wheelrailSingle = { base: ${JSON.stringify(BASE)} };\n`;
        super(blobOf(`worker:${rel}`, () => prelude + code, 'text/javascript'), { ...options, type: 'classic' });
      }
    }
  };

  /** Goes to a route: the same page (a new hash, or history) in place, another by loading it. */
  function go(r, replace) {
    if (!own) {
      const samePage = r.page === route.page && r.search === route.search;
      Object.assign(route, r);
      if (samePage) return r.hash && document.getElementById(decodeURIComponent(r.hash.slice(1)))?.scrollIntoView();
      return void (window.frameElement.srcdoc = srcdocOf(route));
    }
    const href = singleHref(r);
    if (replace) location.replace(href);
    else location.assign(href);
  }

  // the page's `location`: this file's, less page=; an iframe's, its route
  const locationOf = () => new URL(currentHref());
  const pageLocation = {};
  for (const key of ['href', 'origin', 'protocol', 'host', 'hostname', 'port', 'pathname', 'search', 'hash']) {
    Object.defineProperty(pageLocation, key, {
      enumerable: true,
      get() {
        // the top window's from its address (history and the back button change it)
        if (key === 'search') return own ? routeOf(location.href, route.page).search : route.search;
        if (key === 'hash') return own ? location.hash : route.hash;
        return locationOf()[key];
      },
      set(value) {
        const u = locationOf();
        if (key === 'href') return navigateTo(false)(value);
        u[key] = value;
        const r = routeOf(u.href, route.page);
        if (key === 'hash' && own) location.hash = value;
        else if (r) go(r, false);
      },
    });
  }
  const navigateTo = (replace) => (value) => {
    const r = routeOf(String(value), route.page);
    if (r) go(r, replace);
    else if (own) (replace ? location.replace(value) : location.assign(value));
  };
  pageLocation.assign = navigateTo(false);
  pageLocation.replace = navigateTo(true);
  pageLocation.reload = () => (own ? location.reload() : void (window.frameElement.srcdoc = srcdocOf(route)));
  pageLocation.toString = () => currentHref();

  // the page's `history`: URLs of the page's own (no page=) mapped to this file's
  let frameState = null;
  const rewrite = (method) => (state, title, url) => {
    if (url === undefined || url === null) return own ? history[method](state, title) : void (frameState = state);
    const r = routeOf(String(url), route.page);
    if (!own) {
      frameState = state;
      if (r) Object.assign(route, r);
      return undefined;
    }
    if (r) {
      Object.assign(route, r);
      return history[method](state, title, singleHref(r));
    }
    return history[method](state, title, url);
  };
  const pageHistory = {
    replaceState: rewrite('replaceState'),
    pushState: rewrite('pushState'),
    back: () => own && history.back(),
    forward: () => own && history.forward(),
    go: (n) => own && history.go(n),
    get state() {
      return own ? history.state : frameState;
    },
    get length() {
      return own ? history.length : 1;
    },
  };

  /** An iframe's document for a page of the site: this script again, told its route. */
  function srcdocOf(r) {
    const safe = (s) => s.replace(/<\/(script)/gi, '<\\/$1').replace(/<!--/g, '<\\!--');
    return `<!doctype html><html><head><meta charset="utf-8"><script>window.wheelrailSingleRoute = ${safe(JSON.stringify(r))};</script><script>${safe(data.shim)}</script>`;
  }

  // links to a page of the site (or one of its files) point into this file
  function pointLink(a) {
    const href = a.getAttribute('href');
    if (!href || href.startsWith('#') || href.startsWith(FILE) || /^(blob|data|javascript|mailto):/i.test(href)) return;
    const r = routeOf(href, route.page);
    const rel = r ? null : relOf(href);
    if (r) a.setAttribute('href', singleHref(r));
    else if (rel !== null && data.files[rel] && !data.files[rel].base64) {
      // as plain text, which a browser shows (it would download text/markdown)
      a.setAttribute('href', blobOf(`file:${rel}`, () => data.files[rel].text, 'text/plain; charset=utf-8'));
    }
  }
  // iframes of a page of the site: its page, as an iframe of this file's window
  const nativeSrc = Object.getOwnPropertyDescriptor(HTMLIFrameElement.prototype, 'src');
  function pointFrame(frame, value) {
    const r = routeOf(String(value), INDEX);
    if (!r) return false;
    frame.dataset.singleRoute = singleHref(r);
    frame.srcdoc = srcdocOf(r);
    return true;
  }
  Object.defineProperty(HTMLIFrameElement.prototype, 'src', {
    configurable: true,
    enumerable: true,
    get() {
      return this.dataset.singleRoute || nativeSrc.get.call(this);
    },
    set(value) {
      if (!pointFrame(this, value)) nativeSrc.set.call(this, value);
    },
  });
  function point(node) {
    if (node.nodeType !== 1) return;
    for (const a of [node, ...node.querySelectorAll('a[href]')]) if (a.matches('a[href]')) pointLink(a);
    // the pages' static iframes come as data-single-src (scripts/single.mjs), so none loads its src
    for (const f of [node, ...node.querySelectorAll('iframe[data-single-src]')]) {
      if (f.matches('iframe[data-single-src]')) {
        const src = f.getAttribute('data-single-src');
        f.removeAttribute('data-single-src');
        pointFrame(f, src);
      }
    }
  }
  new MutationObserver((records) => {
    for (const m of records) {
      if (m.type === 'attributes') point(m.target);
      else m.addedNodes.forEach(point);
    }
  }).observe(document, { subtree: true, childList: true, attributes: true, attributeFilter: ['href', 'data-single-src'] });

  window.wheelrailSingle = {
    data,
    file: FILE,
    base: BASE,
    page: route.page,
    pages: Object.keys(data.pages),
    location: pageLocation,
    history: pageHistory,
  };
  // the page, its shared styles and classic scripts (kept once in the file) in their places
  document.write(data.pages[route.page].split(data.assetMark).map((part, k) => (k % 2 ? data.assets[part] : part)).join(''));
})();
