// Browser steps of issue 13's "every tab works on them", at the page: the shipped 7-DOF arms get joint labels that tell
// their joints apart in the live sliders and the plots' menus (Panda's all begin "panda_joint"), and the Simulate
// form stays inside the sidebar (the plate sweep's plots once widened it past its edge). On the iiwa 14 and the Panda
// the Simulate tab runs Energy Pumping, the Compare tab a comparison and the Design tab a small search, each to its
// end and drawn, with no console error and no control or name of the tab cut or outside its panel; a switch of model
// names the new joints on the generator plot's axes at once.

// Controls of `scope` (a selector) reaching past the left or right edge of `container` (shown ones only).
const outsideOf = (page, scope, container) => page.evaluate(([inside, box]) => {
  const edge = document.querySelector(box).getBoundingClientRect();
  return [...document.querySelectorAll(['fieldset', 'input', 'select', 'button', 'label'].map((tag) => `${inside} ${tag}`).join(', '))]
    .filter((el) => {
      const r = el.getBoundingClientRect();
      return el.offsetParent && (r.right > edge.right + 0.5 || r.left < edge.left - 0.5);
    }).map((el) => el.id || el.textContent.trim().slice(0, 24) || el.tagName);
}, [scope, container]);

// The run of a tab ended: its button enabled again, at 100 % or with its error shown.
const ended = (page, button, percent, error) => page.waitForFunction(([b, p, e]) => !document.querySelector(b).disabled
  && (document.querySelector(p).textContent === '100 %' || document.querySelector(e).textContent !== ''), [button, percent, error], { timeout: 600000 });

// Switched to the model `id` from the Modes tab: the generator plot's axes name its joints before any Compute.
async function switchTo(page, id, { check }) {
  await page.click('#tab-modes');
  await page.selectOption('#model', id);
  const joints = await page.evaluate(async (m) => (await (await fetch(`/api/models/${m}`)).json()).joints.map((j) => j.name), id);
  await page.waitForFunction((n) => document.querySelectorAll('.live-row label').length === n + 1, joints.length, { timeout: 30000 });
  const axes = await page.$eval('#plot-generator', (el) => el.dataset.axes ?? '');
  check(`${id}: after the switch the generator plot's axes name its joints`, axes === `${joints[0]} [deg] | ${joints.at(-1)} [deg]`, `"${axes}"`);
}

// The Simulate tab on this arm: a short Energy Pumping run to its end, its energy plot drawn, with no console error.
async function simulateRuns(page, id, { check, consoleErrors }) {
  const before = consoleErrors.length;
  await page.click('#tab-simulate');
  await page.selectOption('#controller', 'energy_pumping');
  await page.fill('#duration', '2');
  await page.click('#run');
  await ended(page, '#run', '#sim-percent', '#sim-error');
  const ran = await page.evaluate(() => ({ error: document.querySelector('#sim-error').textContent,
    points: Number(document.querySelector('#plot-energy').dataset.points ?? 0) }));
  check(`${id}: an Energy Pumping run ends with its energy plot drawn`, ran.error === '' && ran.points > 0, JSON.stringify(ran));
  check(`${id}: no console error while simulating`, consoleErrors.length === before, consoleErrors.slice(before).join(' | '));
}

// The Compare tab on this arm: the four controllers' table drawn, its form whole and inside the sidebar.
async function compareRuns(page, id, { check, cutNames, consoleErrors }) {
  const before = consoleErrors.length;
  await page.click('#tab-compare');
  await page.selectOption('#cmp-generator', '1');
  await page.fill('#cmp-energy', '0.5');
  await page.fill('#cmp-duration', '6'); // the metrics' window is t = 5..10 s: 6 s gives every column a value
  await page.click('#compare');
  await ended(page, '#compare', '#cmp-percent', '#cmp-error');
  const ran = await page.evaluate(() => ({ error: document.querySelector('#cmp-error').textContent,
    rows: document.querySelectorAll('#compare-table tbody tr').length, best: document.querySelectorAll('#compare-table .bar.best').length }));
  check(`${id}: Compare runs a comparison to its table`, ran.error === '' && ran.rows >= 3 && ran.best >= 3, JSON.stringify(ran));
  const cut = await cutNames(page, '#panel-compare select, #panel-compare label, #compare-table th');
  const outside = [...await outsideOf(page, '#panel-compare', '.sidebar'), ...await outsideOf(page, '#plots-compare', '.plots')];
  check(`${id}: the Compare tab has no name cut and nothing outside its panel`, cut.length === 0 && outside.length === 0, JSON.stringify({ cut, outside }));
  check(`${id}: no console error while comparing`, consoleErrors.length === before, consoleErrors.slice(before).join(' | '));
}

// The Design tab on this arm: a 4-sample search over the elbow's equilibrium, its map and candidates drawn, the
// form and the map's menus whole and inside their panels.
async function designRuns(page, id, { check, cutNames, consoleErrors, shot }) {
  const before = consoleErrors.length;
  await page.click('#tab-design');
  await page.fill('#design-samples', '4');
  await page.fill('#design-refine', '0');
  await page.locator('.design-var:has([data-field="q_eq_deg[3]"]) .design-ranged').check();
  await page.click('#design-run');
  await ended(page, '#design-run', '#design-percent', '#design-error');
  const ran = await page.evaluate(() => ({ error: document.querySelector('#design-error').textContent,
    points: Number(document.querySelector('#design-map').dataset.points), rows: document.querySelectorAll('#design-candidates tbody tr').length }));
  check(`${id}: Design runs a 4-sample search to its map and candidates`, ran.error === '' && ran.points >= 4 && ran.rows > 0, JSON.stringify(ran));
  const cut = await cutNames(page, '#panel-design select, .design-var > label, #plots-design select');
  const outside = [...await outsideOf(page, '#panel-design', '.sidebar'), ...await outsideOf(page, '#plots-design', '.plots')];
  check(`${id}: the Design tab has no name cut and nothing outside its panel`, cut.length === 0 && outside.length === 0, JSON.stringify({ cut, outside }));
  check(`${id}: no console error while designing`, consoleErrors.length === before, consoleErrors.slice(before).join(' | '));
  await shot(page, `7_${id}_design`);
}

export async function robotsSteps(page, ctx) {
  const { check, shot, cutNames } = ctx;
  await switchTo(page, 'panda', ctx);
  const labels = await page.$$eval('.live-row label', (els) => els.map((el) => el.textContent));
  const cut = await cutNames(page, '.live-row label, #pair-x, #pair-y');
  check('Panda: the live sliders name seven different joints, none cut', new Set(labels).size === 8 && cut.length === 0,
    JSON.stringify({ labels, cut }));
  await shot(page, '7_panda');
  await page.click('#tab-simulate');
  const outside = await outsideOf(page, '#panel-simulate', '.sidebar');
  check('the Simulate form stays inside the sidebar', outside.length === 0, JSON.stringify(outside));
  for (const id of ['panda', 'iiwa14']) {
    if (id !== 'panda') await switchTo(page, id, ctx);
    await simulateRuns(page, id, ctx);
    await compareRuns(page, id, ctx);
    await designRuns(page, id, ctx);
  }
  await page.click('#tab-modes');
  await page.selectOption('#model', 'david_arm');
}
