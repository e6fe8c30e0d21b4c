// The Compare tab: EP, ESP tracking and the non-modal baseline on one target (nnm compare), shown as the
// study's table with a bar per cell (longest bar = largest value in the column; green = the best).
import { runJob } from './jobs.js';
import { clearErrors, showError } from './field_errors.js';

const COLUMNS = [
  ['distance_to_mode', 'distance to mode [rad]'],
  ['palm_var_xy', 'palm variance x+y [m²]'],
  ['mechanical_power', 'mech. power W [W]'],
  ['energy_error', 'energy error [J]'],
];
const NAMES = { energy_pumping: 'Energy Pumping', esp_tracking: 'ESP tracking', non_modal: 'non-modal baseline' };

// A cell's value as one number (variances summed over x and y, errors by magnitude); null where undefined.
const scalar = (v) => {
  if (Array.isArray(v)) return v.some((x) => x === null) ? null : v.reduce((a, b) => a + b, 0);
  return v === null || v === undefined ? null : Math.abs(Number(v));
};
const format = (v) => (v === 0 ? '0' : v < 1e-2 || v >= 1e4 ? v.toExponential(2) : v.toFixed(3));

export class ComparePanel {
  constructor({ live, setup }) {
    this.live = live;
    this.setup = setup;
    this.scope = document.querySelector('.sidebar');
    this.el = Object.fromEntries(['compare-form', 'cmp-generator', 'cmp-energy', 'cmp-friction', 'compare', 'cmp-progress',
      'cmp-percent', 'cmp-message', 'cmp-error', 'compare-table'].map((id) => [id, document.getElementById(id)]));
    this.el['compare-form'].addEventListener('submit', (event) => { event.preventDefault(); this.run(); });
  }

  setTarget(generator, energy_J) {
    this.el['cmp-generator'].value = String(generator);
    this.el['cmp-energy'].value = energy_J.toPrecision(3);
  }

  progress(fraction, message) {
    this.el['cmp-progress'].value = fraction;
    this.el['cmp-percent'].textContent = `${Math.round(fraction * 100)} %`;
    if (message) this.el['cmp-message'].textContent = message;
  }

  async run() {
    clearErrors(this.scope, this.el['cmp-error']);
    const body = { ...this.setup.fields(), generator: Number(this.el['cmp-generator'].value),
      energy: Number(this.el['cmp-energy'].value), friction: this.el['cmp-friction'].value };
    this.el.compare.disabled = true;
    this.progress(0, 'submitting…');
    try {
      const { result } = await runJob(this.live, 'comparisons', body, { onProgress: (f, m) => this.progress(f, m) });
      this.table(result.rows); // nnm compare --out: one row of metrics per controller
      this.progress(1, 'done');
    } catch (error) {
      this.progress(0, 'failed');
      showError(this.scope, error, this.el['cmp-error']);
    } finally {
      this.el.compare.disabled = false;
    }
  }

  table(rows) {
    const columns = COLUMNS.filter(([key]) => rows.some((r) => r[key] !== undefined));
    const values = columns.map(([key]) => rows.map((r) => scalar(r[key])).filter((v) => v !== null));
    const max = values.map((v) => Math.max(...v, 1e-300)), min = values.map((v) => Math.min(...v));
    const table = document.createElement('table');
    table.innerHTML = `<thead><tr><th>controller</th>${columns.map(([, text]) => `<th>${text}</th>`).join('')}</tr></thead>`;
    const body = document.createElement('tbody');
    for (const row of rows) {
      const tr = document.createElement('tr');
      const stopped = row.stop_reason && row.stop_reason !== 'completed' ? `<br><small class="stopped">stopped: ${row.stop_reason.replaceAll('_', ' ')}</small>` : '';
      tr.innerHTML = `<td>${NAMES[row.controller] ?? row.controller}${stopped}</td>` + columns.map(([key], c) => {
        const v = scalar(row[key]);
        if (v === null) return '<td>–</td>';
        return `<td class="bar-cell"><div class="bar${v === min[c] ? ' best' : ''}" style="width:${(100 * v / max[c]).toFixed(1)}%"></div>`
          + `<span>${format(v)}</span></td>`;
      }).join('');
      body.append(tr);
    }
    table.append(body);
    this.el['compare-table'].replaceChildren(table);
  }
}
