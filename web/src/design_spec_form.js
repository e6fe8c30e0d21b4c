// The Design tab's form: the design spec of docs/api.md ("Design request") and the plain sweep of the design contract.
// Each sigma and equilibrium angle fixed or a range (DesignRange), the target, the search's budget or the sweep's grid.
import { DesignRange } from './design_range.js';
import { requestVariables } from './design_quantities.js';
import { shortJointNames } from './format.js';

const DEG = Math.PI / 180;
const AXES = { '+x': [1, 0, 0], '-x': [-1, 0, 0], '+y': [0, 1, 0], '-y': [0, -1, 0], '+z': [0, 0, 1], '-z': [0, 0, -1] };
const WEIGHTS = ['frequency', 'direction', 'stroke', 'straightness', 'stable'];
// A new range around a fixed angle: this far either side, inside the joint limits.
const RANGE_HALF_WIDTH_DEG = 15;

const $ = (id) => document.getElementById(id);
const round = (x) => Number(x.toFixed(3));

function angleBounds(joint) {
  const { lower, upper } = joint;
  return { min: Number.isFinite(lower) ? Math.ceil(lower / DEG) : -180, max: Number.isFinite(upper) ? Math.floor(upper / DEG) : 180, step: 0.5 };
}

function sigmaBounds(joints) {
  return { min: Math.max(...joints.map((j) => j.sigma_range_deg[0])), max: Math.min(...joints.map((j) => j.sigma_range_deg[1])), step: 0.1 };
}

// An optional number field: its number, or undefined when left empty (the key is then not sent).
const optionalNumber = (input) => (input.value.trim() === '' ? undefined : Number(input.value));

export class DesignSpecForm {
  constructor() {
    this.el = Object.fromEntries(['design-sigma-mode', 'design-sigma', 'design-eq-mode', 'design-eq', 'design-energy', 'design-frequency',
      'design-palm', 'design-palm-xyz', 'design-stroke', 'design-stable', 'design-generators', 'design-weights', 'design-kind',
      'design-search', 'design-sweep', 'design-samples', 'design-refine', 'design-seed', 'design-grid-0', 'design-grid-1', 'design-grid-1-row']
      .map((id) => [id, $(id)]));
    this.palmInputs = [...this.el['design-palm-xyz'].querySelectorAll('input')];
    this.model = null;
    this.sigma = [];
    this.equilibrium = [];
    this.onPalm = () => {};
    this.el['design-sigma-mode'].addEventListener('change', () => this.buildSigma(this.sigmaValues()));
    this.el['design-eq-mode'].addEventListener('change', () => this.buildEquilibrium(this.equilibrium.map((r) => r.fixed.value)));
    this.el['design-kind'].addEventListener('change', () => this.syncKind());
    this.el['design-palm'].addEventListener('change', () => {
      const axis = AXES[this.el['design-palm'].value];
      if (axis) this.palmInputs.forEach((input, i) => { input.value = String(axis[i]); });
      this.syncPalm();
    });
    for (const input of this.palmInputs) input.addEventListener('input', () => { this.el['design-palm'].value = 'custom'; this.onPalm(this.palmDirection()); });
    $('design-form').addEventListener('change', (event) => { if (event.target.classList.contains('design-ranged')) this.syncKind(); });
  }

  setModel(model) {
    this.model = model;
    const preset = model.presets[0];
    this.el['design-generators'].replaceChildren(...model.joints.map((_, i) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      Object.assign(box, { type: 'checkbox', checked: true, value: String(i + 1), id: `design-generator-${i + 1}` });
      label.append(box, `${i + 1}`);
      return label;
    }));
    this.el['design-sigma-mode'].value = 'one';
    this.el['design-eq-mode'].value = 'q_eq_deg';
    this.buildSigma(model.sigma_default_deg);
    // a first design: one sigma searched over its whole range (none when no element depends on sigma: linear springs),
    // the equilibrium a preset's
    this.sigma[0].setRanged(this.sigma[0].bounds.max > this.sigma[0].bounds.min);
    this.buildEquilibrium(preset ? preset.q_eq_deg : model.joints.map(() => 0));
    this.syncKind();
    this.syncPalm();
  }

  sigmaValues() {
    return this.sigma.length === 1 ? this.model.joints.map(() => this.sigma[0].fixed.value) : this.sigma.map((r) => r.fixed.value);
  }

  buildSigma(values_deg) {
    const joints = this.model.joints, names = shortJointNames(joints), shared = this.el['design-sigma-mode'].value === 'one';
    this.sigma = shared
      ? [new DesignRange({ field: 'sigma_deg', name: 'sigma', bounds: sigmaBounds(joints), value: round(Number(values_deg[0])),
        rangeFields: ['sigma_deg[0]', 'sigma_deg[1]'] })]
      : joints.map((joint, i) => new DesignRange({ field: `sigma_deg[${i}]`, name: names[i], title: joint.name, bounds: sigmaBounds([joint]),
        value: round(Number(values_deg[i])) }));
    this.el['design-sigma'].replaceChildren(...this.sigma.map((r) => r.el));
    this.syncKind();
  }

  buildEquilibrium(values_deg) {
    const vector = this.el['design-eq-mode'].value;
    const names = shortJointNames(this.model.joints);
    this.equilibrium = this.model.joints.map((joint, i) => {
      const bounds = angleBounds(joint), value = round(Number(values_deg[i]));
      const range = new DesignRange({ field: `${vector}[${i}]`, name: names[i], title: joint.name, bounds, value });
      range.setRange(Math.max(bounds.min, Math.round(value - RANGE_HALF_WIDTH_DEG)), Math.min(bounds.max, Math.round(value + RANGE_HALF_WIDTH_DEG)));
      return range;
    });
    this.el['design-eq'].replaceChildren(...this.equilibrium.map((r) => r.el));
    this.syncKind();
  }

  isSweep() {
    return this.el['design-kind'].value === 'sweep';
  }

  // Search: samples, refine and seed; sweep: one grid size per ranged variable (one or two of them).
  syncKind() {
    const sweep = this.isSweep();
    this.el['design-search'].hidden = sweep;
    this.el['design-sweep'].hidden = !sweep;
    this.el['design-grid-1-row'].hidden = this.rangedCount() < 2;
  }

  rangedCount() {
    return [...this.sigma, ...this.equilibrium].filter((r) => r.isRanged()).length;
  }

  syncPalm() {
    this.el['design-palm-xyz'].hidden = this.el['design-palm'].value === 'none';
    this.onPalm(this.palmDirection());
  }

  // The target palm direction [x, y, z] (base frame), or null when none is asked for.
  palmDirection() {
    return this.el['design-palm'].value === 'none' ? null : this.palmInputs.map((input) => Number(input.value));
  }

  // The palm direction dragged on the 3D view: three decimals, the axis menu says "custom".
  setPalmDirection(d) {
    this.el['design-palm'].value = 'custom';
    this.palmInputs.forEach((input, i) => { input.value = String(round(d[i])); });
    this.el['design-palm-xyz'].hidden = false;
  }

  target() {
    const t = { energy: Number(this.el['design-energy'].value) };
    const frequency = optionalNumber(this.el['design-frequency']), stroke = optionalNumber(this.el['design-stroke']);
    if (frequency !== undefined) t.frequency_hz = frequency;
    const palm = this.palmDirection();
    if (palm) t.palm_direction = palm;
    if (stroke !== undefined) t.min_stroke_m = stroke;
    if (this.el['design-stable'].value !== 'any') t.stable = this.el['design-stable'].value === 'true';
    const boxes = [...this.el['design-generators'].querySelectorAll('input')], chosen = boxes.filter((b) => b.checked).map((b) => Number(b.value));
    if (chosen.length !== boxes.length) t.generators = chosen;
    const weights = Object.fromEntries(WEIGHTS.map((w) => [w, optionalNumber(this.el['design-weights'].querySelector(`[data-field="target.weights.${w}"]`))])
      .filter(([, v]) => v !== undefined));
    if (Object.keys(weights).length) t.weights = weights;
    return t;
  }

  // The design request of docs/api.md for model id `model`; a sweep carries `grid` and no samples or refine.
  request(model) {
    const body = {
      model,
      sigma_deg: this.sigma.length === 1 ? this.sigma[0].value() : this.sigma.map((r) => r.value()),
      [this.el['design-eq-mode'].value]: this.equilibrium.map((r) => r.value()),
      target: this.target(),
    };
    if (this.isSweep()) {
      body.grid = [this.el['design-grid-0'], this.el['design-grid-1']].slice(0, Math.min(2, Math.max(1, this.rangedCount()))).map((i) => Number(i.value));
    } else {
      Object.assign(body, { samples: Number(this.el['design-samples'].value), refine: Number(this.el['design-refine'].value),
        seed: Number(this.el['design-seed'].value) });
    }
    return body;
  }

  // The form set to a design request as request() writes it (a stored design reopened): each variable fixed or
  // ranged as the request has it, the target, the search's budget or the sweep's grid.
  fill(body) {
    const pair = (v) => Array.isArray(v) && v.length === 2 && v.every((x) => typeof x === 'number');
    const setVariable = (range, v) => {
      range.setRanged(Array.isArray(v));
      if (Array.isArray(v)) range.setRange(v[0], v[1]); else range.fixed.value = String(v);
    };
    // a pair of numbers is one range for every joint (as requestVariables and the server read it)
    const shared = !Array.isArray(body.sigma_deg) || pair(body.sigma_deg);
    const sigma = shared ? [body.sigma_deg] : body.sigma_deg, vector = body.theta_deg ? 'theta_deg' : 'q_eq_deg';
    const middle = (v) => (Array.isArray(v) ? (v[0] + v[1]) / 2 : v);
    this.el['design-sigma-mode'].value = shared ? 'one' : 'each';
    this.buildSigma(this.model.joints.map((_, i) => middle(sigma[shared ? 0 : i])));
    sigma.forEach((v, i) => setVariable(this.sigma[i], v));
    this.el['design-eq-mode'].value = vector;
    this.buildEquilibrium(body[vector].map(middle));
    body[vector].forEach((v, i) => setVariable(this.equilibrium[i], v));
    this.fillTarget(body.target);
    this.el['design-kind'].value = body.grid ? 'sweep' : 'search';
    if (body.grid) body.grid.forEach((n, i) => { this.el[`design-grid-${i}`].value = String(n); });
    else for (const key of ['samples', 'refine', 'seed']) this.el[`design-${key}`].value = String(body[key]);
    this.syncKind();
  }

  fillTarget(t) {
    const text = (v) => (v === undefined ? '' : String(v));
    this.el['design-energy'].value = String(t.energy);
    this.el['design-frequency'].value = text(t.frequency_hz);
    this.el['design-stroke'].value = text(t.min_stroke_m);
    this.el['design-stable'].value = t.stable === undefined ? 'any' : String(t.stable);
    const axis = t.palm_direction && Object.keys(AXES).find((k) => AXES[k].every((x, i) => x === t.palm_direction[i]));
    this.el['design-palm'].value = !t.palm_direction ? 'none' : axis ?? 'custom';
    if (t.palm_direction) this.palmInputs.forEach((input, i) => { input.value = String(t.palm_direction[i]); });
    for (const box of this.el['design-generators'].querySelectorAll('input')) box.checked = !t.generators || t.generators.includes(Number(box.value));
    for (const w of WEIGHTS) this.el['design-weights'].querySelector(`[data-field="target.weights.${w}"]`).value = text(t.weights?.[w]);
    this.syncPalm();
  }

  // Why a sweep of this form cannot be sent ('' when it can): the contract's grid needs one or two ranged variables.
  sweepProblem() {
    const n = this.rangedCount();
    return !this.isSweep() || n === 1 || n === 2 ? ''
      : `a sweep maps one or two ranged variables: tick the range box of ${n === 0 ? 'one or two' : `at most two (${n} are ticked)`}`;
  }

  // The ranged variables of `body`, in spec order: the grid's axes.
  variables(body) {
    return requestVariables(body, this.model.joints.map((j) => j.name));
  }
}
