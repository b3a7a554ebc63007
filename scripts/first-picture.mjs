// `make web-build` (so `make dist` and `make single`): the default view's first picture, computed
// at build time by the page's own engine, the same pkg/wheelrail_bg.wasm run in node through the
// wasm-bindgen glue's initSync, into first-picture.bin beside the page (docs/page-speed.md, "The
// first picture at build time"). On a visit whose first study is the default view's, the page
// draws that heatmap as soon as its engine is up, computes the study as on any visit, and compares
// the two bit for bit (www/first-picture.js): a picture shown before the page has computed it,
// but only the one this engine computes, checked every time.
//
// The study is the one boot.js starts on a visit with no view state in its link: state.js's
// defaults through its own functions (with the adaptive default, the paper's method first, as
// run.js draws it). Its runs and fit are the engine's, in one piece (`Study.fit`: the fit the page
// spreads over its workers gives the same bits, tests/wasm/boundary.rs). What is written is the
// heatmap's part of the chart data (`Charts.heatmapData()`), the numbers the first draw reads:
//   bytes 0..4    the header's length H, a little-endian u32
//   bytes 4..4+H  the header, JSON: {format, config, meta, wasm_sha256}
//   zero bytes    to a multiple of 8
//   the rest      the numbers, little-endian f64 (as a Float64Array reads them)
//   node scripts/first-picture.mjs [SITE]   (default www: SITE/pkg/ holds the built engine)
import fs from 'node:fs';
import path from 'node:path';
import crypto from 'node:crypto';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const FIRST_PICTURE = 'first-picture.bin';
export const FORMAT = 'wheelrail first picture 1';

/** The config of the study a visit with no view state in its link computes first (boot.js's
 *  firstConfig of an empty query), from the site's own state.js. */
export async function defaultFirstConfig(site) {
  const st = await import(pathToFileURL(path.join(site, 'state.js')).href);
  const s = st.normalize(st.fromQuery('').partial);
  return st.paperFirst(s) ? st.paperConfig(st.toConfig(s)) : st.toConfig(s);
}

/** The site's engine, instantiated in this process; returns the glue's exports and the wasm's hash. */
export async function loadEngine(site) {
  const bytes = fs.readFileSync(path.join(site, 'pkg', 'wheelrail_bg.wasm'));
  const glue = await import(pathToFileURL(path.join(site, 'pkg', 'wheelrail.js')).href);
  glue.initSync({ module: bytes });
  return { glue, wasm_sha256: crypto.createHash('sha256').update(bytes).digest('hex') };
}

/** The heatmap's numbers ({meta, data}) of `config`'s study: every run, the fit in one piece. */
export function heatmapOf(glue, config) {
  const study = new glue.Study(config);
  try {
    study.addDeterministic(study.runDeterministic());
    for (let i = 0; i < study.nPoints; i++) study.addPoint(i, study.runPoint(i));
    study.fit();
    const { meta, data } = study.chartData();
    const charts = new glue.Charts(meta, data);
    try {
      return charts.heatmapData();
    } finally {
      charts.free();
    }
  } finally {
    study.free();
  }
}

/** The file's bytes. */
export function encode({ config, meta, data, wasm_sha256 }) {
  const header = Buffer.from(JSON.stringify({ format: FORMAT, config, meta, wasm_sha256 }), 'utf8');
  const at = Math.ceil((4 + header.length) / 8) * 8;
  const out = Buffer.alloc(at + data.byteLength);
  out.writeUInt32LE(header.length, 0);
  header.copy(out, 4);
  for (let k = 0; k < data.length; k++) out.writeDoubleLE(data[k], at + 8 * k);
  return out;
}

/** A file's bytes read back: {header, data} (the page's reader is first-picture.js's). */
export function decode(buf) {
  const n = buf.readUInt32LE(0);
  const header = JSON.parse(buf.subarray(4, 4 + n).toString('utf8'));
  const at = Math.ceil((4 + n) / 8) * 8;
  const data = new Float64Array((buf.length - at) / 8);
  for (let k = 0; k < data.length; k++) data[k] = buf.readDoubleLE(at + 8 * k);
  return { header, data };
}

export async function writeFirstPicture(site) {
  const t0 = performance.now();
  const config = await defaultFirstConfig(site);
  const { glue, wasm_sha256 } = await loadEngine(site);
  const { meta, data } = heatmapOf(glue, config);
  const bytes = encode({ config, meta, data, wasm_sha256 });
  const file = path.join(site, FIRST_PICTURE);
  fs.writeFileSync(file, bytes);
  return { file, bytes: bytes.length, ms: performance.now() - t0 };
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const site = path.resolve(process.argv[2] || 'www');
  const { file, bytes, ms } = await writeFirstPicture(site);
  console.log(`first-picture: ${path.relative(process.cwd(), file)} ${bytes} bytes, computed in ${(ms / 1000).toFixed(1)} s`);
}
