// The API contract: every answer the server tests received (logged by tests/server/support/answer_log.cpp into the
// directory given as the argument) must be what docs/openapi.json and docs/ws.schema.json describe, and every
// documented operation must have been exercised. Run by ctest (api_contract) after the server tests.
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { checkHttp, checkWs, checkFrame, exercised, failures, checked, documentedOperations, fail } from './api_contract.mjs';

const directory = process.argv[2];
let files = [];
try {
  files = readdirSync(directory).filter((f) => f.endsWith('.jsonl'));
} catch {
  // no directory: no answers, which fails below
}
for (const file of files) {
  for (const line of readFileSync(join(directory, file), 'utf8').split('\n')) {
    if (!line) continue;
    const entry = JSON.parse(line);
    if (entry.http) checkHttp(entry.http);
    else if (entry.ws) checkWs(entry.ws);
    else if (entry.ws_frame) checkFrame(entry.ws_frame);
  }
}

for (const operation of documentedOperations)
  if (!exercised.has(operation)) fail(operation, 'documented but never exercised by the server tests');
if (checked < 100) fail(directory, `only ${checked} answers logged: did the server tests run with NNM_API_ANSWERS?`);

if (failures.length > 0) {
  console.error(`api contract: ${failures.length} problem(s) in ${checked} answers:\n  ${failures.join('\n  ')}`);
  process.exit(1);
}
console.log(`api contract: ${checked} answers from ${files.length} test processes match docs/openapi.json and docs/ws.schema.json; ` +
  `all ${documentedOperations.length} documented operations exercised`);
