// The Modes tab: which generators, energy limit and point budget; Compute runs a modes job, fills the result
// as points stream in, and keeps the chosen mode (generator index, point index).
import { runJob } from './jobs.js';
import { JobPanel } from './job_panel.js';
import { setupLabel } from './result_tag.js';
import { JOB_KINDS } from './routes.js';

export class ModesPanel extends JobPanel {
  constructor({ live, setup, onStart, onResult, onDone }) {
    super({ live, setup, prefix: 'modes', ids: ['modes-form', 'generator-checks', 'max-energy', 'max-points', 'at-branch-point', 'compute', 'compute-cancel',
      'modes-summary'] });
    this.onResult = onResult; // (result, {final}) on every new point and at the end
    this.onStart = onStart; // a new computation begins: the old result leaves the screen
    this.onDone = onDone; // (job, result) a result is on screen
    this.job = null;
    this.el['modes-form'].addEventListener('submit', (event) => { event.preventDefault(); this.compute(); });
    this.el['compute-cancel'].addEventListener('click', () => this.cancel());
  }

  setModel(model) {
    this.el['generator-checks'].replaceChildren(...model.joints.map((_, i) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.value = String(i + 1);
      box.id = `generator-${i + 1}`;
      label.append(box, `${i + 1}`);
      return label;
    }));
  }

  request() {
    const boxes = [...this.el['generator-checks'].querySelectorAll('input')];
    const chosen = boxes.filter((b) => b.checked).map((b) => Number(b.value));
    return {
      ...this.setup.fields(),
      generators: chosen.length === boxes.length ? 'all' : chosen,
      max_energy: Number(this.el['max-energy'].value),
      max_points: Number(this.el['max-points'].value),
      at_branch_point: this.el['at-branch-point'].value,
    };
  }

  clear() {
    this.tag.clear();
    this.el['modes-summary'].replaceChildren();
    this.progress(0, '');
  }

  // A live slider was let go: the linear modes on screen are the setup's, Compute traces its nonlinear generators.
  offerCompute() {
    if (this.el.compute.disabled) return; // a computation runs: its own progress stays on the line
    this.el.compute.classList.add('suggested');
    this.progress(0, 'linear modes of this setup shown: Compute traces its nonlinear generators');
  }

  async compute() {
    this.el.compute.classList.remove('suggested');
    document.getElementById('model-error').textContent = '';
    if (!this.readyToSend()) return;
    const body = this.request(), key = JSON.stringify(body);
    const label = `${setupLabel(body, this.setup.modelName())}, up to ${body.max_energy} J`;
    const live = { equilibrium: null, linear_modes: [], generators: [] };
    this.onStart();
    await this.track({ label, key, run: this.el.compute, cancel: this.el['compute-cancel'] }, async (onStarted) => {
      const { job, result, cached } = await runJob(this.live, JOB_KINDS.modes.route, body, {
        onStarted,
        onProgress: (f, m) => this.progress(f, m),
        onPoint: (index, point) => {
          let g = live.generators.find((x) => x.index === index);
          if (!g) { g = { index, points: [] }; live.generators.push(g); live.generators.sort((a, b) => a.index - b.index); }
          g.points.push(point);
          this.onResult(live, { final: false });
        },
      });
      const points = result.generators.reduce((n, g) => n + g.points.length, 0);
      this.progress(1, `${points} points in ${result.timing?.seconds?.toFixed(2) ?? '?'} s${cached ? ' (cached)' : ''}`);
      this.tag.show(`job ${job}:`, label, key);
      this.onResult(result, { final: true });
      this.onDone(job, result);
    });
  }

  // A stored result reopened from the history or a URL: entry is its GET /api/jobs entry.
  showStored(job, result, entry) {
    this.progress(1, `job ${job} from the result store`);
    this.tagStored(job, entry);
    this.onResult(result, { final: true });
  }

  // The summary table: one row per generator with its linear frequency, dominant joint and stop reason.
  summarize(result, model, selection, colorOf) {
    if (!result) { this.el['modes-summary'].replaceChildren(); return; }
    const rows = result.generators.map((g) => {
      const linear = result.linear_modes?.find((m) => m.index === g.index);
      const last = g.points.at(-1);
      const tr = document.createElement('tr');
      if (g.index === selection?.generator) tr.className = 'chosen';
      const cells = [
        `<span class="swatch" style="background:${colorOf(g.index)}"></span>${g.index}`,
        linear ? linear.frequency_hz.toFixed(2) : '–',
        linear ? model.joints[linear.dominant_joint]?.name ?? linear.dominant_joint : '–',
        String(g.points.length),
        last ? last.energy.toFixed(2) : '–',
        (g.stop_reason ?? '…').replaceAll('_', ' '),
      ];
      tr.innerHTML = cells.map((c) => `<td>${c}</td>`).join('');
      return tr;
    });
    const table = document.createElement('table');
    table.innerHTML = '<caption class="visually-hidden">generators</caption><thead><tr><th>gen</th><th>f0 [Hz]</th><th>dominant</th>'
      + '<th>pts</th><th>E max [J]</th><th>stopped by</th></tr></thead>';
    const body = document.createElement('tbody');
    body.append(...rows);
    table.append(body);
    this.el['modes-summary'].replaceChildren(table);
  }
}
