// Prints the page's speed and size figures (measured, not asserted):
//   node tests/e2e/measure.mjs      (after make web-build; or: make web-measure)
// - interactive: navigation start -> window.wheelrail.ready resolved
// - marr: wheelrail.run({preset: 'marr'}) elapsed_ms (first run after load, then the median of 3)
// - three parameters: marr+track_stiffness+sleeper_distance (70 runs), elapsed and first heatmap
// - the release .wasm, raw and gzipped
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { start, openPage, www } from './lib.mjs';

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const wasm = fs.readFileSync(path.join(www, 'pkg', 'wheelrail_bg.wasm'));
const gz = zlib.gzipSync(wasm, { level: 9 }).length;
const env = await start();
try {
  const page = await openPage(env.context);
  await page.goto(env.url + '?preset=marr&u=marr:0.5:1');
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.interactive_at_ms);
  const interactive = await page.evaluate(() => window.wheelrail.ready.then(() => window.wheelrail.interactive_at_ms));
  // the load's own run (cold: workers just started), then warm runs
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  const marr = [];
  for (let k = 0; k < 3; k++) marr.push(await page.evaluate(() => window.wheelrail.run({ preset: 'marr' })));
  const three = [];
  for (let k = 0; k < 2; k++) three.push(await page.evaluate(() => window.wheelrail.run({ preset: 'marr+track_stiffness+sleeper_distance' })));
  const loadRun = await page.evaluate(() => performance.getEntriesByType('navigation')[0].duration);
  const w = three[0].workers;
  console.log('wheelrail page figures (headless chromium, this machine)');
  console.log(`  page interactive (wheelrail.ready)        ${interactive.toFixed(0)} ms after navigation start   (target < 1000 ms)`);
  console.log(`  navigation (load event)                   ${loadRun.toFixed(0)} ms`);
  console.log(`  marr preset, 15 runs + fit                ${median(marr.map((s) => s.elapsed_ms)).toFixed(0)} ms median of 3 (${marr.map((s) => s.elapsed_ms.toFixed(0)).join(', ')})   (target < 300 ms)`);
  console.log(`  marr+track_stiffness+sleeper_distance, 70 runs + fit on ${w} workers: ${three.map((s) => s.elapsed_ms.toFixed(0)).join(', ')} ms   (target < 1500 ms)`);
  console.log(`    of which fit ${three.map((s) => s.fit_ms.toFixed(0)).join(', ')} ms, drawing ${three.map((s) => s.draw_ms.toFixed(0)).join(', ')} ms; marr fit ${marr.map((s) => s.fit_ms.toFixed(0)).join(', ')} ms`);
  console.log(`    first heatmap after Run                 ${three.map((s) => s.first_picture_ms.toFixed(0)).join(', ')} ms   (target < 150 ms)`);
  console.log(`  wheelrail_bg.wasm                         ${(wasm.length / 1024).toFixed(0)} KiB raw, ${(gz / 1024).toFixed(0)} KiB gzipped   (target < 600 KB gzipped)`);
  console.log(`  JSON: ${JSON.stringify({ interactive_ms: interactive, marr_ms: marr.map((s) => s.elapsed_ms), three_ms: three.map((s) => s.elapsed_ms), first_picture_ms: three.map((s) => s.first_picture_ms), workers: w, wasm_bytes: wasm.length, wasm_gzip_bytes: gz })}`);
  if (page.errors.length) console.log('  console errors:', page.errors);
} finally {
  await env.close();
}
