// Browser test of the dashboard (issue 6): Debian's chromium driven by playwright-core against `nnm serve` on a free port.
// Usage: node tests/web/dashboard_test.mjs --nnm PATH/TO/nnm --out DIR   (screenshots go to DIR)
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const argv = process.argv.slice(2);
const option = (name) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : undefined; };
const nnm = option('--nnm');
const outDir = path.resolve(option('--out') ?? path.join(root, 'build/web-screenshots'));
const CHROMIUM = '/usr/bin/chromium';
if (!nnm) { console.error('usage: dashboard_test.mjs --nnm PATH --out DIR'); process.exit(2); }
if (!fs.existsSync(CHROMIUM)) { console.error(`${CHROMIUM} is missing: apt-get install chromium`); process.exit(1); }
const require = createRequire(path.join(root, 'web/package.json'));
const { chromium } = require('playwright-core'); // installed by `npm ci` in web/
fs.mkdirSync(outDir, { recursive: true });

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? `: ${detail}` : ''}`);
}

// `nnm serve --port 0` with a fresh data directory; resolves with the URL it prints.
function startServer(dataDir) {
  const server = spawn(nnm, ['serve', '--port', '0', '--data', dataDir, '--models', path.join(root, 'meshes'), '--web', path.join(root, 'web')],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  const url = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`nnm serve printed no URL in 30 s:\n${log}`)), 30000);
    const read = (chunk) => {
      log += chunk;
      const m = log.match(/listening on (http:\/\/\S+)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    };
    server.stdout.on('data', read);
    server.stderr.on('data', read);
    server.on('exit', (code) => reject(new Error(`nnm serve exited with ${code}:\n${log}`)));
  });
  return { server, url, log: () => log };
}

// Luminance mean and variance of a PNG, or the fraction of pixels whose luminance differs by more than 8 grey levels
// between two, computed in the page's own canvas.
async function imageStats(page, pngA, pngB = null) {
  return page.evaluate(async ([a, b]) => {
    const pixels = async (b64) => {
      const bitmap = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const g = canvas.getContext('2d');
      g.drawImage(bitmap, 0, 0);
      const d = g.getImageData(0, 0, bitmap.width, bitmap.height).data, lum = new Float64Array(d.length / 4);
      for (let i = 0; i < lum.length; ++i) lum[i] = 0.299 * d[4 * i] + 0.587 * d[4 * i + 1] + 0.114 * d[4 * i + 2];
      return lum;
    };
    const x = await pixels(a);
    if (!b) {
      const mean = x.reduce((s, v) => s + v, 0) / x.length;
      return { mean, variance: x.reduce((s, v) => s + (v - mean) ** 2, 0) / x.length };
    }
    const y = await pixels(b);
    let changed = 0;
    for (let i = 0; i < x.length; ++i) if (Math.abs(x[i] - y[i]) > 8) ++changed;
    return { changedFraction: changed / x.length };
  }, [pngA.toString('base64'), pngB ? pngB.toString('base64') : null]);
}

// The 3D view's pixels (a clip of a page screenshot: much faster than an element screenshot under SwiftShader).
async function viewShot(page, mask = []) {
  const box = await page.locator('#arm-view canvas').boundingBox();
  return page.screenshot({ clip: box, mask });
}

const points = (page, id) => page.$eval(`#${id}`, (el) => Number(el.dataset.points ?? 0));
const shot = (page, name) => page.screenshot({ path: path.join(outDir, `${name}.png`) });

const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'nnm-web-test-'));
const { server, url, log } = startServer(dataDir);
let browser;
try {
  const base = await url;
  // playwright gives every launch a fresh temporary profile (its own --user-data-dir)
  browser = await chromium.launch({
    executablePath: CHROMIUM, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));

  // 1. loads with no console error; the 3D view is not blank
  await page.goto(base);
  await page.waitForSelector('body[data-ready=true]', { timeout: 30000 });
  await page.waitForTimeout(800); // a few rendered frames with every mesh in place
  check('page loads without console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
  const loaded = await imageStats(page, await viewShot(page));
  // a blank WebGL canvas is one colour (variance 0); the arm, grid and shading give hundreds of grey levels squared
  check('3D view is not blank', loaded.variance > 50, `luminance variance ${loaded.variance.toFixed(1)}`);
  await shot(page, '1_loaded');

  // 2. candidate 1 + Compute fills the generator and frequency plots; the progress bar reaches 100 %
  await page.selectOption('#setup', 'candidate 1');
  await page.fill('#max-points', '20');
  await page.click('#compute');
  await page.waitForFunction(() => document.querySelector('#modes-percent').textContent === '100 %'
    && !document.querySelector('#compute').disabled, null, { timeout: 300000 });
  const progress = await page.$eval('#modes-progress', (el) => el.value);
  check('modes progress bar reaches 100 %', progress === 1, `progress ${progress}`);
  const generatorPoints = await points(page, 'plot-generator'), frequencyPoints = await points(page, 'plot-frequency');
  check('generator plot has points', generatorPoints > 0, `${generatorPoints} points`);
  check('frequency plot has points', frequencyPoints > 0, `${frequencyPoints} points`);
  const boxes = await page.$eval('#plot-generator', (el) => el.dataset.boxes);
  check('generator plot draws the joint-limit and deflection-bound boxes',
    boxes.includes('joint limits') && boxes.includes('deflection bounds'), `boxes: ${boxes}`);
  check('no console errors while computing modes', consoleErrors.length === 0, consoleErrors.join(' | '));
  await page.waitForTimeout(500);
  await shot(page, '2_modes_candidate_1');

  // 3. Energy Pumping streams: the energy plot grows and the arm moves
  await page.click('#tab-simulate');
  await page.selectOption('#controller', 'energy_pumping');
  await page.selectOption('#sim-initial', 'on_generator'); // released on the mode: it swings from the first frame
  await page.fill('#duration', '20'); // long enough to outlast slow screenshots on a busy machine
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#plot-energy').dataset.points) > 5, null, { timeout: 120000 });
  const mask = [page.locator('#view-caption')];
  const early = await points(page, 'plot-energy');
  const poseA = await viewShot(page, mask);
  await page.waitForTimeout(300);
  const poseB = await viewShot(page, mask);
  const later = await points(page, 'plot-energy');
  const stillRunning = await page.$eval('#run', (el) => el.disabled);
  await shot(page, '3_energy_pumping_running');
  check('both pose screenshots were taken while the run streamed', stillRunning);
  check('energy plot grows while the simulation runs', later > early, `${early} -> ${later} points`);
  const moved = await imageStats(page, poseA, poseB);
  // SwiftShader renders a still scene to identical pixels (0 changed); the swinging arm and its trail change at
  // least a few thousand of the view's ~400k pixels: 0.1 % is far above noise and far below any real swing
  check('arm pose changes between two screenshots', moved.changedFraction > 1e-3,
    `${(100 * moved.changedFraction).toFixed(2)} % of the view's pixels changed`);
  await page.waitForFunction(() => document.querySelector('#sim-percent').textContent === '100 %'
    && !document.querySelector('#run').disabled, null, { timeout: 300000 });
  check('no console errors while simulating', consoleErrors.length === 0, consoleErrors.join(' | '));
  await shot(page, '4_energy_pumping_done');

  // 4. sigma out of range: the server's message appears beside the sigma field
  await page.click('#tab-modes');
  await page.selectOption('#setup', '__custom__');
  await page.fill('#sigma', '12');
  const answer = page.waitForResponse((r) => r.url().endsWith('/api/modes') && r.request().method() === 'POST');
  await page.click('#compute');
  const response = await answer;
  const error = (await response.json()).error;
  check('server rejects sigma = 12 deg', response.status() === 422 && error?.field?.startsWith('sigma_deg'),
    `${response.status()} ${JSON.stringify(error)}`);
  const beside = page.locator('#sigma-one-row + .field-error');
  await beside.waitFor({ timeout: 10000 }).catch(() => {});
  const shown = (await beside.count()) ? await beside.textContent() : '(nothing beside the field)';
  check('the server message is shown beside the sigma field', shown === error?.message, `shown "${shown}"`);
  // the only console error allowed now is the browser's own report of that 422 answer
  const unexpected = consoleErrors.filter((e) => !/status of 422/.test(e));
  check('no other console errors', unexpected.length === 0, unexpected.join(' | '));
  await shot(page, '5_sigma_out_of_range');
} catch (error) {
  check('test ran to the end', false, `${error.stack}\n--- nnm serve output ---\n${log()}`);
} finally {
  await browser?.close();
  server.kill('SIGTERM');
  fs.rmSync(dataDir, { recursive: true, force: true });
}
console.log(`screenshots in ${outDir}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
