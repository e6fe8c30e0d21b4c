// Browser step of issue 10's branch switching: on the soft setup (sigma 0, q_eq (-26, 9, 7.5, 60) deg) generator 2
// meets a branch point near 6 mJ; "switch to the other branch" draws the branch it follows dashed in the frequency
// plot, with the branch point marked. Called once from dashboard_test.mjs, on the Modes tab; leaves candidate 1, all
// generators and "continue" in the form.
const done = () => document.querySelector('#modes-percent').textContent === '100 %' && !document.querySelector('#compute').disabled;

export async function branchSteps(page, { check, shot }) {
  await page.click('#tab-modes');
  await page.selectOption('#setup', '__custom__');
  await page.selectOption('#sigma-mode', 'one');
  await page.fill('#sigma', '0');
  await page.selectOption('#eq-mode', 'q_eq_deg');
  for (const [i, q] of [-26, 9, 7.5, 60].entries()) await page.fill(`#q_eq_deg-${i}`, String(q));
  for (const k of [1, 3, 4]) await page.uncheck(`#generator-${k}`);
  await page.fill('#max-points', '20');
  await page.selectOption('#at-branch-point', 'switch');
  const posted = page.waitForRequest((r) => r.url().endsWith('/api/modes') && r.method() === 'POST');
  await page.click('#compute');
  const body = (await posted).postDataJSON();
  check('the Modes form sends its branch-point choice', body.at_branch_point === 'switch', JSON.stringify(body));
  await page.waitForFunction(done, null, { timeout: 300000 });
  const drawn = await page.$eval('#plot-frequency', (el) => ({ lines: el.dataset.lines, marks: el.dataset.marks }));
  check('the switched branch is drawn as its own line, the branch point marked',
    /G2 switched/.test(drawn.lines ?? '') && /branch point/.test(drawn.marks ?? ''), JSON.stringify(drawn));
  await shot(page, '2d_branch_switch');
  await page.selectOption('#at-branch-point', 'continue');
  for (const k of [1, 3, 4]) await page.check(`#generator-${k}`);
  await page.selectOption('#setup', 'candidate 1');
}
