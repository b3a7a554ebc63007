// Tiny static file server for www/ (no dependencies). Correct MIME types for
// .wasm (application/wasm, needed by WebAssembly.instantiateStreaming) and JS
// modules. Loopback only.
//   node scripts/serve.mjs [ROOT]          PORT (default 8080) and HOST (127.0.0.1) from the environment
//   import { serve } from './serve.mjs'; const s = await serve({ root, port: 0 }); s.url; s.close()
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.ts': 'text/plain; charset=utf-8',
};

export function serve({ root, port = 8080, host = '127.0.0.1', quiet = true } = {}) {
  const base = path.resolve(root);
  const server = http.createServer((req, res) => {
    let rel;
    try {
      rel = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    } catch {
      res.writeHead(400).end('bad request');
      return;
    }
    let file = path.join(base, path.normalize(rel));
    if (!file.startsWith(base)) {
      res.writeHead(403).end('forbidden');
      return;
    }
    fs.stat(file, (err, st) => {
      if (!err && st.isDirectory()) {
        file = path.join(file, 'index.html');
      }
      fs.readFile(file, (err2, body) => {
        if (err2) {
          res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
          if (!quiet) console.log(`404 ${rel}`);
          return;
        }
        res.writeHead(200, {
          'content-type': MIME[path.extname(file).toLowerCase()] || 'application/octet-stream',
          'cache-control': 'no-cache',
          // a docs page of another origin loads embed-loader.js as a module: that needs CORS (as
          // GitHub Pages and most static hosts send it)
          'access-control-allow-origin': '*',
        });
        res.end(body);
      });
    });
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => {
      const a = server.address();
      resolve({
        url: `http://${host}:${a.port}/`,
        port: a.port,
        close: () => new Promise((r) => server.close(r)),
      });
    });
  });
}

if (import.meta.url === pathToFileURL(process.argv[1] || '').href) {
  const here = path.dirname(fileURLToPath(import.meta.url));
  const root = process.argv[2] || path.join(here, '..', 'www');
  const port = Number(process.env.PORT || 8080);
  const host = process.env.HOST || '127.0.0.1';
  serve({ root, port, host, quiet: false }).then(
    (s) => console.log(`wheelrail: serving ${root} at ${s.url}  (Ctrl-C to stop)`),
    (e) => {
      console.error(`wheelrail: cannot serve on ${host}:${port}: ${e.message}`);
      process.exit(1);
    },
  );
}
