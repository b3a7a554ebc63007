// The lessons page (www/lessons.html, issue 22): every lesson of the index opens; a setup puts the
// embedded simulator in its state; the predictions gate the reveal, from the keyboard alone;
// wheelrailLessons.check agrees with `wheelrail lesson check`; the student's work survives a reload
// and "Start over" clears it; axe-core finds no serious violation; print shows the worksheet.
// Besides the site's lessons (lessons/*.md), the index served here holds the fixture
// tests/e2e/fixtures/lessons/99-test-peaks.md (cheap claims: three short deterministic runs).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { start, openPage, here } from './lib.mjs';

const ROOT = path.resolve(here, '../..');
const FIXTURE_FILE = '99-test-peaks.md';
const FIXTURE = path.join(here, 'fixtures/lessons', FIXTURE_FILE);
const FIXTURE_ID = 'test-peaks';
const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'];

let env;
before(async () => {
  env = await start();
  // the served index with the fixture appended (the site's own lessons/ stays as built)
  await env.context.route(/\/lessons\/index\.json$/, async (route) => {
    const res = await route.fetch();
    const list = res.ok() ? await res.json() : [];
    await route.fulfill({ json: [...list, FIXTURE_FILE] });
  });
  await env.context.route(new RegExp(`/lessons/${FIXTURE_FILE}$`), (route) =>
    route.fulfill({ body: fs.readFileSync(FIXTURE, 'utf8'), contentType: 'text/markdown; charset=utf-8' }),
  );
});
after(async () => {
  if (env) await env.close();
});

/** The lessons page at `query`, with its interface ready; `fresh`: no saved work first. */
async function lessons(query = '', { fresh = true } = {}) {
  const page = await openPage(env.context, env.url + 'lessons.html' + query);
  if (fresh) {
    await page.evaluate(() => Object.keys(localStorage).filter((k) => k.startsWith('wheelrail.lesson.')).forEach((k) => localStorage.removeItem(k)));
    await page.reload();
  }
  await page.waitForFunction(() => window.wheelrailLessons);
  await page.evaluate(() => window.wheelrailLessons.ready);
  return page;
}

/** Presses Tab until the focused element matches `selector` (at most 60 times). */
async function tabTo(page, selector) {
  for (let k = 0; k < 60; k++) {
    await page.keyboard.press('Tab');
    if (await page.evaluate((s) => document.activeElement && document.activeElement.matches(s), selector)) return;
  }
  throw new Error(`Tab never reached ${selector}`);
}

const focused = (page) => page.evaluate(() => {
  const e = document.activeElement;
  const css = getComputedStyle(e);
  return { tag: e.tagName, id: e.id, type: e.type || null, text: e.textContent.trim().slice(0, 40), outline: css.outlineStyle, outlineWidth: css.outlineWidth };
});

const revealHidden = (page) => page.evaluate(() => document.getElementById('reveal').hidden);

/** Commits every prediction of the lesson on show with the mouse: the first choice, or 1. */
async function commitAll(page) {
  for (const form of await page.locator('form.predict').all()) {
    if (await form.locator('input[type=radio]').count()) await form.locator('input[type=radio]').first().check();
    else await form.locator('input[type=number]').fill('1');
    await form.getByRole('button', { name: 'Commit' }).click();
  }
  await page.waitForFunction(() => !document.getElementById('reveal').hidden);
}

test('every lesson of the index opens, with its title, goals, level, time and model links', async () => {
  const page = await lessons();
  const all = await page.evaluate(() => window.wheelrailLessons.lessons());
  const site = fs.existsSync(path.join(ROOT, 'lessons')) ? fs.readdirSync(path.join(ROOT, 'lessons')).filter((f) => f.endsWith('.md')) : [];
  assert.equal(all.length, site.length + 1, `the site's ${site.length} lessons and the fixture: ${all.map((l) => l.id)}`);
  assert.equal(all[all.length - 1].id, FIXTURE_ID);
  // the index links to each
  for (const l of all) assert.equal(await page.locator(`a[href="?lesson=${l.id}"]`).textContent(), l.title);
  for (const l of all) {
    await page.evaluate((id) => window.wheelrailLessons.open(id), l.id);
    assert.equal(await page.locator('#lesson-title').textContent(), l.title);
    assert.deepEqual(await page.locator('.lesson-head .goals li').allTextContents(), l.goals);
    assert.match(await page.locator('.lesson-head .facts').textContent(), new RegExp(`about ${l.minutes} minutes`));
    assert.ok((await page.locator('form.predict').count()) >= 1, `${l.id} asks for a prediction`);
    assert.equal(await revealHidden(page), true, `${l.id}: the reveal is hidden before any commit`);
    assert.equal(new URL(page.url()).searchParams.get('lesson'), l.id);
  }
  // ?lesson=ID opens one lesson; its model sections link to the model page
  await page.goto(env.url + `lessons.html?lesson=${FIXTURE_ID}`);
  await page.evaluate(() => window.wheelrailLessons.ready);
  assert.equal(await page.locator('#lesson-title').textContent(), 'A test lesson on the roughness peak');
  assert.deepEqual(await page.locator('.model-links a').evaluateAll((as) => as.map((a) => a.getAttribute('href'))), ['model.html#s3', 'model.html#s13']);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('the predictions gate the reveal, done from the keyboard alone', async () => {
  const page = await lessons(`?lesson=${FIXTURE_ID}`);
  assert.equal(await revealHidden(page), true);
  assert.equal(await page.isVisible('text=Run at 30 m/s'), false, 'the setup is hidden, not just out of view');
  // the first prediction: into the radio group, pick the third choice with the arrows, Commit
  await tabTo(page, 'form.predict input[type=radio]');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await tabTo(page, 'form.predict button[type=submit]');
  const f = await focused(page);
  assert.equal(f.text, 'Commit');
  assert.notEqual(f.outline, 'none', 'the focus is visible');
  await page.keyboard.press('Enter');
  // one of two committed: still hidden, the focus on the next prediction
  assert.equal(await revealHidden(page), true);
  assert.equal((await focused(page)).type, 'number');
  await page.keyboard.type('40');
  await page.keyboard.press('Enter');
  // all committed: the reveal is shown and has the focus
  assert.equal(await revealHidden(page), false);
  assert.deepEqual(await page.evaluate(() => [document.activeElement.tagName, document.activeElement.id]), ['H2', 'set-up']);
  assert.deepEqual(await page.locator('form.predict .note').allTextContents(), ['Committed: 60 Hz.', 'Committed: 40 Hz.']);
  assert.equal(await page.isVisible('text=Run at 30 m/s'), true);
  // the first prediction's answer is the model's, once its claim is checked in the worker
  await page.waitForFunction(() => /The model’s answer: 60(\.\d+)? Hz/.test(document.querySelector('form.predict .model-answer').textContent), null, { timeout: 30000 });
  // the check question, from the keyboard: an answer 1 Hz off is not within ± 0.5 Hz
  await tabTo(page, 'form.ask input');
  await page.keyboard.type('39');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /^Not yet: your 39 Hz is 1(\.\d+)? Hz too low; the model gives 40(\.\d+)? Hz/.test(document.querySelector('form.ask .feedback').textContent));
  // the teacher notes open with the keyboard
  await tabTo(page, 'details.teacher-notes summary');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.querySelector('details.teacher-notes').open), true);
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** Does the simulator's state `got` hold the fields `want` (a setup's partial state) sets? */
function holdsState(got, want) {
  for (const [k, v] of Object.entries(want)) {
    if (k === 'uncertain') assert.deepEqual(got.uncertain, v.map((u) => (typeof u === 'string' ? { id: u, delta: 0.5, alpha: 1 } : { delta: 0.5, alpha: 1, ...u })), 'uncertain');
    else if (v && typeof v === 'object' && !Array.isArray(v)) for (const [kk, vv] of Object.entries(v)) assert.deepEqual(got[k][kk], vv, `${k}.${kk}`);
    else assert.deepEqual(got[k], v, k);
  }
}

/** Runs the setups `which` of the lesson on show and checks the simulator's state after each. */
async function runSetups(page, which) {
  const setups = await page.locator('.setup').all();
  for (const k of which) {
    const box = setups[k];
    await box.getByRole('button').click();
    // the note ends in Done or in what went wrong; on a timeout, say what the lesson and the simulator showed
    const ended = box.locator('.note', { hasText: /^(Done: the simulator below shows|The simulator could not be set up)/ });
    await ended.waitFor({ timeout: 60000 }).catch(async (err) => {
      const frame = page.frameLocator('iframe.simulator-frame');
      const status = await frame.locator('#status').textContent({ timeout: 1000 }).catch(() => '(no status)');
      throw new Error(`setup ${k}: ${err.message}; the note: ${await box.locator('.note').textContent()}; the simulator: ${status}`);
    });
    assert.match(await ended.textContent(), /^Done/, `setup ${k}`);
    const want = await box.evaluate((b) => b.setup.state);
    const iframe = page.locator('iframe.simulator-frame');
    assert.match(await iframe.getAttribute('src'), /^index\.html\?.*&embed=1&controls=1$/, 'the simulator: the page embedded, with its controls');
    const frame = await (await iframe.elementHandle()).contentFrame();
    holdsState(await frame.evaluate(() => window.wheelrail.getState()), want);
    assert.match(await frame.locator('#status').textContent(), /^Done/, `setup ${k}: the simulator ran it`);
    // and a link to the same state in the whole simulator page
    const whole = await page.locator('.open-full a').getAttribute('href');
    assert.match(whole, /^index\.html\?/);
    assert.doesNotMatch(whole, /embed=/);
    for (const [id, v] of Object.entries(want.set || {})) assert.ok(whole.includes(`${id}:${v}`), `${id}:${v} in ${whole}`);
  }
  assert.equal(await page.locator('iframe').count(), 1, 'one simulator for the lesson');
}

test('a setup puts the embedded simulator in the stated state and runs it', async () => {
  const page = await lessons(`?lesson=${FIXTURE_ID}`);
  await commitAll(page);
  assert.equal(await page.locator('.setup').count(), 2);
  // the first creates the simulator with its state in the link, the second sets the state through window.wheelrail
  await runSetups(page, [0, 1]);
  // a lesson of the site: its first setup
  if (await page.evaluate(() => window.wheelrailLessons.lessons().some((l) => l.id === 'wiggles'))) {
    await page.evaluate(() => window.wheelrailLessons.open('wiggles'));
    await commitAll(page);
    await runSetups(page, [0]);
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** `wheelrail lesson check --format json FILE`: the CLI's claims of one lesson file. */
function cliCheck(file) {
  // WHEELRAIL_CLI: a built binary (make test passes its test build's), else a release build
  const cli = process.env.WHEELRAIL_CLI;
  const argv = ['lesson', 'check', '--format', 'json', file];
  const r = cli
    ? spawnSync(cli, argv, { cwd: ROOT, encoding: 'utf8' })
    : spawnSync('cargo', ['run', '--release', '--quiet', '--', ...argv], { cwd: ROOT, encoding: 'utf8' });
  assert.ok(r.status === 0 || r.status === 1, `the CLI failed on ${file}: ${r.stderr}`);
  const [lesson] = JSON.parse(r.stdout);
  return lesson;
}

test('wheelrailLessons.check(id) gives the claims the CLI gives, the same numbers', async () => {
  const page = await lessons();
  // the fixture and the site's two first lessons: claims on deterministic runs, cheap, and the
  // same bits in wasm as natively (a study's fit is the same only to its linear algebra's
  // rounding: docs/lessons.md)
  const site = ['01-first-run.md', '02-wiggles.md'].map((f) => path.join(ROOT, 'lessons', f)).filter((f) => fs.existsSync(f));
  for (const file of [FIXTURE, ...site]) {
    const id = file === FIXTURE ? FIXTURE_ID : path.basename(file, '.md').replace(/^\d+-/, '');
    const cli = cliCheck(file);
    assert.equal(cli.id, id);
    const got = await page.evaluate((id) => window.wheelrailLessons.check(id), id);
    assert.deepEqual(got.map((c) => c.id), cli.claims.map((c) => c.id));
    for (const [k, c] of cli.claims.entries()) {
      assert.equal(got[k].value, c.value, `${id}/${c.id}: the page's value is the CLI's, bit for bit`);
      assert.equal(got[k].holds, c.holds, `${id}/${c.id}: holds`);
      assert.equal(got[k].text, c.text);
    }
    assert.ok(cli.claims.every((c) => c.holds), `every claim of ${id} holds`);
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('the predictions and answers survive a reload, and Start over clears them', async () => {
  const page = await lessons(`?lesson=${FIXTURE_ID}`);
  await commitAll(page);
  await page.fill('form.ask input', '40');
  await page.click('form.ask button');
  await page.locator('form.ask .feedback', { hasText: /^Right: the model gives 40/ }).waitFor({ timeout: 30000 });
  const saved = JSON.parse(await page.evaluate((id) => localStorage.getItem(`wheelrail.lesson.${id}`), FIXTURE_ID));
  assert.deepEqual(saved.committed, { 'peak-at-30': true, 'peak-at-20': true });
  await page.reload();
  await page.evaluate(() => window.wheelrailLessons.ready);
  assert.equal(await revealHidden(page), false, 'committed before the reload: still revealed');
  assert.deepEqual(await page.locator('form.predict .note').allTextContents(), ['Committed: 20 Hz.', 'Committed: 1 Hz.']);
  assert.equal(await page.inputValue('form.ask input'), '40');
  await page.locator('form.ask .feedback', { hasText: /^Right: the model gives 40/ }).waitFor({ timeout: 30000 });
  // Start over: nothing kept, the reveal hidden again, the forms empty, and so after a reload
  await page.getByRole('button', { name: 'Start over' }).click();
  assert.equal(await page.evaluate((id) => localStorage.getItem(`wheelrail.lesson.${id}`), FIXTURE_ID), null);
  assert.equal(await revealHidden(page), true);
  assert.equal(await page.locator('form.predict input:checked').count(), 0);
  assert.equal(await page.evaluate(() => document.activeElement.id), 'lesson-title');
  await page.reload();
  await page.evaluate(() => window.wheelrailLessons.ready);
  assert.equal(await revealHidden(page), true);
  assert.equal(await page.inputValue('form.ask input'), '');
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** The serious and critical violations axe-core finds in the page as it is now, light and dark. */
async function violations(page) {
  if (!(await page.evaluate(() => !!window.axe))) await page.addScriptTag({ path: AXE });
  const found = [];
  for (const colorScheme of ['light', 'dark']) {
    await page.emulateMedia({ colorScheme });
    const all = await page.evaluate(async (tags) => {
      const r = await window.axe.run(document, { runOnly: { type: 'tag', values: tags }, resultTypes: ['violations'] });
      return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.length, first: v.nodes.slice(0, 4).map((n) => n.target.join(' ')) }));
    }, TAGS);
    found.push(...all.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => ({ ...v, colorScheme })));
  }
  return found;
}

const report = (v) => v.map((x) => `${x.colorScheme}: ${x.impact} ${x.id} (${x.nodes}×): ${x.help}; e.g. ${x.first.join(', ')}`).join('\n');

test('the index and a lesson have no serious axe-core violation (WCAG 2 A/AA, light and dark)', async () => {
  const page = await lessons();
  let v = await violations(page);
  assert.deepEqual(v, [], `the index:\n${report(v)}`);
  // the lesson with everything on show: revealed, its claims checked, a check answered, the notes open
  await page.evaluate((id) => window.wheelrailLessons.open(id), FIXTURE_ID);
  await commitAll(page);
  await page.fill('form.ask input', '12');
  await page.click('form.ask button');
  await page.locator('.claim.holds').first().waitFor({ timeout: 30000 });
  await page.locator('form.ask.wrong').waitFor({ timeout: 30000 });
  await page.evaluate(() => document.querySelectorAll('details').forEach((d) => (d.open = true)));
  v = await violations(page);
  assert.deepEqual(v, [], `the lesson:\n${report(v)}`);
  // a lesson of the site, revealed (its math, its tables, its claims)
  const site = await page.evaluate(() => window.wheelrailLessons.lessons().find((l) => l.id !== 'test-peaks'));
  if (site) {
    await page.evaluate((id) => window.wheelrailLessons.open(id), site.id);
    await commitAll(page);
    await page.evaluate(() => document.querySelectorAll('details').forEach((d) => (d.open = true)));
    v = await violations(page);
    assert.deepEqual(v, [], `${site.id}:\n${report(v)}`);
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('printed, a lesson is its worksheet: the questions with room for answers, no controls', async () => {
  const page = await lessons(`?lesson=${FIXTURE_ID}`);
  await page.emulateMedia({ media: 'print' });
  // the whole lesson is on paper, the part the screen still hides too
  for (const text of ['At 30 m/s, where will the roughness peak of μ_total be?', 'And at 20 m/s, the default speed?', 'At 20 m/s, at which frequency is the tallest peak', 'In the simulator: Run at 30 m/s']) {
    assert.equal(await page.locator(`text=${text}`).first().isVisible(), true, `printed: ${text}`);
  }
  const spaces = page.locator('.answer-space');
  assert.equal(await spaces.count(), 3, 'room for each answer');
  for (const s of await spaces.all()) assert.ok((await s.boundingBox()).height > 20);
  // no interactive chrome: the page's links, the buttons
  for (const sel of ['.lessons-top nav', 'button:has-text("Commit")', 'button:has-text("Start over")', 'button:has-text("Run at 30 m/s")', 'button:has-text("Check my answer")']) {
    assert.equal(await page.locator(sel).first().isVisible(), false, `not printed: ${sel}`);
  }
  await page.emulateMedia({ media: 'screen' });
  assert.equal(await spaces.first().isVisible(), false, 'on screen the answer space is not drawn');
  assert.deepEqual(page.errors, []);
  await page.close();
});
