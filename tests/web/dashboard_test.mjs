// Browser test of the dashboard (issues 6 and 12): Debian's chromium driven by playwright-core against `nnm serve` on a
// free port.
// Usage: node tests/web/dashboard_test.mjs --nnm PATH/TO/nnm --out DIR   (screenshots go to DIR)
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import * as contract from '../schema/api_contract.mjs';
import { branchSteps } from './branch_steps.mjs';
import { designSteps } from './design_steps.mjs';
import { robotsSteps } from './robots_steps.mjs';
import { studySteps } from './study_steps.mjs';
import { strikeSteps } from './strike_steps.mjs';
import { uploadSteps } from './upload_steps.mjs';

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
const answerChecks = [];  // one promise per API answer the page received (checkAnswer)
function check(name, ok, detail = '') {
  if (ok) ++passed; else ++failed;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? `: ${detail}` : ''}`);
}

// One answer of the server, as the API contract reads it; answers whose body the browser no longer has are skipped.
async function checkAnswer(response) {
  const url = new URL(response.url());
  if (!url.pathname.startsWith('/api/')) return;
  const method = response.request().method();
  const contentType = response.headers()['content-type'] ?? '';
  let bytes;
  try { bytes = await response.body(); } catch { return; }
  let body = null;
  if (contentType.startsWith('application/json') && method !== 'HEAD') {
    try { body = JSON.parse(bytes.toString('utf8')); } catch { body = '<not JSON>'; }
  }
  contract.checkHttp({ method, target: url.pathname + url.search, status: response.status(), content_type: contentType,
    body, body_bytes: bytes.length });
}

function checkWsFrame(payload) {
  if (typeof payload === 'string') { contract.checkWs(JSON.parse(payload)); return; }
  const frame = Buffer.from(payload);
  contract.checkFrame({ bytes: frame.length, magic: frame.readUInt32LE(0), version: frame.readUInt16LE(4), joints: frame.readUInt16LE(6) });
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

// Pixels of a PNG in the palm trail's orange (arm_view.js: 0xffb347) and, for a border strip `edge` px wide, the
// brightest luminance there (text of a clipped label is bright; the view's background and cube lines are not).
async function pixelCensus(page, png, edge = 0) {
  return page.evaluate(async ([b64, strip]) => {
    const bitmap = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const g = canvas.getContext('2d');
    g.drawImage(bitmap, 0, 0);
    const { width, height } = bitmap, d = g.getImageData(0, 0, width, height).data;
    let trail = 0, edgeMax = 0;
    for (let y = 0; y < height; ++y) {
      for (let x = 0; x < width; ++x) {
        const i = 4 * (y * width + x), [r, gr, b] = [d[i], d[i + 1], d[i + 2]];
        if (r > 200 && gr > 130 && gr < 215 && b < 130) ++trail;
        if (x < strip || y < strip || x >= width - strip || y >= height - strip) edgeMax = Math.max(edgeMax, 0.299 * r + 0.587 * gr + 0.114 * b);
      }
    }
    return { trail, edgeMax };
  }, [png.toString('base64'), edge]);
}

// The 3D view's pixels (a clip of a page screenshot: much faster than an element screenshot under SwiftShader).
async function viewShot(page, mask = []) {
  const box = await page.locator('#arm-view canvas').boundingBox();
  return page.screenshot({ clip: box, mask });
}

// How much of the view changed between a shot and up to four later ones (the first that changes more than 0.1 %): on
// a busy machine two shots can land at the same phase of the swing (once 0.06 %, once 0.07 % changed), which says
// nothing about whether the arm moves; a still arm stays below it in every shot.
async function swingChange(page, mask) {
  const first = await viewShot(page, mask);
  let moved = { changedFraction: 0 };
  for (let shots = 0; shots < 4 && moved.changedFraction <= 1e-3; ++shots) {
    await page.waitForTimeout(170 + 60 * shots);
    moved = await imageStats(page, first, await viewShot(page, mask));
  }
  return moved;
}

const points = (page, id) => page.$eval(`#${id}`, (el) => Number(el.dataset.points ?? 0));
const shot = (page, name) => page.screenshot({ path: path.join(outDir, `${name}.png`) });
const text = (page, selector) => page.$eval(selector, (el) => el.textContent);
// Two animation frames: the page has laid out and drawn what the last action changed.
const nextFrames = (page) => page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));

// Names shown cut (issue 12): a label wider than its box, a menu whose chosen option is wider than its room.
const cutNames = (page, selector) => page.$$eval(selector, (elements) => elements.filter((el) => {
  if (el.tagName !== 'SELECT') return el.scrollWidth > el.clientWidth;
  const g = document.createElement('canvas').getContext('2d'), style = getComputedStyle(el);
  g.font = `${style.fontSize} ${style.fontFamily}`;
  return g.measureText(el.selectedOptions[0].text).width > el.clientWidth - 24; // 24 px: padding and arrow
}).map((el) => (el.tagName === 'SELECT' ? el.selectedOptions[0].text : el.textContent)));

// Issue 12.7: the page fits the window (no horizontal scroll bar) and the given button is inside it without scrolling.
async function checkFits(page, buttonId, size) {
  const fit = await page.evaluate((id) => {
    const box = document.getElementById(id).getBoundingClientRect();
    const hit = document.elementFromPoint(box.left + box.width / 2, box.top + box.height / 2);
    return { overflow: document.documentElement.scrollWidth - window.innerWidth, bottom: box.bottom, height: window.innerHeight,
      onTop: hit?.id === id || hit?.closest(`#${id}`) !== null };
  }, buttonId);
  check(`${size}: no horizontal overflow`, fit.overflow <= 0, `page ${fit.overflow} px wider than the window`);
  check(`${size}: #${buttonId} visible without scrolling`, fit.bottom <= fit.height && fit.onTop,
    `bottom ${fit.bottom.toFixed(0)} of ${fit.height} px, on top: ${fit.onTop}`);
}

// Every POST the page sends to path (issue 12.1: a bad number must send none).
function countPosts(page, suffix) {
  const counter = { n: 0 };
  page.on('request', (r) => { if (r.method() === 'POST' && r.url().endsWith(suffix)) ++counter.n; });
  return counter;
}

// Drags a range input from one fraction of its width to another in small steps, as a hand would; resolves with
// counter() read just before the button is let go.
async function dragSlider(page, selector, from, to, counter) {
  const box = await page.locator(selector).boundingBox();
  const at = (f) => page.mouse.move(box.x + box.width * f, box.y + box.height / 2);
  await at(from);
  await page.mouse.down();
  for (let i = 1; i <= 12; ++i) {
    await at(from + ((to - from) * i) / 12);
    await page.waitForTimeout(60); // the page's timers run between moves, as between a hand's
  }
  const beforeRelease = counter();
  await page.mouse.up();
  return beforeRelease;
}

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
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const modesPosts = countPosts(page, '/api/modes');
  // the unsubscribe messages the page sends on its WebSocket, with the time of each
  const socket = { unsubscribes: [] };
  page.on('websocket', (ws) => {
    ws.on('framesent', (f) => { if (typeof f.payload === 'string' && f.payload.includes('"unsubscribe"')) socket.unsubscribes.push(Date.now()); });
    ws.on('framereceived', (f) => checkWsFrame(f.payload));
  });
  // Every API answer the page receives is checked against docs/openapi.json (tests/schema/api_contract.mjs).
  page.on('response', (r) => answerChecks.push(checkAnswer(r)));
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));

  // 1. loads with no console error; the 3D view is not blank
  await page.goto(base);
  await page.waitForSelector('body[data-ready=true]', { timeout: 30000 });
  await nextFrames(page); // the meshes are in place before data-ready: the view has drawn them once this returns
  check('page loads without console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
  const loaded = await imageStats(page, await viewShot(page));
  // a blank WebGL canvas is one colour (variance 0); the arm, grid and shading give hundreds of grey levels squared
  check('3D view is not blank', loaded.variance > 50, `luminance variance ${loaded.variance.toFixed(1)}`);
  await shot(page, '1_loaded');
  await checkFits(page, 'compute', '1280x720');
  const cutModel = await cutNames(page, '#model');
  check('the model menu shows the whole model name', cutModel.length === 0, JSON.stringify(cutModel));

  // 12.1: "8e" in sigma leaves the input's value empty; it must not be sent as 0, and the field says why
  await page.selectOption('#setup', '__custom__');
  await page.fill('#sigma', '');
  await page.focus('#sigma');
  await page.keyboard.type('8e');
  const postsBefore = modesPosts.n;
  await page.click('#compute');
  // the page refuses before any request: once it says so, every POST of that click would have been counted
  await page.waitForFunction(() => /^not sent/.test(document.querySelector('#modes-message').textContent), null, { timeout: 10000 });
  check('"8e" in sigma sends no request', modesPosts.n === postsBefore, `${modesPosts.n - postsBefore} POST /api/modes`);
  const sigmaNote = await page.locator('#sigma-one-row + .field-error').textContent().catch(() => '(nothing beside the field)');
  check('the sigma field says why', /not a number/.test(sigmaNote), `shown "${sigmaNote}"`);
  await shot(page, '1a_bad_number');

  // 12.5: elbow (joint 4) at 200 deg: the error marks the elbow's input, beside the grid, and no other
  await page.fill('#sigma', '5');
  await page.fill('#q_eq_deg-3', '200');
  const eqAnswer = page.waitForResponse((r) => r.url().endsWith('/api/modes') && r.request().method() === 'POST');
  await page.click('#compute');
  const eqError = (await (await eqAnswer).json()).error;
  await page.waitForSelector('#eq-values + .field-error', { timeout: 30000 }).catch(() => {});
  const marked = await page.$$eval('#eq-values input[aria-invalid=true]', (els) => els.map((el) => el.id));
  const eqNote = await page.locator('#eq-values + .field-error').textContent().catch(() => '(no note after the grid)');
  check('an elbow error marks the elbow input only', marked.length === 1 && marked[0] === 'q_eq_deg-3',
    `server field ${eqError?.field ?? '(the job failed: see the note)'}, marked ${JSON.stringify(marked)}`);
  check('the note is beside the grid and names the joint', eqNote.includes('elbow'), `shown "${eqNote}"`);
  const gridSplit = await page.$$eval('#eq-values > .field-error', (els) => els.length);
  check('the joint grid is not split by the note', gridSplit === 0);
  await shot(page, '1b_elbow_error');
  // the server refuses the elbow at once (422): the browser's own report of that answer is expected, not counted later
  consoleErrors.splice(0, consoleErrors.length, ...consoleErrors.filter((e) => !/status of 422/.test(e)));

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
  const modesTag = await text(page, '#modes-result');
  check('the modes result says which job and setup it is', /job \d+:.*candidate 1/.test(modesTag), `"${modesTag}"`);
  await nextFrames(page);
  await shot(page, '2_modes_candidate_1');

  // 12.10: the eigenmanifold has a colour legend for energy; its axis labels stay inside its view when it is turned;
  // following the palm zooms on its motion (at the whole arm's distance the trail was a 10 px tick)
  const legend = await page.$eval('#energy-legend', (el) => ({ hidden: el.hidden, text: el.textContent }));
  check('the eigenmanifold shows a colour legend of the energy', !legend.hidden && /\d.*J/.test(legend.text), JSON.stringify(legend));
  const manifold = await page.locator('#manifold-view canvas').boundingBox();
  await page.mouse.move(manifold.x + manifold.width * 0.5, manifold.y + manifold.height * 0.5);
  await page.mouse.down();
  await page.mouse.move(manifold.x + manifold.width * 0.85, manifold.y + manifold.height * 0.3, { steps: 8 });
  await page.mouse.up();
  await page.waitForTimeout(500); // the controls' damping settles
  const turned = await pixelCensus(page, await page.screenshot({ clip: manifold }), 3);
  check('turned, the eigenmanifold keeps its axis labels inside its view', turned.edgeMax < 150, `brightest border pixel ${turned.edgeMax.toFixed(0)}`);
  await page.waitForTimeout(1500); // the player draws a trail of the swinging palm
  const whole = await pixelCensus(page, await viewShot(page));
  await page.check('#follow-palm');
  await page.waitForTimeout(1500); // the camera eases onto the palm
  const followed = await pixelCensus(page, await viewShot(page));
  check('following the palm shows its trail larger', followed.trail > 2 * Math.max(whole.trail, 1), `${whole.trail} -> ${followed.trail} trail pixels`);
  await shot(page, '2c_follow_palm');
  await page.uncheck('#follow-palm');

  // 12.4: another model: no plot or summary of the old result stays; back on the arm, the cached result returns
  const otherModel = await page.$$eval('#model option', (os) => os.map((o) => o.value).find((v) => v !== 'david_arm'));
  check('the server offers a second model to switch to', otherModel !== undefined);
  if (otherModel) {
    await page.selectOption('#model', otherModel);
    await page.waitForFunction(() => document.querySelector('#plot-generator').dataset.points === '0', null, { timeout: 30000 }).catch(() => {});
    const left = { plot: await points(page, 'plot-generator'), summary: await page.$$eval('#modes-summary tr', (r) => r.length),
      tag: await text(page, '#modes-result') };
    check('after switching model no old result is shown', left.plot === 0 && left.summary === 0 && left.tag === '', JSON.stringify(left));
    await page.selectOption('#model', 'david_arm');
    await page.waitForFunction(() => document.querySelector('#setup').value === 'candidate 1', null, { timeout: 30000 });
    await page.fill('#max-points', '20');
    await page.click('#compute');
    await page.waitForFunction(() => document.querySelector('#modes-percent').textContent === '100 %'
      && !document.querySelector('#compute').disabled, null, { timeout: 300000 });
  }
  // 12.10: the velocity axis a user chose stays when another generator is picked; a click far from every point
  // still picks the nearest one
  const kChoice = await page.$$eval('#manifold-k option', (os) => os.at(-2).value);
  await page.selectOption('#manifold-k', kChoice);
  const generators = await page.$$eval('#play-generator option', (os) => os.map((o) => o.value));
  await page.selectOption('#play-generator', generators.at(-1));
  check('picking another generator keeps the chosen velocity axis', (await page.$eval('#manifold-k', (el) => el.value)) === kChoice);
  const before = await page.$eval('#play-energy', (el) => el.value);
  const box = await page.locator('#plot-frequency').boundingBox();
  await page.mouse.click(box.x + box.width - 20, box.y + box.height - 45); // the plot's lower right: no point there
  const after = await page.$eval('#play-energy', (el) => el.value);
  const title = await page.$eval('#plot-frequency', (el) => el.title);
  check('a click picks the nearest point even off the points', after !== before || (await page.$eval('#play-generator', (el) => el.value)) !== generators.at(-1),
    `energy slider ${before} -> ${after}`);
  check('hovering a plot reads out the nearest point', /energy E \[J\] [\d.]+, frequency \[Hz\] [\d.]+/.test(title), `"${title}"`);
  await page.selectOption('#play-generator', generators[0]);
  await page.selectOption('#setup', 'candidate 2');
  const stale = await page.$eval('#modes-result', (el) => el.classList.contains('stale') && /changed/.test(el.textContent));
  check('a result of another setup than the form\'s is marked so', stale);
  await page.selectOption('#setup', 'candidate 1');

  // Issue 12, live linear modes: moving a slider sends light requests (POST /api/linear_modes, never a job) while it
  // moves; the table shows the endpoint's answer for the form's numbers, the newest one only; the arm goes to the
  // equilibrium; letting go offers Compute
  const linearPosts = countPosts(page, '/api/linear_modes');
  const jobCount = async () => (await (await fetch(new URL('/api/jobs?limit=100', base))).json()).jobs.length;
  const jobsBeforeLive = await jobCount(), modesPostsBeforeLive = modesPosts.n;
  const liveSettled = (timeout = 30000) => page.waitForFunction(() => document.querySelector('#live-modes').dataset.pending === 'false', null, { timeout });
  const liveFrequencies = () => page.$$eval('#live-modes tbody .live-f', (cells) => cells.map((c) => c.textContent));
  await liveSettled();
  const frequenciesBefore = await liveFrequencies();
  // the drag's first answer is held back until the later ones are on screen: it must not replace them when it comes
  let releaseHeld, heldAnswer = null;
  const held = new Promise((resolve) => { releaseHeld = resolve; });
  await page.route('**/api/linear_modes', async (route) => {
    if (heldAnswer) return route.continue();
    heldAnswer = {};
    const response = await route.fetch();
    heldAnswer = await response.json();
    await held;
    await route.fulfill({ response }).catch(() => {}); // the page may be gone when the test fails early
  });
  const sentWhileMoving = await dragSlider(page, '#live-sigma', 0.5, 0.85, () => linearPosts.n);
  await liveSettled(10000).catch(() => {}); // settles unless the held answer is the only one (checked below)
  releaseHeld();
  await page.waitForTimeout(500); // the held answer arrives (and must be dropped)
  await liveSettled();
  check('a moving slider sends linear-modes requests before it is let go', sentWhileMoving >= 2, `${sentWhileMoving} requests while moving`);
  check('moving the sliders starts no job', modesPosts.n === modesPostsBeforeLive && (await jobCount()) === jobsBeforeLive,
    `${modesPosts.n - modesPostsBeforeLive} POST /api/modes, ${(await jobCount()) - jobsBeforeLive} new jobs`);
  const formNumbers = () => page.evaluate(() => ({ sigma: document.querySelector('#sigma').value, slider: document.querySelector('#live-sigma').value,
    q_eq: [...document.querySelectorAll('#eq-values input')].map((i) => Number(i.value)) }));
  const numbers = await formNumbers();
  check('the sigma slider and field agree', numbers.sigma === numbers.slider && Number(numbers.sigma) > 5, JSON.stringify(numbers));
  // the endpoint asked here, for the numbers in the form's fields
  const answerFor = async (form) => (await (await fetch(new URL('/api/linear_modes', base), { method: 'POST', headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ model: 'david_arm', sigma_deg: Number(form.sigma), q_eq_deg: form.q_eq }) })).json());
  const expected = (await answerFor(numbers)).linear_modes?.map((m) => m.frequency_hz.toFixed(3));
  const frequenciesAfter = await liveFrequencies();
  check('the linear frequencies change with sigma', frequenciesAfter.length === 4 && frequenciesAfter[0] !== frequenciesBefore[0],
    `${frequenciesBefore.join(' ')} -> ${frequenciesAfter.join(' ')} Hz`);
  check('the frequencies shown are the endpoint\'s for the form\'s numbers', JSON.stringify(frequenciesAfter) === JSON.stringify(expected),
    `shown ${frequenciesAfter.join(' ')}, endpoint ${expected?.join(' ')}`);
  const heldFrequencies = heldAnswer?.linear_modes?.map((m) => m.frequency_hz.toFixed(3));
  check('an older answer arriving last is not shown', heldFrequencies !== undefined && JSON.stringify(heldFrequencies) !== JSON.stringify(frequenciesAfter),
    `held back ${heldFrequencies?.join(' ')}`);
  await page.unroute('**/api/linear_modes');
  const liveMask = [page.locator('#view-caption')];
  await nextFrames(page);
  const poseBefore = await viewShot(page, liveMask);
  await dragSlider(page, '#live-q_eq_deg-3', 0.6, 0.35, () => 0);
  await liveSettled();
  await nextFrames(page);
  const poseAfter = await viewShot(page, liveMask);
  const elbow = await page.evaluate(() => ({ field: document.querySelector('#q_eq_deg-3').value, slider: document.querySelector('#live-q_eq_deg-3').value,
    caption: document.querySelector('#view-caption').textContent }));
  const poseMoved = await imageStats(page, poseBefore, poseAfter);
  // the same bound as for the swinging arm: a moved forearm changes thousands of the view's pixels, a still one none
  check('the arm moves to the new equilibrium', poseMoved.changedFraction > 1e-3 && elbow.caption.includes(`/${elbow.field} deg`),
    `${(100 * poseMoved.changedFraction).toFixed(2)} % of the view changed; caption "${elbow.caption}"`);
  check('the elbow slider and field agree', elbow.field === elbow.slider && Number(elbow.field) < 79, JSON.stringify(elbow));
  const offered = await page.evaluate(() => ({ suggested: document.querySelector('#compute').classList.contains('suggested'),
    message: document.querySelector('#modes-message').textContent }));
  check('letting go of a slider offers Compute for the nonlinear generators', offered.suggested && /Compute/.test(offered.message), JSON.stringify(offered));
  await page.fill('#q_eq_deg-2', '20'); // and the other way: a typed number moves its slider and asks again
  await liveSettled();
  const typed = await page.evaluate(() => document.querySelector('#live-q_eq_deg-2').value);
  const typedExpected = (await answerFor(await formNumbers())).linear_modes?.map((m) => m.frequency_hz.toFixed(3));
  check('a typed number moves its slider and the linear modes follow', typed === '20' && JSON.stringify(await liveFrequencies()) === JSON.stringify(typedExpected),
    `slider ${typed}`);
  await shot(page, '1c_live_sliders');
  await page.selectOption('#setup', 'candidate 1');

  // 12.2: impacts ticked: the plate is drawn at once, just above the palm's lowest point on the target mode's orbit
  await page.click('#tab-simulate');
  await page.check('#impacts');
  const plate = await page.evaluate(() => ({ field: Number(document.querySelector('#impact-z').value),
    drawn: document.querySelector('#arm-view').dataset.plateZ }));
  check('the default plate height comes from the target mode (below -0.4 m, not -0.375 m)', plate.field < -0.4 && plate.field > -0.6,
    `z* = ${plate.field} m`);
  check('the plate is drawn as soon as impacts are ticked', Number(plate.drawn) === plate.field, `drawn at ${plate.drawn}`);
  await page.fill('#impact-z', '-0.45');
  const plateMoved = await page.$eval('#arm-view', (el) => el.dataset.plateZ);
  check('the plate moves with z*', Number(plateMoved) === -0.45, `drawn at ${plateMoved}`);
  await page.fill('#impact-z', '');
  await page.uncheck('#impacts');
  await page.check('#impacts'); // back to the default from the mode
  await page.selectOption('#controller', 'energy_pumping');
  await page.selectOption('#sim-initial', 'startup'); // ESP start-up, then the switch to EP: an event to mark
  await page.fill('#duration', '4');
  await page.click('#run');
  await page.waitForFunction(() => !document.querySelector('#run').disabled && document.querySelector('#sim-percent').textContent === '100 %',
    null, { timeout: 300000 });
  const impactRun = { error: await text(page, '#sim-error'), events: await page.$eval('#plot-energy', (el) => Number(el.dataset.events ?? 0)) };
  check('with the default plate the run is not stopped at once', impactRun.error === '', `"${impactRun.error}"`);
  check('the run\'s events are marked on the time plots', impactRun.events > 0, `${impactRun.events} events`);
  const units = await page.$$eval('#sim-metrics dd', (dds) => dds.map((d) => d.textContent));
  check('metrics carry units', units.some((u) => / s$/.test(u)) && units.some((u) => /samples$/.test(u)), units.join(' | '));
  await shot(page, '2b_impacts_events');
  await page.uncheck('#impacts');

  // 3. Energy Pumping streams: the energy plot grows and the arm moves
  await page.selectOption('#controller', 'energy_pumping');
  await page.selectOption('#sim-initial', 'on_generator'); // released on the mode: it swings from the first frame
  await page.fill('#duration', '20'); // long enough to outlast slow screenshots on a busy machine
  await page.click('#run');
  await page.waitForFunction(() => Number(document.querySelector('#plot-energy').dataset.points) > 5, null, { timeout: 120000 });
  const mask = [page.locator('#view-caption')];
  const early = await points(page, 'plot-energy');
  const moved = await swingChange(page, mask);
  const later = await points(page, 'plot-energy');
  const stillRunning = await page.$eval('#run', (el) => el.disabled);
  await shot(page, '3_energy_pumping_running');
  check('the pose screenshots were taken while the run streamed', stillRunning);
  check('energy plot grows while the simulation runs', later > early, `${early} -> ${later} points`);
  // SwiftShader renders a still scene to identical pixels (0 changed); the swinging arm and its trail change at
  // least a few thousand of the view's ~400k pixels: 0.1 % is far above noise and far below any real swing
  check('arm pose changes between two screenshots', moved.changedFraction > 1e-3,
    `${(100 * moved.changedFraction).toFixed(2)} % of the view's pixels changed`);
  await page.waitForFunction(() => document.querySelector('#sim-percent').textContent === '100 %'
    && !document.querySelector('#run').disabled, null, { timeout: 300000 });
  check('no console errors while simulating', consoleErrors.length === 0, consoleErrors.join(' | '));
  await shot(page, '4_energy_pumping_done');
  const runRoute = await page.evaluate(() => location.hash);
  check('a finished run has a URL that reopens it', /^#\/simulations\/\d+$/.test(runRoute), runRoute);

  // 12.3: Stop 1 s into a 60 s run: nothing moves after it (unsubscribed) and the page says what it stopped
  await page.fill('#duration', '60');
  await page.click('#run');
  await page.waitForFunction(() => /^simulation, t = ([1-9]|\d\d)\./.test(document.querySelector('#view-caption').textContent), null, { timeout: 120000 });
  const stoppedAt = Date.now(); // before the click: its handler runs before click() returns
  await page.click('#run-cancel');
  await page.waitForFunction(() => /^Stopped at/.test(document.querySelector('#sim-message').textContent), null, { timeout: 30000 });
  const framesAtStop = await points(page, 'plot-energy'), captionAtStop = await text(page, '#view-caption');
  await page.waitForTimeout(1500);
  const framesLater = await points(page, 'plot-energy');
  check('no pose frame is shown after Stop', framesLater === framesAtStop && (await text(page, '#view-caption')) === captionAtStop,
    `${framesAtStop} -> ${framesLater} points`);
  check('Stop unsubscribes from the stream', socket.unsubscribes.some((t) => t >= stoppedAt), `${socket.unsubscribes.length} unsubscribes in all`);
  const stopMessage = await text(page, '#sim-message');
  check('the page says what Stop stopped and how to see the rest', /(already been computed|cancelled)/.test(stopMessage) && /(Whole run|slider)/.test(stopMessage),
    `"${stopMessage}"`);
  await shot(page, '4b_stopped');

  // 12.6: a reload of #/simulations/ID shows that run; the history lists it
  await page.goto(`${base}${runRoute}`);
  await page.reload();
  await page.waitForSelector('body[data-ready=true]', { timeout: 30000 });
  await page.waitForFunction(() => Number(document.querySelector('#plot-energy').dataset.points) > 0, null, { timeout: 30000 }).catch(() => {});
  const reopened = { tab: await page.$eval('#tab-simulate', (el) => el.getAttribute('aria-selected')), points: await points(page, 'plot-energy'),
    tag: await text(page, '#sim-result') };
  const runId = runRoute.split('/').at(-1);
  check('a reload of #/simulations/ID shows that run', reopened.tab === 'true' && reopened.points > 0 && reopened.tag.includes(`job ${runId}:`),
    JSON.stringify(reopened));
  await page.click('#tab-history');
  await page.waitForSelector(`#history-list li[data-job="${runId}"]`, { timeout: 30000 }).catch(() => {});
  const listed = await page.$$eval('#history-list li', (rows) => rows.map((r) => r.textContent));
  check('the history lists the jobs, the run among them', listed.some((r) => r.startsWith(`#${runId} simulation done`)),
    `${listed.length} rows: ${listed[0]}`);
  await shot(page, '4c_history');
  // 12.8: the Compare table says lower is better, bars on a log scale with the best one visible, CSV, the setup
  await page.click('#tab-compare');
  await page.click('#compare');
  await page.waitForFunction(() => document.querySelector('#cmp-percent').textContent === '100 %'
    && !document.querySelector('#compare').disabled, null, { timeout: 300000 });
  const table = await page.evaluate(() => ({
    lower: document.querySelectorAll('#compare-table th .lower').length,
    best: [...document.querySelectorAll('#compare-table .bar.best')].map((b) => b.getBoundingClientRect().width),
    csv: document.querySelector('#cmp-csv').getAttribute('href'),
    facts: document.querySelector('.compare-facts')?.textContent ?? '' }));
  check('the Compare table marks its columns lower is better', table.lower >= 3, `${table.lower} columns`);
  check('the best bar of every column is visible', table.best.length >= 3 && table.best.every((w) => w >= 3), JSON.stringify(table.best));
  check('Compare offers the CSV', /^\/api\/results\/\d+\.csv$/.test(table.csv ?? ''), table.csv);
  check('Compare shows setup, duration and metrics window', /duration 10 s/.test(table.facts) && /settle time/.test(table.facts), table.facts);
  await shot(page, '4e_compare');

  await page.click('#tab-simulate');
  await checkFits(page, 'run', '1280x720');
  await page.setViewportSize({ width: 900, height: 700 });
  await nextFrames(page);
  await checkFits(page, 'run', '900x700');
  await shot(page, '4d_900x700');
  // the Modes tab at 900 px: Compute in view, the model's name and every live slider's joint name whole
  await page.click('#tab-modes');
  await nextFrames(page);
  await checkFits(page, 'compute', '900x700');
  const cut = await cutNames(page, '#model, .live-row label');
  check('900x700: the model menu and every live slider label show their whole names', cut.length === 0, JSON.stringify(cut));
  await shot(page, '1d_live_sliders_900x700');
  await page.setViewportSize({ width: 1280, height: 720 });

  await branchSteps(page, { check, shot }); // issue 10
  await studySteps(page, { check, shot, text, points });
  await strikeSteps(page, { check, shot, text, points });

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
  // 12.4: after a failed compute the old result is gone, and the tag says it failed
  const afterFail = { plot: await points(page, 'plot-generator'), tag: await text(page, '#modes-result') };
  check('a failed compute leaves no old result on screen', afterFail.plot === 0 && /failed/.test(afterFail.tag), JSON.stringify(afterFail));
  await shot(page, '5_sigma_out_of_range');
  await designSteps(page, { base, check, shot, nextFrames, countPosts, swingChange }); // issue 11
  await uploadSteps(page, { check, shot });
  await robotsSteps(page, { check, shot, cutNames, consoleErrors }); // issue 13: the 7-DOF arms at the page
} catch (error) {
  check('test ran to the end', false, `${error.stack}\n--- nnm serve output ---\n${log()}`);
} finally {
  await Promise.allSettled(answerChecks);
  check('every API answer and WebSocket message the page received is what docs/openapi.json and docs/ws.schema.json say',
    contract.failures.length === 0 && contract.checked > 0, `${contract.checked} checked; ${contract.failures.join(' | ')}`);
  await browser?.close();
  server.kill('SIGTERM');
  fs.rmSync(dataDir, { recursive: true, force: true });
}
console.log(`screenshots in ${outDir}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
