// The published site: `make dist` writes dist/ and the e2e suite runs on it
// (WHEELRAIL_WWW=dist). It holds every top-level page of www/ and what they
// load, nothing else, and the pages load from a plain static server without a
// single failed request.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { start, openPage, here, www } from './lib.mjs';

const source = path.resolve(here, '../../www');
const isDist = path.resolve(www) !== source;

let env;
before(async () => {
  if (isDist) env = await start();
});
after(async () => {
  if (env) await env.close();
});

function files(dir, base = dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = path.join(dir, e.name);
    return e.isDirectory() ? files(p, base) : [path.relative(base, p)];
  });
}

test('dist/ holds every page of www/ and what it needs, nothing else', { skip: !isDist && 'not run on dist/ (make web-test-e2e sets WHEELRAIL_WWW=dist)' }, () => {
  const got = files(www).sort();
  const pages = fs.readdirSync(source).filter((f) => f.endsWith('.html'));
  for (const p of pages.concat(['MODEL.md', 'pkg/wheelrail.js', 'pkg/wheelrail_bg.wasm', 'vendor/marked.esm.js', 'vendor/temml.min.js', 'vendor/temml.css', 'lessons/index.json'])) {
    assert.ok(got.includes(p), `dist/ has ${p}`);
  }
  assert.ok(pages.includes('index.html') && pages.includes('model.html'));
  for (const f of got) {
    assert.ok(!/(^|\/)\./.test(f), `no dotfile: ${f}`);
    assert.ok(!/\.(map|d\.ts|rs|test\.mjs)$/.test(f) && !f.startsWith('tests/'), `no source, map or test: ${f}`);
    assert.ok(/^(pkg|vendor)\//.test(f) || /^lessons\/[^/]+\.(md|json)$/.test(f) || !f.includes('/'), `only pkg/, vendor/ and the lessons below the top: ${f}`);
  }
  // the lessons: every file of lessons/, in its order, and nothing else
  const lessons = fs.existsSync(path.resolve(here, '../../lessons')) ? fs.readdirSync(path.resolve(here, '../../lessons')).filter((f) => f.endsWith('.md')).sort() : [];
  assert.deepEqual(JSON.parse(fs.readFileSync(path.join(www, 'lessons/index.json'), 'utf8')), lessons);
  assert.deepEqual(got.filter((f) => f.startsWith('lessons/') && f.endsWith('.md')), lessons.map((f) => `lessons/${f}`));
  // every top-level file of dist/ is a top-level file of www/ (or generated there by the build),
  // but the offline single file (make single)
  for (const f of got.filter((f) => !f.includes('/') && f !== 'wheelrail-offline.html')) assert.ok(fs.existsSync(path.join(source, f)), `${f} comes from www/`);
});

test('the page, the model page and the lessons load from dist/ without a failed request', { skip: !isDist && 'not run on dist/' }, async () => {
  const page = await openPage(env.context);
  const failed = [];
  page.on('response', (r) => r.status() >= 400 && failed.push(`${r.status()} ${r.url()}`));
  page.on('requestfailed', (r) => failed.push(`failed ${r.url()}`));
  await page.goto(env.url);
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.ready);
  await page.waitForFunction(() => /^Done/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  // the preview's worker starts after the first run: a preview answered means its scripts are in
  await page.evaluate(() => window.wheelrail.preview({ set: {} }));
  await page.goto(env.url + 'model.html#s9');
  await page.waitForFunction(() => document.body.dataset.model === 'shown');
  assert.ok((await page.locator('#model math').count()) > 20);
  // its math font loaded (on a loaded machine the next page's load would abort it, a failed request)
  await page.evaluate(() => document.fonts.ready);
  // the lessons: the index, every lesson file, the engine and the lessons' worker
  await page.goto(env.url + 'lessons.html');
  await page.evaluate(() => window.wheelrailLessons.ready);
  const first = await page.evaluate(() => window.wheelrailLessons.lessons()[0]);
  if (first) assert.equal((await page.evaluate((id) => window.wheelrailLessons.check(id), first.id)).length > 0, true);
  assert.deepEqual(failed, []);
  assert.deepEqual(page.errors, []);
  await page.close();
});

// scripts/bundle.mjs: the simulator's scripts are bundles, so its first picture waits on a few
// fetches (its page's modules, boot.js, and a worker's script each), none of them a module those
// bundle; the pool's and the fit worker's scripts carry the engine's glue.
test("the simulator's first picture fetches its bundles, not the modules inside them", { skip: !isDist && 'not run on dist/' }, async () => {
  const page = await openPage(env.context);
  const scripts = [];
  env.context.on('request', (r) => /\.js$/.test(new URL(r.url()).pathname) && scripts.push(new URL(r.url()).pathname.slice(1)));
  await page.goto(env.url + '?preset=marr&u=marr:0.5:1');
  await page.waitForFunction(() => window.wheelrail && window.wheelrail.firstRun, null, { timeout: 60000 });
  const first = await page.evaluate(() => window.wheelrail.firstRun);
  assert.equal(first.picture, 'paper');
  const bundled = ['pkg/wheelrail.js', 'trap.js', 'engine.js', 'pool.js', 'fit.js', 'run.js', 'runner.js', 'controls.js', 'charts.js', 'dom.js'];
  assert.deepEqual(scripts.filter((s) => bundled.includes(s)), [], `fetched: ${scripts.join(', ')}`);
  for (const s of ['boot.js', 'app.js', 'worker.js', 'fit-worker.js']) assert.ok(scripts.includes(s), `fetched ${s}: ${scripts.join(', ')}`);
  assert.deepEqual(page.errors, []);
  await page.close();
});
