// The Design tab (issue 11): the spec form, Run (a search or a plain sweep, POST /api/designs), the progress bar, the
// live map of the evaluated setups (design_sample messages as they come, the result's samples at the end) and the
// ranked candidates; a click on a candidate opens its modes (onOpen).
import { runJob } from './jobs.js';
import { JobPanel } from './job_panel.js';
import { JOB_KINDS } from './routes.js';
import { DesignSpecForm } from './design_spec_form.js';
import { DesignMap } from './design_map.js';
import { showCandidates, markCandidate } from './design_candidates.js';
import { sampleVariables } from './design_quantities.js';
import { setResultLinks } from './download_link.js';

// A stored result's spec as the form can show it: the page's own requests name sigma_deg and q_eq_deg or theta_deg;
// one posted by a script or a spec file may leave them to the model's defaults, which the form does not guess.
function fillableSpec(result) {
  const spec = result.spec;
  return spec && spec.target && spec.sigma_deg !== undefined && Array.isArray(spec.q_eq_deg ?? spec.theta_deg) ? spec : null;
}

export class DesignPanel extends JobPanel {
  // onOpen(candidate): a candidate row was clicked; onDone(job, result): a result is on screen.
  constructor({ live, setup, onOpen, onDone }) {
    super({ live, setup, prefix: 'design', ids: ['design-form', 'design-run', 'design-cancel', 'design-candidates', 'design-csv', 'design-summary'] });
    this.onOpen = onOpen;
    this.onDone = onDone;
    this.form = new DesignSpecForm();
    this.job = null;
    this.map = new DesignMap({ canvas: document.getElementById('design-map'), x: document.getElementById('design-x'), y: document.getElementById('design-y'),
      color: document.getElementById('design-color'), legend: document.getElementById('design-legend'), readout: document.getElementById('design-readout') },
    (sample) => markCandidate(this.el['design-candidates'], sample.index));
    this.el['design-form'].addEventListener('submit', (event) => { event.preventDefault(); this.run(); });
    this.el['design-cancel'].addEventListener('click', () => this.cancel());
  }

  setModel(model) {
    this.form.setModel(model);
    this.clear();
  }

  request() {
    return this.form.request(this.setup.el.model.value);
  }

  clear() {
    this.tag.clear();
    this.show(null, this.form.variables(this.request()));
    this.progress(0, '');
  }

  // The result (or null while one is computed) and the variables its map offers first.
  show(result, variables) {
    this.map.setVariables(variables);
    this.map.setSamples(result ? result.samples : []);
    showCandidates(this.el['design-candidates'], result, (c) => this.onOpen(c));
    this.el['design-summary'].textContent = !result ? ''
      : `${result.candidates.length} candidates from ${result.samples.length} setups, ${result.timing.evaluations} continuations in `
        + `${result.timing.seconds.toFixed(1)} s${result.message ? `: ${result.message}` : ''}`;
  }

  async run() {
    // a folded section with a field the browser finds invalid unfolds: the refusal beside that field is then seen
    for (const section of this.el['design-form'].querySelectorAll('details')) if (section.querySelector(':invalid')) section.open = true;
    if (!this.readyToSend()) return;
    const problem = this.form.sweepProblem();
    if (problem) { this.showError({ field: 'grid', message: problem }); this.progress(0, 'not sent: see the note beside the grid'); return; }
    const body = this.request(), key = JSON.stringify(body), variables = this.form.variables(body);
    const label = `${this.setup.modelName()}, ${body.grid ? `sweep ${body.grid.join(' x ')}` : `${body.samples} samples`}, ${body.target.energy} J`;
    this.show(null, variables);
    this.setCsv(null);
    await this.track({ label, key, run: this.el['design-run'], cancel: this.el['design-cancel'] }, async (onStarted) => {
      const { job, result, cached } = await runJob(this.live, JOB_KINDS.design.route, body, {
        onStarted,
        onProgress: (f, m) => this.progress(f, m),
        onMessage: (m) => { if (m.type === 'design_sample') this.sampled(m); },
      });
      this.show(result, variables);
      this.progress(1, `${result.samples.length} setups in ${result.timing.seconds.toFixed(1)} s${cached ? ' (cached)' : ''}`);
      this.tag.show(`job ${job}:`, label, key);
      this.setCsv(job);
      this.onDone(job, result);
    });
  }

  setCsv(job) {
    setResultLinks(job, 'design', [[this.el['design-csv'], 'csv']]);
  }

  // One evaluated setup, as it is evaluated: on the map at once; a new best one is named on the progress line.
  sampled(message) {
    this.map.add(message.sample);
    if (message.new_best) this.el['design-message'].textContent = `new best: ${this.map.describe(message.sample)}`;
  }

  // A stored result reopened from the history or a URL: the form gets the spec the result keeps; its map offers the
  // variables its samples vary.
  showStored(job, result, entry) {
    const spec = fillableSpec(result);
    if (spec) this.form.fill(spec);
    this.show(result, sampleVariables(result.samples, result.joints));
    this.progress(1, `job ${job} from the result store${spec ? ', its spec in the form'
      : '; its spec leaves sigma or the equilibrium to the model\'s defaults (or it was stored before results kept their spec): the form is as it was'}`);
    this.tagStored(job, entry);
    this.setCsv(job);
  }
}
