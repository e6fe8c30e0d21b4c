// The Simulate tab's plate sweep: the scenario of the form with a horizontal plate at N heights (POST /api/plate_sweeps)
// across the swing (heights_across_swing: from 5 mm below the palm's lowest point on the target orbit to just below the
// palm's start, which suits every setup and start: the default) or from lo to hi mm above that lowest point, a progress
// bar, and the energy lost per hit, the peak contact force and whether the controller keeps the mode plotted against
// the plate's height above the lowest point.
import { runJob } from './jobs.js';
import { Plot } from './plot.js';
import { checkNumbers, clearErrors, showError } from './field_errors.js';

const METRICS = [
  ['energy_lost_per_hit', 'energy lost per hit [J]'],
  ['peak_force', 'peak contact force [N]'],
  ['keeps_mode', 'keeps the mode (1 yes, 0 no)'],
];

function numberField(id, text, value, field) {
  const label = document.createElement('label');
  label.htmlFor = id;
  label.textContent = text;
  const input = document.createElement('input');
  Object.assign(input, { id, type: 'number', step: 'any', value: String(value) });
  input.dataset.field = field;
  return [label, input];
}

function spanSelect() {
  const label = document.createElement('label');
  label.htmlFor = 'sweep-span';
  label.textContent = 'plate row';
  const select = document.createElement('select');
  select.id = 'sweep-span';
  for (const [value, text] of [['swing', 'across the swing: 5 mm below its lowest palm point to the palm\'s start'],
    ['above_lowest', 'from .. to mm above the lowest palm point']]) {
    select.append(Object.assign(document.createElement('option'), { value, textContent: text }));
  }
  return [label, select];
}

export class PlateSweepView {
  // container: an empty element of the Simulate form; request(): the form's scenario body.
  constructor({ live, container, request, formError }) {
    this.live = live;
    this.request = request;
    this.formError = formError;
    const grid = document.createElement('div');
    grid.className = 'param-grid';
    const field = 'heights_above_lowest';
    const fields = [numberField('sweep-lo', 'plate above lowest palm point, from [mm]', -5, field),
      numberField('sweep-hi', 'to [mm]', 10, field), numberField('sweep-n', 'number of heights', 4, 'heights_across_swing')];
    this.span = spanSelect();
    grid.append(...this.span, ...fields.flat());
    [this.lo, this.hi, this.n] = fields.map(([, input]) => input);
    this.span[1].addEventListener('change', () => this.showSpan());
    this.showSpan();
    this.button = document.createElement('button');
    Object.assign(this.button, { type: 'button', id: 'sweep-plate', textContent: 'Sweep plate height' });
    this.bar = document.createElement('progress');
    Object.assign(this.bar, { id: 'sweep-progress', max: 1, value: 0 });
    this.bar.setAttribute('aria-label', 'plate sweep progress');
    this.status = document.createElement('p');
    this.status.className = 'hint';
    this.status.id = 'sweep-status';
    this.plots = METRICS.map(([key, label]) => {
      const canvas = document.createElement('canvas');
      canvas.className = 'plot sweep-plot';
      canvas.id = `sweep-${key}`;
      canvas.setAttribute('role', 'img');
      canvas.setAttribute('aria-label', `${label} against the plate height`);
      container.append(canvas);
      return { key, plot: new Plot(canvas, { xLabel: 'plate above the lowest palm point [mm]', yLabel: label }) };
    });
    container.prepend(grid, this.button, this.bar, this.status);
    this.button.addEventListener('click', () => this.run());
  }

  acrossSwing() { return this.span[1].value === 'swing'; }

  // lo and hi only for a row above the lowest point; the count's field name follows the request's
  showSpan() {
    for (const input of [this.lo, this.hi]) input.disabled = this.acrossSwing();
    this.n.dataset.field = this.acrossSwing() ? 'heights_across_swing' : 'heights_above_lowest';
  }

  // The request's heights: a count across the swing, or [m] above the lowest palm point
  heightsField() {
    if (this.acrossSwing()) {
      const n = Math.round(Number(this.n.value));
      return n >= 1 ? { heights_across_swing: n } : null;
    }
    const heights = this.heights();
    return heights ? { heights_above_lowest: heights } : null;
  }

  // [m] above the lowest palm point
  heights() {
    const lo = Number(this.lo.value) / 1000, hi = Number(this.hi.value) / 1000, n = Math.round(Number(this.n.value));
    if (!(n >= 1) || !(hi >= lo)) return null;
    return Array.from({ length: n }, (_, k) => (n === 1 ? lo : lo + ((hi - lo) * k) / (n - 1)));
  }

  async run() {
    const scope = this.n.closest('form');
    clearErrors(scope, this.formError);
    if (!checkNumbers(scope)) return; // a field beside holds no number: nothing is sent
    const heights = this.heightsField();
    if (!heights) {
      showError(scope, { field: this.n.dataset.field, message: 'needs from <= to and at least one height' }, this.formError);
      return;
    }
    this.button.disabled = true;
    this.status.textContent = 'submitting…';
    try {
      const { result } = await runJob(this.live, 'plate_sweeps', { ...this.request(), ...heights }, {
        onProgress: (fraction, message) => { this.bar.value = fraction; this.status.textContent = message; },
      });
      this.show(result);
      this.status.textContent = `${result.points.length} heights; lowest palm point ${result.lowest_palm_z?.toFixed(3)} m`;
    } catch (error) {
      this.status.textContent = '';
      showError(scope, error, this.formError);
    } finally {
      this.button.disabled = false;
    }
  }

  // A stored sweep (#/plate_sweeps/12, the History tab): its plots, in view.
  showStored(job, result) {
    const section = this.button.closest('details');
    if (section) section.open = true;
    this.status.textContent = `job ${job}: ${result.points.length} plate heights (stored)`;
    this.show(result);
  }

  show(result) {
    const x = result.points.map((p) => (p.above_lowest ?? NaN) * 1000);
    for (const { key, plot } of this.plots) {
      const y = result.points.map((p) => (key === 'keeps_mode' ? Number(p.keeps_mode) : p[key] ?? NaN));
      plot.set([{ type: 'line', x, y, color: '#1f77b4' }, { type: 'scatter', x, y, color: '#1f77b4', radius: 3 }]);
      plot.canvas.dataset.points = String(plot.pointCount());
    }
  }
}
