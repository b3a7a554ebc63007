// For tests/integration/cli_view_state.rs: what www/state.js makes of view states.
// Reads a JSON array of states (argv[2]) and prints, for each,
// {query: toQuery(s), config: toConfig(s), back: normalize(fromQuery(toQuery(s)).partial)}.
import { readFileSync } from 'node:fs';
import { toQuery, fromQuery, toConfig, normalize } from '../www/state.js';

const states = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const out = states.map((s) => {
  const query = toQuery(s);
  return { query, config: toConfig(s), back: normalize(fromQuery(query).partial) };
});
process.stdout.write(JSON.stringify(out));
