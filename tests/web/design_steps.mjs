// Browser steps of the Design tab (issue 11), called once from dashboard_test.mjs. ctx: {base, check, shot,
// nextFrames, countPosts, swingChange} of that test.

const value = (page, selector) => page.$eval(selector, (el) => el.value);
const data = (page, selector, key) => page.$eval(selector, (el, k) => el.dataset[k] ?? '', key);
// Run is enabled again: the design ended, done (100 %) or refused (its error shown).
const designDone = (page) => page.waitForFunction(() => !document.querySelector('#design-run').disabled
  && (document.querySelector('#design-percent').textContent === '100 %' || document.querySelector('#design-error').textContent !== ''
    || document.querySelector('#design-form .field-error') !== null), null, { timeout: 600000 });
// The range box of the variable row holding the number field of spec path `field` (q_eq_deg[3]).
const rangeBox = (page, field) => page.locator(`.design-var:has([data-field="${field}"]) .design-ranged`);

// 12.1 on this form: a number field that holds no number sends nothing and says why beside itself.
async function badNumberIsRefused(page, { check }, posts) {
  await page.fill('#design-samples', '');
  await page.focus('#design-samples');
  await page.keyboard.type('1e');
  const before = posts.n;
  await page.click('#design-run');
  await page.waitForFunction(() => /^not sent/.test(document.querySelector('#design-message').textContent), null, { timeout: 10000 });
  check('design: "1e" in samples sends no request', posts.n === before, `${posts.n - before} POST /api/designs`);
  const note = await page.locator('.row:has(#design-samples) + .field-error').textContent({ timeout: 5000 }).catch(() => '(nothing beside the field)');
  check('design: the samples field says why', /not a number/.test(note), `shown "${note}"`);
  // a bad weight in the folded weights section: unfolded, refused beside its field
  await page.fill('#design-samples', '16');
  await page.click('#panel-design details summary');
  await page.focus('#design-w-stroke');
  await page.keyboard.type('2e');
  await page.click('#panel-design details summary');
  await page.click('#design-run');
  await page.waitForFunction(() => /^not sent/.test(document.querySelector('#design-message').textContent), null, { timeout: 10000 });
  const weightNote = await page.locator('#design-w-stroke + .field-error').textContent({ timeout: 5000 }).catch(() => '(nothing beside the field)');
  const unfolded = await page.$eval('#panel-design details', (d) => d.open);
  check('design: a bad weight in the folded section sends nothing and says why, unfolded', posts.n === before && /not a number/.test(weightNote) && unfolded,
    `shown "${weightNote}", section ${unfolded ? 'open' : 'still folded'}`);
  await page.fill('#design-w-stroke', '');
}

// The two-handle slider moves its end's number; the arrow's tip dragged on the 3D view turns the palm direction.
async function slidersAndArrow(page, { check }) {
  const slider = page.locator('.design-var:has([data-field="sigma_deg[1]"]) .dual-range');
  await slider.scrollIntoViewIfNeeded(); // the sidebar scrolled down to the samples field before
  const box = await slider.boundingBox();
  await page.mouse.move(box.x + box.width - 1, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.8, box.y + box.height / 2, { steps: 5 });
  await page.mouse.up();
  const hi = Number(await value(page, '#panel-design [data-field="sigma_deg[1]"]'));
  check('design: the upper handle of the sigma range moves its number', hi < 10 && hi > 6, `upper end ${hi} deg`);
  const [x, y] = (await data(page, '#arm-view', 'arrowTip')).split(',').map(Number);
  check('design: the palm-direction arrow is drawn on the 3D view', Number.isFinite(x) && Number.isFinite(y), `tip at ${x}, ${y}`);
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x - 70, y + 30, { steps: 6 });
  await page.mouse.up();
  const dragged = { axis: await value(page, '#design-palm'), xyz: await page.$$eval('#design-palm-xyz input', (els) => els.map((e) => Number(e.value))) };
  check('design: dragging the arrow sets a palm direction of its own', dragged.axis === 'custom' && dragged.xyz[2] < 0.999 && Math.hypot(...dragged.xyz) > 0.99,
    JSON.stringify(dragged));
  await page.selectOption('#design-palm', '+z');
}

// A 16-sample search: the map fills while it runs, the candidates are ranked, hover and click read the nearest sample.
async function smallSearch(page, { check }, posts) {
  await page.fill('#design-samples', '16');
  await page.fill('#design-refine', '1');
  await rangeBox(page, 'q_eq_deg[3]').check();
  const before = posts.n;
  const sent = page.waitForRequest((r) => r.method() === 'POST' && r.url().endsWith('/api/designs'));
  await page.click('#design-run');
  const spec = (await sent).postDataJSON();
  // the first points on the map, or the end of the run: which came first says whether the map filled live
  const liveMap = await page.waitForFunction(() => (Number(document.querySelector('#design-map').dataset.points) > 0 ? 'live' : '')
    || (document.querySelector('#design-run').disabled ? '' : 'ended'), null, { timeout: 600000 });
  check('design: the map gets points while the design runs (design_sample)', (await liveMap.jsonValue()) === 'live');
  await designDone(page);
  const ran = { posts: posts.n - before, points: Number(await data(page, '#design-map', 'points')), rows: await page.$$eval('#design-candidates tbody tr', (r) => r.length),
    tag: await page.$eval('#design-result', (el) => el.textContent), error: await page.$eval('#design-error', (el) => el.textContent) };
  check('design: a 16-sample search runs to its candidates', ran.posts === 1 && ran.points >= 16 && ran.rows > 0 && /job \d+:/.test(ran.tag), JSON.stringify(ran));
  const map = await page.locator('#design-map').boundingBox();
  await page.mouse.move(map.x + map.width / 2, map.y + map.height / 2);
  const readout = await page.$eval('#design-readout', (el) => el.textContent);
  check('design: hovering the map reads out the nearest setup', /^setup \d+.*q_eq elbow \[deg\] -?[\d.]+/.test(readout), `"${readout}"`);
  await page.mouse.click(map.x + map.width - 8, map.y + 8); // a corner: no point needs to be there
  check('design: a click picks the nearest setup', /^\d+$/.test(await data(page, '#design-map', 'picked')));
  return spec;
}

// A click on the best candidate: the Modes tab with that setup computed, the arm swinging on its generator at its energy.
async function candidateOpensModes(page, { check, swingChange }) {
  const best = await page.evaluate(async () => (await (await fetch(`/api/results/${location.hash.split('/').at(-1)}`)).json()).candidates[0]);
  await page.click('#design-candidates tbody tr:first-child .design-open');
  await page.waitForFunction(() => document.querySelector('#modes-percent').textContent === '100 %' && !document.querySelector('#compute').disabled
    && !document.querySelector('#play-generator').disabled, null, { timeout: 300000 });
  const opened = await page.evaluate(() => ({
    tab: document.querySelector('#tab-modes').getAttribute('aria-selected'), setup: document.querySelector('#setup').value,
    sigma: document.querySelector('#sigma-mode').value === 'one' ? [Number(document.querySelector('#sigma').value)]
      : [...document.querySelectorAll('#sigma-each input')].map((i) => Number(i.value)),
    q_eq: [...document.querySelectorAll('#eq-values input')].map((i) => Number(i.value)),
    generator: Number(document.querySelector('#play-generator').value), energy: parseFloat(document.querySelector('#play-energy-value').textContent) }));
  const near = (a, b) => a.length > 0 && a.every((x, i) => Math.abs(x - b[i]) < 1e-3);
  check('design: a candidate opens the Modes tab with its setup', opened.tab === 'true' && opened.setup === '__custom__'
    && near(opened.sigma, best.sigma_deg) && near(opened.q_eq, best.q_eq_deg), JSON.stringify({ opened, best: [best.sigma_deg, best.q_eq_deg] }));
  check('design: ... on its generator at its energy', opened.generator === best.generator && Math.abs(opened.energy - best.energy) < 0.01 * best.energy,
    `generator ${opened.generator} at ${opened.energy} J, candidate ${best.generator} at ${best.energy} J`);
  const moved = await swingChange(page, [page.locator('#view-caption')]);
  check('design: ... and the arm swings on it', moved.changedFraction > 1e-3, `${(100 * moved.changedFraction).toFixed(2)} % of the view changed`);
}

// A sweep over sigma and the elbow: three ranged variables are refused beside the grid, two draw a heat map.
async function gridSweep(page, { check, shot, nextFrames }, posts) {
  await page.click('#tab-design');
  await page.selectOption('#design-kind', 'sweep');
  await rangeBox(page, 'q_eq_deg[0]').check();
  const before = posts.n;
  await page.click('#design-run');
  const note = await page.locator('#design-sweep .field-error').textContent({ timeout: 5000 }).catch(() => '(no note beside the grid)');
  check('design: a sweep of three ranged variables is refused beside the grid', posts.n === before && /one or two/.test(note), `"${note}"`);
  await rangeBox(page, 'q_eq_deg[0]').uncheck();
  await page.fill('#design-grid-0', '4');
  await page.fill('#design-grid-1', '4');
  await page.click('#design-run');
  await designDone(page);
  await page.selectOption('#design-color', 'frequency_hz');
  await nextFrames(page);
  const heat = { kind: await data(page, '#design-map', 'kind'), cells: Number(await data(page, '#design-map', 'cells')),
    legend: await page.$eval('#design-legend', (el) => (el.hidden ? '' : el.textContent)), error: await page.$eval('#design-error', (el) => el.textContent) };
  check('design: a 4 x 4 grid sweep draws a heat map of 16 cells with a colour legend', heat.kind === 'heat' && heat.cells === 16 && /frequency/.test(heat.legend),
    JSON.stringify(heat));
  await shot(page, 'design_tab');
  await page.selectOption('#design-kind', 'search');
}

// The Design form read back as the request's variables and budget: each row fixed (a number) or ranged ([lo, hi]).
const formSpec = (page) => page.evaluate(() => {
  const rows = (id) => [...document.querySelectorAll(`#${id} .design-var`)].map((row) => {
    const [fixed, lo, hi] = row.querySelectorAll('input[type=number]');
    return row.querySelector('.design-ranged').checked ? [Number(lo.value), Number(hi.value)] : Number(fixed.value);
  });
  const number = (id) => Number(document.getElementById(id).value);
  return { sigma_deg: rows('design-sigma'), q_eq_deg: rows('design-eq'), energy: number('design-energy'), samples: number('design-samples'),
    refine: number('design-refine'), seed: number('design-seed'), kind: document.getElementById('design-kind').value };
});

// A reload of #/designs/ID shows that design's map and candidates, and its spec in the form (the reload alone would
// leave the form's defaults: 32 samples, no ranged elbow) from the result, not this browser's storage (cleared first,
// as in another browser); the history lists it.
async function reloadShowsIt(page, { base, check }, route, spec) {
  await page.goto(`${base}${route}`);
  await page.evaluate(() => localStorage.clear());
  await page.reload();
  await page.waitForSelector('body[data-ready=true]', { timeout: 30000 });
  await page.waitForFunction(() => Number(document.querySelector('#design-map').dataset.points) > 0, null, { timeout: 30000 }).catch(() => {});
  const id = route.split('/').at(-1);
  const reopened = { tab: await page.$eval('#tab-design', (el) => el.getAttribute('aria-selected')), points: Number(await data(page, '#design-map', 'points')),
    rows: await page.$$eval('#design-candidates tbody tr', (r) => r.length), tag: await page.$eval('#design-result', (el) => el.textContent) };
  check('design: a reload of #/designs/ID shows that design', reopened.tab === 'true' && reopened.points >= 16 && reopened.rows > 0
    && reopened.tag.includes(`job ${id}:`), JSON.stringify(reopened));
  const form = await formSpec(page);
  const expected = { sigma_deg: [spec.sigma_deg], q_eq_deg: spec.q_eq_deg, energy: spec.target.energy, samples: spec.samples,
    refine: spec.refine, seed: spec.seed, kind: 'search' };
  check('design: ... with its spec in the form', JSON.stringify(form) === JSON.stringify(expected),
    JSON.stringify({ form, expected }));
  await page.click('#tab-history');
  await page.waitForSelector(`#history-list li[data-job="${id}"]`, { timeout: 30000 }).catch(() => {});
  const listed = await page.$$eval('#history-list li', (rows) => rows.map((r) => r.textContent));
  check('design: the history lists the design', listed.some((r) => r.startsWith(`#${id} design done`)), `${listed.length} rows`);
}

export async function designSteps(page, ctx) {
  const posts = ctx.countPosts(page, '/api/designs');
  await page.click('#tab-design');
  await badNumberIsRefused(page, ctx, posts);
  await slidersAndArrow(page, ctx);
  const spec = await smallSearch(page, ctx, posts);
  const route = await page.evaluate(() => location.hash);
  ctx.check('design: a finished design has a URL that reopens it', /^#\/designs\/\d+$/.test(route), route);
  await candidateOpensModes(page, ctx);
  await gridSweep(page, ctx, posts);
  await reloadShowsIt(page, ctx, route, spec);
}
