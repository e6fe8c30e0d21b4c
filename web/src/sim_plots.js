// The simulation's live plots: energy against E_d, joint positions, palm rest points (study Fig. 4.9).
import { Plot } from './plot.js';
import { JOINT_COLORS } from './colors.js';

const DEG = 180 / Math.PI;

// Palm positions where the motion turns at the bottom: local minima of the palm height, or the downward
// crossings of the plate height z* when impacts are on.
export function restPoints(tcp, plateZ_m = null) {
  const out = [];
  for (let s = 1; s + 1 < tcp.length; ++s) {
    const [a, b, c] = [tcp[s - 1][2], tcp[s][2], tcp[s + 1][2]];
    const hit = plateZ_m === null ? b < a && b <= c : a >= plateZ_m && b < plateZ_m;
    if (hit) out.push(tcp[s]);
  }
  return out;
}

// The engine's events (result.events: {t, kind, joint, message}) as vertical lines, one series per kind of marker.
const EVENT_MARKS = {
  controller_switch: ['switch', '#f2c94c'],
  contact_begin: ['contact', '#56cfe1'],
  contact_end: ['contact', '#56cfe1'],
  joint_limit_reached: ['joint limit', '#ff6b6b'],
  joint_limit_left: ['joint limit', '#ff6b6b'],
  deflection_bound: ['deflection bound', '#ff8fb1'],
};

export function eventSeries(events) {
  const byLabel = new Map();
  for (const e of events) {
    const [label, color] = EVENT_MARKS[e.kind] ?? [e.kind, '#ffffff'];
    if (!byLabel.has(label)) byLabel.set(label, { type: 'line', x: [], y: [], color, width: 1, dash: [3, 3], label, ignoreExtent: true, marker: true });
    const s = byLabel.get(label);
    s.x.push(e.t, e.t, NaN);
    s.y.push(-1e9, 1e9, NaN);
  }
  return [...byLabel.values()];
}

// Unbiased standard deviation (study 4.15 is its square).
function std(values) {
  const mean = values.reduce((a, b) => a + b, 0) / values.length;
  return Math.sqrt(values.reduce((a, v) => a + (v - mean) ** 2, 0) / (values.length - 1));
}

export class SimPlots {
  constructor() {
    this.energy = new Plot(document.getElementById('plot-energy'),
      { title: 'Energy', xLabel: 't [s]', yLabel: 'E [J]', emptyText: 'press Run' });
    this.joints = new Plot(document.getElementById('plot-joints'),
      { title: 'Joint positions', xLabel: 't [s]', yLabel: 'q [deg]', emptyText: 'press Run' });
    this.palm = new Plot(document.getElementById('plot-palm'),
      { title: 'Palm at its rest points', xLabel: 'x [mm]', yLabel: 'y [mm]', equalAspect: true, emptyText: 'no rest point yet' });
  }

  // frames: {t: [], E: [], E_d: [], q: [[]], tcp: [[]]}; cursor: the frame index shown (playback) or null;
  // palmMarks: the engine's rest-point palm positions, or null to find them in the frames.
  update(frames, names, { palmMarks = null, events = [], plateZ_m = null, cursor = null, duration_s = null } = {}) {
    const xRange = duration_s ? [0, duration_s] : null;
    const e = [{ type: 'line', x: frames.t, y: frames.E, color: '#4aa3ff', width: 1.5, label: 'E' }];
    if (frames.E_d.some((v) => v !== null)) e.push({ type: 'line', x: frames.t, y: frames.E_d.map((v) => v ?? NaN),
      color: '#ffb347', dash: [6, 4], label: 'E_d' });
    const marker = [...eventSeries(events), ...(cursor === null ? [] : [{ type: 'line', x: [frames.t[cursor], frames.t[cursor]], y: [-1e9, 1e9],
      color: '#ffffff', width: 1, ignoreExtent: true, marker: true }])];
    this.energy.set([...e, ...marker], { xRange });
    for (const plot of [this.energy, this.joints]) plot.canvas.dataset.events = String(events.length);
    this.joints.set([...names.map((name, i) => ({ type: 'line', x: frames.t, y: frames.q.map((q) => q[i] * DEG),
      color: JOINT_COLORS[i % JOINT_COLORS.length], width: 1.2, label: name })), ...marker], { xRange });
    const rest = palmMarks ?? restPoints(frames.tcp, plateZ_m);
    const x = rest.map((p) => p[0] * 1000), y = rest.map((p) => p[1] * 1000);
    const spread = rest.length > 1 ? `, std x ${std(x).toFixed(2)} mm, y ${std(y).toFixed(2)} mm` : '';
    this.palm.set([{ type: 'scatter', x, y, color: '#5fd38d', radius: 3, label: `${rest.length} rest points${spread}` }]);
  }
}
