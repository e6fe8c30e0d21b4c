// The API contract as code: checks one HTTP answer, WebSocket message or pose frame against docs/openapi.json and
// docs/ws.schema.json. Used by api_contract_test.mjs (the server tests' logged answers) and the browser test.
import { readFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { createRequire } from 'node:module';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const require = createRequire(join(root, 'web', 'package.json'));
const Ajv2020 = require('ajv/dist/2020').default;

const openapi = JSON.parse(readFileSync(join(root, 'docs', 'openapi.json'), 'utf8'));
const wsSchema = JSON.parse(readFileSync(join(root, 'docs', 'ws.schema.json'), 'utf8'));
// strict off: the OpenAPI document's own keywords (openapi, paths, ...) sit beside its schemas.
const ajv = new Ajv2020({ strict: false, allErrors: true });
ajv.addSchema({ ...openapi, $id: 'openapi.json' });
ajv.addSchema({ ...wsSchema, $id: 'ws.schema.json' });
const validator = (ref) => ajv.getSchema(ref);
const errorSchema = validator('openapi.json#/components/schemas/Error');

// Routes the server tests serve from their own test routers, not part of the API.
const testOnlyRoutes = new Set(['/api/echo']);

// Path templates to regular expressions; a literal suffix (`{id}.csv`) or a catch-all last parameter (`{path}`).
const operations = Object.entries(openapi.paths).map(([template, item]) => {
  const pattern = template.replace(/[.]/g, '\\.').replace(/\{path\}/g, '.+').replace(/\{[a-z]+\}/g, '[^/]+');
  return { template, item, regex: new RegExp(`^${pattern}$`) };
}).sort((a, b) => b.template.length - a.template.length);  // the most specific template first

export const exercised = new Set();
export const failures = [];
export let checked = 0;

export function fail(where, what) {
  if (failures.length < 40) failures.push(`${where}: ${what}`);
  else if (failures.length === 40) failures.push('... (more)');
}

function schemaErrors(validate, value) {
  return validate(value) ? null : ajv.errorsText(validate.errors, { separator: '; ' });
}

// answer: {method, target, status, content_type, body (parsed JSON or null), body_bytes}.
export function checkHttp(answer) {
  const path = answer.target.split('?')[0];
  const where = `${answer.method} ${answer.target} -> ${answer.status}`;
  const method = answer.method === 'HEAD' ? 'get' : answer.method.toLowerCase();
  const operation = operations.find((o) => o.regex.test(path));
  const spec = operation?.item[method];
  const documented = spec?.responses?.[String(answer.status)];
  if (answer.status >= 400) {
    // Every path may answer the errors of docs/api.md; their body is always the Error object.
    if (answer.method !== 'HEAD' && answer.body_bytes > 0) {
      const problem = schemaErrors(errorSchema, answer.body);
      if (problem) fail(where, `error body: ${problem}`);
    }
  } else if (testOnlyRoutes.has(path) || !path.startsWith('/api/')) {
    return;  // a test route or a static file of the dashboard
  } else if (!documented) {
    fail(where, 'a success the OpenAPI document does not describe');
    return;
  } else if (answer.method !== 'HEAD') {
    const [type, media] = Object.entries(documented.content ?? {})[0] ?? [];
    if (type && !answer.content_type.startsWith(type.split(';')[0])) fail(where, `content type ${answer.content_type}, documented ${type}`);
    if (type === 'application/json') {
      const problem = schemaErrors(responseValidator(operation.template, method, answer.status), answer.body);
      if (problem) fail(where, problem);
    }
    if (media === undefined && answer.body_bytes > 0) fail(where, 'a body where none is documented');
  }
  if (spec) exercised.add(`${method} ${operation.template}`);
  checked += 1;
}

const responseValidators = new Map();
function responseValidator(template, method, status) {
  const ref = `openapi.json#/paths/${pointer(template)}/${method}/responses/${status}/content/application~1json/schema`;
  if (!responseValidators.has(ref)) responseValidators.set(ref, ajv.compile({ $ref: ref }));
  return responseValidators.get(ref);
}

function pointer(template) {
  return template.replace(/~/g, '~0').replace(/\//g, '~1').replace(/\{/g, '%7B').replace(/\}/g, '%7D');
}

const typeBytes = { uint16: 2, uint32: 4, float32: 4 };
function frameBytes(joints) {
  return wsSchema['x-pose-frame'].fields.reduce(
    (sum, f) => sum + typeBytes[f.type] * (f.count === 'n' ? joints : Number(f.count)), 0);
}

const serverMessage = validator('ws.schema.json#/$defs/ServerMessage');
const frameHeader = validator('ws.schema.json#/$defs/PoseFrameHeader');
export function checkWs(message) {
  const problem = schemaErrors(serverMessage, message);
  if (problem) fail(`ws ${JSON.stringify(message).slice(0, 120)}`, problem);
  checked += 1;
}
export function checkFrame(frame) {
  const problem = schemaErrors(frameHeader, frame);
  if (problem) fail('ws frame', problem);
  if (frame.bytes !== frameBytes(frame.joints)) fail('ws frame', `${frame.bytes} bytes for ${frame.joints} joints, layout says ${frameBytes(frame.joints)}`);
  checked += 1;
}


export const documentedOperations = Object.entries(openapi.paths).flatMap(([template, item]) =>
  Object.keys(item).map((method) => `${method} ${template}`));
