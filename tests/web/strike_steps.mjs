// Browser steps of issue 14's strike learning on the page: the Simulate form offers it for Energy Pumping with impacts,
// a bad gain is answered beside its field, and a short run sends controller.strike and plots one point per hit.
// Called once from dashboard_test.mjs; the candidate 1 modes it computes place the plate and the target.
const isSimulationPost = (request) => request.method() === 'POST' && request.url().endsWith('/api/simulations');

export async function strikeSteps(page, { check, shot, text, points }) {
  await page.click('#tab-modes');
  await page.selectOption('#setup', 'candidate 1');
  await page.click('#compute');
  await page.waitForFunction(() => document.querySelector('#modes-percent').textContent === '100 %'
    && !document.querySelector('#compute').disabled, null, { timeout: 300000 });
  await page.click('#tab-simulate');
  await page.selectOption('#controller', 'free');
  await page.check('#impacts');
  const offeredForFree = await page.$eval('#strike', (el) => el.offsetParent !== null);
  await page.selectOption('#controller', 'energy_pumping');
  const offered = await page.$eval('#strike', (el) => el.offsetParent !== null);
  check('strike learning is offered for Energy Pumping with impacts only', offered && !offeredForFree,
    `energy pumping ${offered}, free ${offeredForFree}`);
  await page.check('#strike-on');
  const form = await page.evaluate(() => ({ target: ['x', 'y', 'z'].map((a) => document.querySelector(`#strike-${a}`).value),
    z: document.querySelector('#impact-z').value, gain: document.querySelector('#strike-gain').value,
    hint: document.querySelector('#strike-hint').textContent }));
  check('the strike target is prefilled from the target mode\'s orbit, on the plate, and the gain is 0.15',
    form.target.every((v) => v !== '') && Number(form.target[2]) === Number(form.z) && /orbit/.test(form.hint) && form.gain === '0.15',
    JSON.stringify(form));

  // a gain beyond 0 .. 2: the server's 422 beside the gain field
  await page.selectOption('#sim-initial', 'on_generator'); // swinging from the first frame: hits within seconds
  await page.fill('#duration', '3');
  await page.fill('#strike-gain', '5');
  const refused = page.waitForResponse((r) => isSimulationPost(r.request()));
  await page.click('#run');
  const answer = await refused;
  const error = (await answer.json()).error;
  await page.waitForSelector('#strike-gain[aria-invalid=true]', { timeout: 10000 }).catch(() => {});
  const note = await page.evaluate(() => {
    const gain = document.querySelector('#strike-gain');
    return { invalid: gain.getAttribute('aria-invalid'), text: document.getElementById(gain.getAttribute('aria-describedby'))?.textContent ?? '' };
  });
  check('a gain of 5 is refused (422 naming controller.strike.gain) beside the gain field',
    answer.status() === 422 && error?.field === 'controller.strike.gain' && note.invalid === 'true' && note.text !== '',
    `${answer.status()} ${JSON.stringify(error)}, note "${note.text}"`);

  await page.fill('#strike-gain', '0.15');
  const posted = page.waitForRequest(isSimulationPost);
  await page.click('#run');
  const sent = (await posted).postDataJSON().controller.strike;
  check('the run sends controller.strike with the form\'s target and gain',
    sent?.gain === 0.15 && sent.target?.length === 3 && sent.target.every((v, i) => v === Number(form.target[i])), JSON.stringify(sent));
  await page.waitForFunction(() => !document.querySelector('#run').disabled && document.querySelector('#sim-percent').textContent === '100 %',
    null, { timeout: 300000 });
  const json = await page.$eval('#download-json', (el) => el.href);
  const hits = await page.evaluate(async (url) => (await (await fetch(url)).json()).strike?.hits?.length ?? -1, json);
  const plotted = await points(page, 'plot-strike');
  const summary = await text(page, '#strike-summary');
  check('the miss plot has a point per hit of the result, and the last third\'s mean miss beside it',
    hits > 0 && plotted === hits && /mean miss over the last third \(\d+ hits\): [\d.e+-]+ mm/.test(summary),
    `${plotted} points, ${hits} hits, "${summary}"`);
  await page.$eval('#strike-result', (el) => el.scrollIntoView({ block: 'end' }));
  await shot(page, '6b_strike_learning');
  await page.uncheck('#strike-on');
  await page.uncheck('#impacts');
}
