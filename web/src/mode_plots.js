// The modes plots: the generator on a joint pair (both sub-generators, joint-limit and deflection-bound boxes,
// the chosen orbit), frequency against energy for every generator, and the chosen generator's eigenmanifold.
import { Plot } from './plot.js';
import { ManifoldView } from './manifold_view.js';
import { orbitOf } from './orbits.js';
import { generatorColor } from './colors.js';
import { shortJointNames } from './format.js';

const DEG = 180 / Math.PI;

// The link range the elastic deflection bounds allow per joint, theta_0 - upper <= q <= theta_0 - lower on
// phi = theta - q (physics.md 1.1); an unbounded side is null, and so is the whole box when the result lacks it.
export function deflectionBox(result) {
  const eq = result?.equilibrium;
  const bounds = eq?.deflection_bound;
  if (!eq?.theta || !bounds) return null;
  return eq.theta.map((theta, i) => [bounds[i][1] === null ? null : theta - bounds[i][1],
    bounds[i][0] === null ? null : theta - bounds[i][0]]);
}

export class ModePlots {
  constructor(onPick) {
    this.generatorPlot = new Plot(document.getElementById('plot-generator'), { equalAspect: true, emptyText: 'press Compute' });
    this.frequencyPlot = new Plot(document.getElementById('plot-frequency'),
      { title: 'Frequency against energy', xLabel: 'energy E [J]', yLabel: 'frequency [Hz]', emptyText: 'press Compute' });
    this.manifold = new ManifoldView(document.getElementById('manifold-view'));
    this.generatorPlot.onPick(onPick);
    this.frequencyPlot.onPick(onPick);
    this.pair = ['pair-x', 'pair-y', 'manifold-k'].map((id) => document.getElementById(id));
    for (const select of this.pair) select.addEventListener('change', () => this.draw());
    this.velocityChosen = false; // a velocity axis the user picked stays when another generator is chosen
    this.pair[2].addEventListener('change', () => { this.velocityChosen = true; });
    this.model = null;
    this.result = null;
    this.selection = null;
  }

  setModel(model) {
    this.model = model;
    this.pair.forEach((select, c) => {
      const names = shortJointNames(model.joints);
      select.replaceChildren(...model.joints.map((j, i) => Object.assign(new Option(names[i], String(i)), { title: j.name })));
      select.value = String([0, model.dof - 1, model.dof - 1][c]);
    });
    this.velocityChosen = false;
    this.update(null, null); // the empty plots' axes name the new model's joints at once
  }

  // The pair of joints the chosen generator moves most, and its dominant joint for the velocity axis.
  choosePair(generator) {
    const points = generator.points;
    if (points.length < 2) return;
    const spread = this.model.joints.map((_, i) => {
      const v = points.flatMap((p) => [p.q_plus[i], p.q_minus[i]]);
      return Math.max(...v) - Math.min(...v);
    });
    const order = spread.map((s, i) => [s, i]).sort((a, b) => b[0] - a[0]).map(([, i]) => i);
    this.pair[0].value = String(Math.min(order[0], order[1]));
    this.pair[1].value = String(Math.max(order[0], order[1]));
    if (!this.velocityChosen) this.pair[2].value = String(order[0]);
  }

  update(result, selection, { choosePair = false } = {}) {
    this.result = result;
    this.selection = selection;
    const chosen = result?.generators.find((g) => g.index === selection?.generator);
    if (choosePair && chosen) this.choosePair(chosen);
    this.draw();
  }

  draw() {
    const result = this.result, selection = this.selection, model = this.model;
    if (!model) return;
    const [i, j, k] = this.pair.map((s) => Number(s.value));
    const names = model.joints.map((jt) => jt.name);
    const generators = result?.generators ?? [];
    const chosen = generators.find((g) => g.index === selection?.generator);

    const series = [];
    const limits = model.joints.map((jt) => [jt.lower * DEG, jt.upper * DEG]);
    series.push({ type: 'rect', x: limits[i], y: limits[j], color: '#8a97a8', dash: [5, 4], label: 'joint limits', ignoreExtent: true });
    const box = deflectionBox(result);
    if (box && [...box[i], ...box[j]].every((v) => v !== null)) series.push({ type: 'rect', x: box[i].map((v) => v * DEG), y: box[j].map((v) => v * DEG),
      color: '#ffb347', dash: [3, 3], label: 'deflection bounds' });
    for (const g of generators) {
      if (g === chosen) continue;
      for (const key of ['q_plus', 'q_minus']) series.push({ type: 'line', x: g.points.map((p) => p[key][i] * DEG),
        y: g.points.map((p) => p[key][j] * DEG), color: generatorColor(g.index, 1), width: 1, dash: [2, 3] });
    }
    if (chosen) {
      ['q_plus', 'q_minus'].forEach((key, sub) => {
        const x = chosen.points.map((p) => p[key][i] * DEG), y = chosen.points.map((p) => p[key][j] * DEG);
        const color = generatorColor(chosen.index, sub);
        series.push({ type: 'line', x, y, color, width: 2, dash: sub ? [7, 3] : [], label: `generator ${chosen.index}.${sub + 1}` });
        series.push({ type: 'scatter', x, y, color, radius: 2.5, pickable: true, pickId: chosen.index });
      });
      const orbit = orbitOf(chosen, selection.point);
      if (orbit) series.push({ type: 'line', x: orbit.q.map((q) => q[i] * DEG), y: orbit.q.map((q) => q[j] * DEG), color: '#ffffff', width: 1.5 });
      const p = chosen.points[selection.point];
      if (p) series.push({ type: 'scatter', x: [p.q_plus[i] * DEG, p.q_minus[i] * DEG], y: [p.q_plus[j] * DEG, p.q_minus[j] * DEG],
        color: '#ffffff', radius: 5, hollow: true });
    }
    if (result?.equilibrium?.q) series.push({ type: 'scatter', x: [result.equilibrium.q[i] * DEG], y: [result.equilibrium.q[j] * DEG],
      color: '#ffffff', radius: 3.5, label: 'q_eq' });
    this.generatorPlot.options.title = chosen ? `Generator ${chosen.index}` : 'Generators';
    this.generatorPlot.options.xLabel = `${names[i]} [deg]`;
    this.generatorPlot.options.yLabel = `${names[j]} [deg]`;
    this.generatorPlot.set(series);

    const freq = [], marks = { unstable: [], branch: [] };
    const mark = (kind, points, style) => {
      if (points.length) marks[kind].push({ type: 'scatter', x: points.map((p) => p.energy), y: points.map((p) => p.frequency_hz),
        hollow: true, width: 1, ...style, label: marks[kind].length ? undefined : style.label });
    };
    for (const g of generators) {
      const x = g.points.map((p) => p.energy), y = g.points.map((p) => p.frequency_hz), color = generatorColor(g.index);
      const width = g === chosen ? 2.5 : 1.5;
      // A switched branch leaves from the branch point (the last point before it) dashed.
      const first = g.points.findIndex((p) => p.switched_branch), end = first < 0 ? x.length : first;
      freq.push({ type: 'line', x: x.slice(0, end), y: y.slice(0, end), color, width, label: `G${g.index}` });
      if (first > 0) freq.push({ type: 'line', x: x.slice(first - 1), y: y.slice(first - 1), color, width, dash: [6, 4],
        label: `G${g.index} switched` });
      freq.push({ type: 'scatter', x, y, color, radius: g === chosen ? 3 : 2, pickable: true, pickId: g.index });
      mark('unstable', g.points.filter((p) => p.stable === false), { color: '#ff6b6b', radius: 4.5, label: 'unstable' });
      mark('branch', g.points.filter((p) => p.branch_point), { color: '#ffd166', radius: 7, width: 1.5, label: 'branch point' });
    }
    freq.push(...marks.unstable, ...marks.branch);
    const p = chosen?.points[selection.point];
    if (p) freq.push({ type: 'scatter', x: [p.energy], y: [p.frequency_hz], color: '#ffffff', radius: 6, hollow: true });
    this.frequencyPlot.set(freq);

    this.manifold.show(chosen, selection?.point, [i, j, k], names);
  }

  render() {
    this.manifold.render();
  }
}
