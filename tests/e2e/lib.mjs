// Shared helpers of the browser tests: serve www/ on a free loopback port and
// drive Debian's chromium with playwright-core (no browser download).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { serve } from '../../scripts/serve.mjs';

export const here = path.dirname(fileURLToPath(import.meta.url));
// WHEELRAIL_WWW serves another build (e.g. main's, to compare figures before and after a change).
export const www = path.resolve(process.env.WHEELRAIL_WWW || path.resolve(here, '../../www'));
export const artifacts = path.join(here, 'artifacts');

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
export const ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

export async function start({ viewport = { width: 1400, height: 1000 }, deviceScaleFactor = 1 } = {}) {
  if (!fs.existsSync(path.join(www, 'pkg', 'wheelrail_bg.wasm'))) {
    throw new Error('www/pkg is missing: run `make web-build` first');
  }
  const server = await serve({ root: www, port: 0 });
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-chromium-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: CHROMIUM,
    headless: true,
    args: ARGS,
    viewport,
    deviceScaleFactor,
  });
  fs.mkdirSync(artifacts, { recursive: true });
  return {
    server,
    context,
    url: server.url,
    async close() {
      await context.close();
      await server.close();
      fs.rmSync(dir, { recursive: true, force: true });
    },
  };
}

/** A new page that records console errors and page errors. */
export async function openPage(context, url) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.errors = errors;
  if (url) await page.goto(url);
  return page;
}

/** Counts a canvas's pixels that differ from its most common colour (its background). */
export async function inkedPixels(page, id) {
  return page.evaluate((id) => {
    const c = document.getElementById(id);
    if (!c || !c.width || !c.height) return { w: 0, h: 0, inked: 0 };
    const ctx = c.getContext('2d');
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4 * 7) {
      const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
      counts.set(k, (counts.get(k) || 0) + 1);
    }
    let bg = 0;
    let best = -1;
    for (const [k, n] of counts) if (n > best) [bg, best] = [k, n];
    let inked = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
      if (k !== bg && d[i + 3] > 0) {
        inked++;
        if (colours.size < 64) colours.add(k);
      }
    }
    return { w: c.width, h: c.height, inked, colours: colours.size };
  }, id);
}

export const CHART_IDS = ['pdf-heatmap', 'fft-plot', 'time-series', 'sobol-plot'];
