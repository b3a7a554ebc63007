// Prints the offline single file's figures against the served site's (measured, not asserted):
//   make single && WHEELRAIL_WWW=$PWD/dist node tests/e2e/measure-single.mjs
// - size: dist/wheelrail-offline.html raw and gzipped (-9), against the files the served
//   simulator loads (up to its first study's end and a preview), raw and each gzipped (-9)
// - the first study: navigation start -> the load's first picture (wheelrail.firstRun's end
//   mark), the served page (a static server on loopback) and the single file from file://,
//   alternated on fresh pages, median of 5 (headless Chromium), and their ratio
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { pathToFileURL } from 'node:url';
import { start, openPage, www } from './lib.mjs';

const N = 5;
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const gz = (buf) => zlib.gzipSync(buf, { level: 9 }).length;
const single = path.join(www, 'wheelrail-offline.html');
if (!fs.existsSync(single)) throw new Error(`${single} is missing: run make single and set WHEELRAIL_WWW=dist`);

const env = await start();
try {
  await new Promise((r) => setTimeout(r, 4000)); // a browser just launched is busy with its own pages
  const firstRun = async (url, record) => {
    const page = await openPage(env.context);
    if (record) page.on('request', (r) => record.add(r.url()));
    await page.goto(url);
    await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 120000 });
    const at = await page.evaluate(async () => {
      await window.wheelrail.firstRun;
      return performance.getEntriesByName('wheelrail-first-run-end')[0].startTime;
    });
    if (record) {
      await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 120000 });
      await page.evaluate(() => window.wheelrail.preview({ set: {} }));
    }
    await page.close();
    return at;
  };
  const loaded = new Set();
  const served = [];
  const file = [];
  for (let k = 0; k < N; k++) {
    served.push(await firstRun(env.url, k === 0 ? loaded : null));
    file.push(await firstRun(pathToFileURL(single).href));
  }
  const files = [...loaded].filter((u) => u.startsWith(env.url)).map((u) => new URL(u).pathname.slice(1) || 'index.html');
  const bytes = files.map((f) => fs.readFileSync(path.join(www, f)));
  const raw = bytes.reduce((s, b) => s + b.length, 0);
  const transfer = bytes.reduce((s, b) => s + gz(b), 0);
  const one = fs.readFileSync(single);
  console.log(`single file: ${one.length} bytes, ${gz(one)} gzipped`);
  console.log(`served simulator: ${files.length} files (${files.join(' ')}), ${raw} bytes, ${transfer} gzipped (each file)`);
  console.log(`size ratio single/served: raw ${(one.length / raw).toFixed(2)}, gzipped ${(gz(one) / transfer).toFixed(2)}`);
  const f = (xs) => xs.map((x) => x.toFixed(0)).join(', ');
  console.log(`first study (navigation -> first picture), ms: served ${f(served)} (median ${median(served).toFixed(0)}); single file ${f(file)} (median ${median(file).toFixed(0)})`);
  console.log(`first study ratio single/served: ${(median(file) / median(served)).toFixed(2)}`);
} finally {
  await env.close();
}
