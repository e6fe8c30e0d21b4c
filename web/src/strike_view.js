// The Simulate tab's strike learning (README, Strike learning): its inputs, offered for Energy Pumping with impacts
// and sent as controller.strike, and after a run the miss distance per hit with the mean miss of the last third.
import { Plot } from './plot.js';
import { formatNumber } from './format.js';

// docs/study.md 5.2's target, for when the page knows no orbit to place it by: 5 mm beside candidate 1's natural hits.
const STUDY_TARGET_XY_M = [0.1553, -0.017];

// The last third of the hits, as docs/study.md's table takes it (all of them below three hits).
function lastThird(values) {
  return values.slice(values.length - (Math.floor(values.length / 3) || values.length));
}

export class StrikeView {
  constructor() {
    const el = (id) => document.getElementById(id);
    this.box = el('strike');
    this.on = el('strike-on');
    this.fields = el('strike-fields');
    this.target = ['x', 'y', 'z'].map((axis) => el(`strike-${axis}`));
    this.gain = el('strike-gain');
    this.hint = el('strike-hint');
    this.result = el('strike-result');
    this.summary = el('strike-summary');
    this.edited = false; // a target the user typed is kept; the default follows the plate and the target mode
    for (const input of this.target) input.addEventListener('input', () => { this.edited = true; });
    this.on.addEventListener('change', () => { this.fields.hidden = !this.on.checked; });
    const canvas = el('plot-strike');
    canvas.style.height = '180px'; // a fixed height: the form's column is no flex stack for the plot to fill
    this.plot = new Plot(canvas, { title: 'Strike learning', xLabel: 'hit', yLabel: 'miss distance [mm]', emptyText: 'no hit' });
  }

  // Offered only where the engine learns: Energy Pumping striking a plate.
  setAvailable(available) {
    this.box.hidden = !available;
  }

  // The target's default, on the plate at z_m: where the palm's lowest point on the target mode's orbit is (placed,
  // plateAboveOrbit's answer), where the hits land without learning; else docs/study.md's target.
  place(placed, z_m) {
    if (this.target.every((input) => input.value === '')) this.edited = false; // emptied: the default returns
    if (this.edited) return;
    const [x_m, y_m] = placed?.p_xy ?? STUDY_TARGET_XY_M;
    [x_m, y_m, z_m].forEach((v, i) => { this.target[i].value = Number.isFinite(v) ? v.toFixed(4) : ''; });
    this.hint.textContent = placed ? 'default: the palm\'s lowest point on the target mode\'s orbit, on the plate'
      : 'default: docs/study.md\'s target (compute the modes for the target mode\'s own hit point)';
  }

  // controller.strike, or null when not asked for.
  request() {
    if (this.box.hidden || !this.on.checked) return null;
    return { target: this.target.map((input) => Number(input.value)), gain: Number(this.gain.value) };
  }

  // result.strike (null without strike learning or without a hit) of a run that asked for it or not: the miss
  // distance per hit, or that there was no hit.
  show(strike, asked) {
    this.result.hidden = !strike && !asked;
    if (this.result.hidden) return;
    const miss_mm = (strike?.hits ?? []).map((hit) => hit.miss_distance * 1000);
    const hit = miss_mm.map((_, i) => i + 1);
    this.plot.set([{ type: 'scatter', x: hit, y: miss_mm, color: '#5fd38d', radius: 3, label: `${miss_mm.length} hits` }]);
    const last = lastThird(miss_mm);
    this.summary.textContent = last.length ? `mean miss over the last third (${last.length} hits): `
      + `${formatNumber(last.reduce((a, v) => a + v, 0) / last.length)} mm`
      : 'no hit: the palm never crossed the plate downwards (a plate above the palm\'s start is crossed upwards only)';
  }
}
