// docs/embedding.md against the files its recipes are copied from (tests/e2e/embedding/), no
// browser: each recipe block equals its file, every file is a recipe, the recipes' figures parse
// with embed-loader.js's own reader (and bad values are refused naming their key), and the static
// figure's `wheelrail plot` line writes an SVG (WHEELRAIL_CLI, or the debug build).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { here } from './lib.mjs';
import { parseEmbed } from '../../www/embed-loader.js';

const root = path.resolve(here, '../..');
const doc = fs.readFileSync(path.join(root, 'docs/embedding.md'), 'utf8');
const dir = path.join(here, 'embedding');
const files = fs.readdirSync(dir).sort();
const recipes = [...doc.matchAll(/<!-- recipe: (\S+) -->\n```[a-z]*\n([\s\S]*?)```\n/g)].map((m) => ({ file: m[1], body: m[2] }));

test('each recipe of docs/embedding.md is its file, and every file is a recipe', () => {
  assert.ok(recipes.length >= 7, `recipes found (${recipes.length})`);
  for (const r of recipes) assert.equal(r.body, fs.readFileSync(path.join(root, r.file), 'utf8'), `${r.file} differs from its block in docs/embedding.md`);
  assert.deepEqual(recipes.map((r) => path.basename(r.file)).sort(), files);
});

test("the recipes' figures parse; bad values are refused naming their key", () => {
  const values = files.flatMap((f) => [...fs.readFileSync(path.join(dir, f), 'utf8').matchAll(/(?:data-wheelrail|figure)="([^"]+)"/g)].map((m) => m[1]));
  assert.ok(values.length >= 8, `figures found (${values.length})`);
  for (const v of values) assert.doesNotThrow(() => parseEmbed(v), v);
  const nominal = parseEmbed('preset=marr&chart=time-series&height=360&title=T');
  assert.deepEqual([nominal.chart, nominal.height, nominal.title, nominal.width, nominal.page.toString()], ['time-series', 360, 'T', '100%', 'preset=marr&chart=time-series']);
  const bad = {
    'chart=bogus': /^chart: 'bogus' is none of pdf-heatmap/,
    'preset=marr&colour=red': /^unknown key 'colour'/,
    'order=4&order=5': /^order: given twice/,
    'order=four': /^order: 'four' is not a whole number/,
    'workers=0': /^workers: '0' is not a whole number ≥ 1/,
    'u=marr:half:1': /^u: 'marr:half:1' is not a list of id:delta:alpha/,
    'set=train_speed': /^set: /,
    't0=soon': /^t0: 'soon' is not a number/,
    'theme=pink': /^theme: 'pink' is none of light, dark, auto/,
    'width=wide': /^width: 'wide' is not a CSS length/,
    'height=10': /^height: '10' is not a whole number of pixels in 50..5000/,
    'embed=1': /^embed: set by the loader/,
    'lazy=1': /^lazy: set by the loader/,
  };
  for (const [v, want] of Object.entries(bad)) assert.throws(() => parseEmbed(v), { message: want }, v);
});

test("the static figure's wheelrail plot line writes the SVG the LaTeX and Pandoc recipes include", () => {
  const cli = process.env.WHEELRAIL_CLI || path.join(root, 'target/debug/wheelrail');
  assert.ok(fs.existsSync(cli), `the CLI is built (${cli})`);
  const lines = fs.readFileSync(path.join(dir, 'figure.sh'), 'utf8').split('\n').filter((l) => l.startsWith('wheelrail '));
  assert.equal(lines.length, 1);
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelrail-recipe-'));
  try {
    execFileSync(cli, lines[0].split(' ').slice(1), { cwd: tmp, stdio: 'pipe' });
    const svg = fs.readFileSync(path.join(tmp, 'marr-pdf.svg'), 'utf8');
    assert.match(svg, /^<svg[^>]*width="1200"/);
    for (const f of ['figure.tex', 'pandoc.md']) assert.match(fs.readFileSync(path.join(dir, f), 'utf8'), /marr-pdf\.(pdf|svg)/);
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});
