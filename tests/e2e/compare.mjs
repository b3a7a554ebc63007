// Compares the page's speed between two builds, as a ratio (measured, not asserted):
//   node tests/e2e/compare.mjs OLD_WWW NEW_WWW        (or: make web-compare OLD=dir [NEW=www])
//   PRESET=marr+track_stiffness+sleeper_distance ROUNDS=5 node tests/e2e/compare.mjs OLD NEW
// One headless chromium with one page per build; runs of the preset through
// window.wheelrail.run alternate between the two pages, so both see the same
// load from the rest of the machine. Absolute times on a noisy 2-core VM move
// by ±20 % from minute to minute; the ratio of two medians taken side by side
// moves much less. A build directory is a www/ with its pkg/ (copy www/ after
// `make web-build` at the commit to compare against).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';
import { ARGS, CHROMIUM } from './lib.mjs';

const roots = process.argv.slice(2, 4).map((r) => path.resolve(r));
if (roots.length !== 2 || !roots.every((r) => fs.existsSync(path.join(r, 'pkg', 'wheelrail_bg.wasm')))) {
  console.error('usage: node tests/e2e/compare.mjs OLD_WWW NEW_WWW (each a www/ with a built pkg/)');
  process.exit(2);
}
const preset = process.env.PRESET || 'marr';
const rounds = Number(process.env.ROUNDS || 9);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-compare-'));
const context = await chromium.launchPersistentContext(dir, { executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width: 1400, height: 1000 } });
const servers = await Promise.all(roots.map((root) => serve({ root, port: 0 })));
try {
  const pages = [];
  for (const s of servers) {
    const page = await context.newPage();
    await page.goto(s.url + '?preset=marr');
    await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
    await page.evaluate((preset) => window.wheelrail.run({ preset }), preset); // warm
    pages.push(page);
  }
  const runs = roots.map(() => []);
  for (let k = 0; k < rounds; k++) {
    for (let i = 0; i < pages.length; i++) {
      await pages[i].bringToFront();
      runs[i].push(await pages[i].evaluate((preset) => window.wheelrail.run({ preset }), preset));
    }
  }
  const fields = ['elapsed_ms', 'simulations_ms', 'run_mean_ms', 'fit_ms', 'draw_ms'];
  const med = runs.map((r) => Object.fromEntries(fields.map((f) => [f, median(r.map((s) => s[f]))])));
  console.log(`${preset}, ${rounds} alternating runs per build (medians; load average ${os.loadavg().map((x) => x.toFixed(2)).join(' ')})`);
  for (const f of fields) {
    const [a, b] = med.map((m) => m[f]);
    console.log(`  ${f.padEnd(15)} ${a.toFixed(1).padStart(8)} -> ${b.toFixed(1).padStart(8)}   (× ${(b / a).toFixed(3)})`);
  }
  runs.forEach((r, i) => console.log(`  ${i ? 'new' : 'old'} ${roots[i]}: ${r.map((s) => s.elapsed_ms.toFixed(0)).join(' ')}`));
} finally {
  await context.close();
  for (const s of servers) await s.close();
  fs.rmSync(dir, { recursive: true, force: true });
}
