// `make dist`: the simulator's scripts in dist/ bundled, so a first visit fetches a few files
// instead of some twenty-five (docs/page-speed.md, "The first visit"). Bundled in place, by
// esbuild (the module linker `make single` uses), each into one ES module:
// - boot.js with the view state's functions (state.js: pure functions, so a copy in each bundle
//   is harmless): the engine's compile and the first run's simulations start one fetch sooner;
// - app.js, the page's modules: everything it imports but boot.js, which stays a module of its
//   own (the HTML loads it first, `async`, and the page's modules take what it started: one
//   instance of it, shared by the page's bundle and the other pages' unbundled modules);
// - worker.js and fit-worker.js, each with the engine's glue (pkg/wheelrail.js) and trap.js:
//   a worker then fetches one script before it can run, instead of three in two round trips.
// The other pages (gallery, lessons, model) and the other workers keep the unbundled modules,
// which stay in dist/ beside the bundles; index.html's modulepreloads of modules now inside
// app.js go (each would be a fetch for nothing). `import.meta.url` of a bundled file is kept
// as that file's own URL in the site, so what it resolves (the wasm) is where it was.
//   node scripts/bundle.mjs [DIST]   (default: dist)
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');

/** The scripts bundled, and the imports each leaves to the browser (shared instances). */
export const BUNDLES = { 'boot.js': [], 'app.js': ['boot.js'], 'worker.js': [], 'fit-worker.js': [] };

/** esbuild: a bundled file's `import.meta.url` as its own URL in the site; `shared` stay imports. */
function sitePlugin(dist, shared) {
  return {
    name: 'wheelrail-site',
    setup(build) {
      build.onResolve({ filter: /^\.\.?\// }, (args) => {
        const file = path.resolve(args.resolveDir, args.path);
        const rel = path.relative(dist, file).split(path.sep).join('/');
        return shared.includes(rel) && args.kind !== 'entry-point' ? { path: `./${rel}`, external: true } : null;
      });
      build.onLoad({ filter: /\.js$/ }, (args) => {
        const rel = path.relative(dist, args.path).split(path.sep).join('/');
        const text = fs.readFileSync(args.path, 'utf8');
        const own = rel.includes('/') ? `new URL(${JSON.stringify(rel)}, import.meta.url).href` : 'import.meta.url';
        return { contents: text.replace(/\bimport\.meta\.url\b/g, own), loader: 'js' };
      });
    },
  };
}

export async function bundle(dist) {
  let esbuild;
  try {
    esbuild = createRequire(path.join(root, 'tests/e2e/package.json'))('esbuild');
  } catch {
    console.log('bundle: esbuild is not installed (make web-tools): dist/ keeps the unbundled modules');
    return;
  }
  const inApp = new Set();
  for (const [entry, shared] of Object.entries(BUNDLES)) {
    const file = path.join(dist, entry);
    const out = await esbuild.build({
      entryPoints: [file],
      bundle: true,
      format: 'esm',
      write: false,
      target: 'es2022',
      legalComments: 'none',
      absWorkingDir: path.resolve(dist),
      logLevel: 'warning',
      metafile: true,
      plugins: [sitePlugin(path.resolve(dist), shared)],
    });
    fs.writeFileSync(file, out.outputFiles[0].text);
    if (entry === 'app.js') for (const input of Object.keys(out.metafile.inputs)) if (input !== entry) inApp.add(input);
  }
  const html = path.join(dist, 'index.html');
  const page = fs.readFileSync(html, 'utf8');
  fs.writeFileSync(html, page.replace(/<link rel="modulepreload" href="([^"]+)">\n/g, (link, href) => (inApp.has(href) ? '' : link)));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) await bundle(path.resolve(process.argv[2] || 'dist'));
