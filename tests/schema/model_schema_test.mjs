// docs/model.schema.json against the model files (issue 13): every shipped model file and every README example
// validates, broken variants do not (each for the expected reason), and the README table names every schema key.
// Usage: node tests/schema/model_schema_test.mjs   (ajv from web/node_modules: `npm ci` in web/)
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.join(root, 'web/package.json'));
const Ajv2020 = require('ajv/dist/2020.js').default;

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? `: ${detail}` : ''}`);
}

const schema = JSON.parse(fs.readFileSync(path.join(root, 'docs/model.schema.json'), 'utf8'));
const ajv = new Ajv2020({ allErrors: true, strict: true });
const validate = ajv.compile(schema);
const errorText = (errors) => (errors ?? []).map((e) => `${e.instancePath || '/'} ${e.message}`).join('; ');

// A model file as the server's registry tells one (server/app/model_registry.cpp): an object with urdf and joints.
function jsonFiles(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((entry) => {
    const full = path.join(dir, entry.name);
    if (entry.isDirectory()) return jsonFiles(full);
    return entry.name.endsWith('.json') ? [full] : [];
  });
}
const isModelFile = (json) => json !== null && typeof json === 'object' && !Array.isArray(json) && 'urdf' in json && 'joints' in json;
const modelFiles = [...jsonFiles(path.join(root, 'meshes')), ...jsonFiles(path.join(root, 'tests/fixtures'))]
  .map((file) => ({ file: path.relative(root, file), json: JSON.parse(fs.readFileSync(file, 'utf8')) }))
  .filter(({ json }) => isModelFile(json));

const found = modelFiles.map(({ file }) => file);
for (const expected of ['meshes/david_arm/david_arm.json', 'tests/fixtures/iiwa14_elastic.json', 'tests/fixtures/fsj_pendulum.json'])
  check(`model file found: ${expected}`, found.includes(expected), `found ${found.join(', ')}`);
check('no scenario is taken for a model file', !found.some((file) => file.includes('/scenarios/')), found.join(', '));
for (const { file, json } of modelFiles) check(`valid: ${file}`, validate(json), errorText(validate.errors));

// The README's "Model files" section: its json examples validate (a bare {"elastic": ...} fragment inside the David-like
// arm's model file, whose joints the per-joint example names), and its key table names every key of the schema.
const readme = fs.readFileSync(path.join(root, 'README.md'), 'utf8');
const section = readme.split('\n## Model files\n')[1]?.split('\n## ')[0] ?? '';
check('README has a "Model files" section', section.length > 0);
const base = modelFiles.find(({ file }) => file === 'meshes/david_arm/david_arm.json').json;
const examples = [...section.matchAll(/```json\n([\s\S]*?)```/g)].map((m) => JSON.parse(m[1]));
check('README has model examples', examples.length >= 3, `${examples.length} json blocks`);
examples.forEach((example, i) => {
  const model = isModelFile(example) ? example : { ...base, ...example };
  check(`README example ${i + 1} valid`, validate(model), errorText(validate.errors));
});

function schemaKeys(node, prefix) {
  return Object.entries(node.properties ?? {}).flatMap(([key, child]) => {
    const keyPath = prefix ? `${prefix}.${key}` : key;
    const itemized = Boolean(child.items?.properties); // an array of objects: its keys as presets[].name
    return [keyPath, ...schemaKeys(itemized ? child.items : child, itemized ? `${keyPath}[]` : keyPath)];
  });
}
const topKeys = schemaKeys(schema, '').filter((key) => !key.startsWith('elastic.'));
const elementKeys = ['linear', 'fsj', 'table', 'polynomial', 'none']
  .flatMap((kind) => schemaKeys(schema.$defs[kind], '').filter((key) => key !== 'type').map((key) => `${kind} ${key}`));
for (const key of topKeys) check(`README table names \`${key}\``, section.includes(`| \`${key}\``));
for (const entry of elementKeys) {
  const [kind, key] = entry.split(' ');
  check(`README names ${kind}'s \`${key}\``, new RegExp(`\\| \`${kind}\` \\|[^\\n]*\`${key.split('.').pop()}\``).test(section));
}

// What the reader accepts since issue 13 must validate too: the defaults left out, per-joint arrays and maps.
const minimal = { name: 'iiwa', urdf: 'iiwa14_no_collision.urdf', joints: ['iiwa_joint_1', 'iiwa_joint_2'],
  elastic: { default: { type: 'linear', k: [1000, 600] } } };
check('valid: a linear model with only name, urdf, joints, elastic', validate(minimal), errorText(validate.errors));
const mapped = { ...minimal, elastic: { default: { type: 'linear', k: { default: 600, iiwa_joint_1: 1000 } } },
  motor_inertia: { default: 0.1, iiwa_joint_1: 0.6 }, friction: { link: 0.1 }, motor_pd: { kp: [12000, 8000] },
  tcp: { link: 'iiwa_link_7' }, presets: [{ name: 'bent', q_eq_deg: [20, 40] }] };
check('valid: per-joint maps, partial friction, motor_pd and tcp, a preset without sigma', validate(mapped), errorText(validate.errors));

// Broken variants of david_arm.json: each must fail, and for the reason given (instancePath and keyword).
const david = modelFiles.find(({ file }) => file === 'meshes/david_arm/david_arm.json').json;
const fsj = david.elastic.default;
const broken = [
  ['missing required key elastic', ({ elastic, ...rest }) => rest, '', 'required'],
  ['missing fsj parameter x_max', (m) => ({ ...m, elastic: { default: { ...fsj, x_max: undefined } } }), '/elastic/default', 'required'],
  ['tcp.xyz of two numbers', (m) => ({ ...m, tcp: { name: 'palm', link: 'forearm_link', xyz: [0, 0] } }), '/tcp/xyz', 'minItems'],
  ['a per-joint map with a string', (m) => ({ ...m, motor_inertia: { default: 0.3, elbow: 'heavy' } }), '/motor_inertia', 'oneOf'],
  ['a per-joint fsj parameter array holding zero', (m) => ({ ...m, elastic: { default: { ...fsj, R: [2.52e6, 0, 2.52e6, 2.52e6] } } }),
    '/elastic/default/R', 'oneOf'],
  ['unknown top-level key $schema (the reader refuses it)', (m) => ({ $schema: '../../docs/model.schema.json', ...m }), '', 'additionalProperties'],
  ['unknown key in an fsj element', (m) => ({ ...m, elastic: { default: { ...fsj, k: 100 } } }), '/elastic/default', 'additionalProperties'],
  ['unknown key in a preset', (m) => ({ ...m, presets: [{ ...m.presets[0], theta_deg: [0, 0, 0, 0] }] }), '/presets/0', 'additionalProperties'],
  ['unknown element type', (m) => ({ ...m, elastic: { default: { type: 'spline' } } }), '/elastic/default/type', 'enum'],
  ['elastic as an array', (m) => ({ ...m, elastic: [fsj, fsj, fsj, fsj] }), '/elastic', 'type'],
  ['motor_inertia as a string', (m) => ({ ...m, motor_inertia: '0.3' }), '/motor_inertia', 'oneOf'],
  ['gravity with two entries', (m) => ({ ...m, gravity: [0, -9.81] }), '/gravity', 'minItems'],
  ['zero kp', (m) => ({ ...m, motor_pd: { kp: 0, kd: 100 } }), '/motor_pd/kp', 'oneOf'],
  ['negative link friction', (m) => ({ ...m, friction: { motor: 1, link: -0.1 } }), '/friction/link', 'oneOf'],
  ['linear k as a string', (m) => ({ ...m, elastic: { default: { type: 'linear', k: '1000' } } }), '/elastic/default/k', 'oneOf'],
  ['table point of three numbers', (m) => ({ ...m, elastic: { default: { type: 'table', rows: [{ sigma_deg: 0, points: [[-0.1, -10, 0], [0.1, 10]] }] } } }),
    '/elastic/default/rows/0/points/0', 'maxItems'],
  ['table deflection beyond a turn', (m) => ({ ...m, elastic: { default: { type: 'table', rows: [{ sigma_deg: 0, points: [[-7, -10], [0.1, 10]] }] } } }),
    '/elastic/default/rows/0/points/0/0', 'minimum'],
  ['polynomial range beyond a turn', (m) => ({ ...m, elastic: { default: { type: 'polynomial', coefficients: [0, 10], range: [-1, 7] } } }),
    '/elastic/default/range/1', 'maximum'],
  ['empty joints', (m) => ({ ...m, joints: [] }), '/joints', 'minItems'],
];
for (const [name, change, instancePath, keyword] of broken) {
  const model = JSON.parse(JSON.stringify(change(structuredClone(david)))); // drops the undefined members
  const ok = !validate(model) && validate.errors.some((e) => e.instancePath === instancePath && e.keyword === keyword);
  check(`refused: ${name}`, ok, ok ? '' : `expected ${keyword} at '${instancePath}', got: ${errorText(validate.errors) || 'valid'}`);
}

console.log(`model_schema: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
