// Browser steps of issue 14's study work (h19): the Simulate tab's torque-limit, contact-law and plate-normal inputs
// (a bad number refused beside its field before anything is sent), the plate-height sweep with its progress bar and
// three plots, and ESP tracking's reference choice in the Compare tab. Called once from dashboard_test.mjs.
export async function studySteps(page, { check, shot, text, points }) {
  await page.click('#tab-simulate');
  await page.selectOption('#setup', 'candidate 1');
  const limits = await page.$$eval('#torque-limits input', (inputs) => inputs.map((i) => i.value));
  // the David-like arm's model file gives no motor_torque_limit: every field empty, "unlimited"
  check('a torque-limit field per motor, filled with the model file\'s limits', limits.length === 4 && limits.every((v) => v === ''),
    limits.join(', '));
  let posted = 0;
  const count = (request) => { if (request.method() === 'POST' && request.url().endsWith('/api/simulations')) posted += 1; };
  page.on('request', count);
  await page.fill('#torque-limit-3', '-5');
  await page.click('#run');
  const beside = await page.$eval('#torque-limits + .field-error', (el) => el.textContent).catch(() => '(nothing)');
  check('a negative torque limit is refused beside the field and nothing is sent', /positive/.test(beside) && posted === 0,
    `"${beside}", ${posted} requests`);
  page.off('request', count);
  await page.fill('#torque-limit-3', '');
  await page.check('#impacts');
  await page.selectOption('#impact-law', 'hunt_crossley');
  const hunt = await page.$eval('#impact-lambda', (el) => el.offsetParent !== null && document.querySelector('#impact-d').offsetParent === null);
  check('Hunt-Crossley shows lambda and n instead of d', hunt);
  await page.selectOption('#impact-law', 'linear');

  // The sweep: Energy Pumping on the mode, two plate heights, 7 s each (the hits count after the 5 s settle time)
  await page.selectOption('#controller', 'energy_pumping');
  await page.selectOption('#sim-initial', 'on_generator');
  await page.fill('#duration', '7');
  // The default row, across the swing (5 mm below the palm's lowest point to just below its start, here at rest at q+),
  // in two heights: it suits every setup and start, so it is run, not refused
  const defaults = { span: await page.inputValue('#sweep-span'), loDisabled: await page.isDisabled('#sweep-lo') };
  await page.fill('#sweep-n', '2');
  await page.click('#sweep-plate');
  // Ends on the result, or on a refusal: in the form's error line or beside the sweep's own fields.
  await page.waitForFunction(() => /heights; lowest palm point/.test(document.querySelector('#sweep-status').textContent)
    || document.querySelector('#sim-error').textContent !== ''
    || document.querySelector('#sweep-n').closest('.param-grid').querySelector('.field-error') !== null, null, { timeout: 600000 });
  const refusal = await page.$eval('#sweep-n', (el) => el.closest('.param-grid').querySelector('.field-error')?.textContent ?? '');
  const swept = { status: await text(page, '#sweep-status'), bar: await page.$eval('#sweep-progress', (el) => el.value),
    plotted: await points(page, 'sweep-peak_force'), refusal, error: await text(page, '#sim-error') };
  check('the plate sweep ends with its progress bar full and the three plots drawn', swept.bar === 1 && swept.plotted >= 2,
    JSON.stringify(swept));
  check('the sweep\'s default row across the swing is run, not refused',
    defaults.span === 'swing' && defaults.loDisabled && swept.refusal === '' && swept.error === '', JSON.stringify({ defaults, swept }));
  await shot(page, '6_plate_sweep');
  await page.uncheck('#impacts');

  await page.click('#tab-compare');
  const references = await page.$$eval('#cmp-esp-reference option', (options) => options.map((o) => o.value));
  check('the Compare tab offers the study\'s seamed ESP reference', references.join() === 'fourier,seamed', references.join());
}
