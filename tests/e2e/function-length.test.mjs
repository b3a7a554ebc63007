// No function in the page's scripts (www/*.js) is over 80 lines (scripts/check-function-length.mjs),
// and the checker itself finds the functions it should: no browser needed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fileURLToPath } from 'node:url';
import { functionLengths, longFunctions, MAX_LINES } from '../../scripts/check-function-length.mjs';

const WWW = fileURLToPath(new URL('../../www/', import.meta.url));

test(`no function in www/*.js is over ${MAX_LINES} lines`, () => {
  const long = longFunctions(WWW).map((f) => `www/${f.file}:${f.start} ${f.name} (${f.lines} lines)`);
  assert.deepEqual(long, []);
});

test('the checker measures declarations, methods and arrows from their first line to their closing brace', () => {
  const src = [
    'function outer(a) {', // 1
    '  const inner = (b) => {', // 2
    "    if (b) { return '}' + `${b}}` + /}/.source; }", // 3: braces in a string, a template and a regex
    '  };', // 4
    '  return inner;', // 5
    '}', // 6
    'class K {', // 7
    '  async method(x) {', // 8
    '    // a comment with a brace {', // 9
    '    return { x };', // 10: an object, not a function
    '  }', // 11
    '}', // 12
    'for (const x of []) { }', // 13: a block, not a function
  ].join('\n');
  const found = functionLengths(src).map(({ name, start, lines }) => ({ name, start, lines }));
  assert.deepEqual(found, [
    { name: 'inner', start: 2, lines: 3 },
    { name: 'outer', start: 1, lines: 6 },
    { name: 'method', start: 8, lines: 4 },
  ]);
});

test('the checker reports a function one line over the limit', () => {
  const body = Array.from({ length: MAX_LINES - 1 }, (_, i) => `  const v${i} = ${i};`);
  const src = ['function long() {', ...body, '}'].join('\n');
  assert.equal(functionLengths(src)[0].lines, MAX_LINES + 1);
});
