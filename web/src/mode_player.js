// The mode player: a generator and a point on it (energy slider), replayed as a looped brake orbit at true
// speed or slowed; the palm trail shows the whole orbit.
import { orbitOf, poseAt } from './orbits.js';

// "3: 2.05 Hz, elbow": a generator by its linear frequency and dominant joint (mode numbers alone mean little).
export function generatorLabel(result, model, index) {
  const linear = result?.linear_modes?.find((m) => m.index === index);
  return linear ? `${index}: ${linear.frequency_hz.toFixed(2)} Hz, ${model.joints[linear.dominant_joint]?.name ?? ''}` : `generator ${index}`;
}

export class ModePlayer {
  constructor({ view, caption, onSelect }) {
    this.view = view;
    this.caption = caption;
    this.onSelect = onSelect; // (selection) when the user picks another generator or energy
    this.el = Object.fromEntries(['play-generator', 'play-energy', 'play-energy-value', 'play-speed', 'play-toggle']
      .map((id) => [id, document.getElementById(id)]));
    this.result = null;
    this.model = null;
    this.selection = null;
    this.orbit = null;
    this.t = 0;
    this.playing = true;
    this.el['play-generator'].addEventListener('change', () => {
      const index = Number(this.el['play-generator'].value);
      const g = this.generator(index);
      this.select({ generator: index, point: Math.min(Number(this.el['play-energy'].value), g.points.length - 1) });
    });
    this.el['play-energy'].addEventListener('input', () =>
      this.select({ generator: this.selection.generator, point: Number(this.el['play-energy'].value) }));
    this.el['play-toggle'].addEventListener('click', () => this.setPlaying(!this.playing));
  }

  generator(index) {
    return this.result?.generators.find((g) => g.index === index);
  }

  setPlaying(playing) {
    this.playing = playing;
    this.el['play-toggle'].textContent = playing ? 'Pause' : 'Play';
    this.el['play-toggle'].setAttribute('aria-pressed', String(playing));
  }

  // Nothing to replay (a new model): the arm keeps whatever pose it is given.
  clear() {
    this.result = null;
    this.selection = null;
    this.orbit = null;
    this.el['play-generator'].replaceChildren();
    this.el['play-generator'].disabled = true;
    this.el['play-energy'].disabled = true;
    this.el['play-energy-value'].textContent = '–';
  }

  setResult(result, model) {
    this.result = result;
    this.model = model;
    const select = this.el['play-generator'];
    select.replaceChildren(...result.generators.filter((g) => g.points.length)
      .map((g) => new Option(generatorLabel(result, model, g.index), String(g.index))));
    select.disabled = select.options.length === 0;
    this.el['play-energy'].disabled = select.disabled;
  }

  // Shows generator point {generator, point}; tells onSelect when the user caused it.
  select(selection, { fromUser = true } = {}) {
    const g = this.generator(selection.generator);
    if (!g || !g.points.length) return;
    const point = Math.max(0, Math.min(selection.point, g.points.length - 1));
    this.selection = { generator: g.index, point };
    this.el['play-generator'].value = String(g.index);
    this.el['play-energy'].max = String(g.points.length - 1);
    this.el['play-energy'].value = String(point);
    const p = g.points[point];
    this.el['play-energy-value'].textContent = `${p.energy.toFixed(3)} J`;
    this.el['play-energy'].setAttribute('aria-valuetext', `${p.energy.toFixed(3)} joule, ${p.frequency_hz.toFixed(2)} hertz`);
    this.orbit = orbitOf(g, point);
    if (this.orbit) {
      const step = Math.max(1, Math.floor(this.orbit.q.length / 200));
      this.view.trailFromPoses(this.orbit.q.filter((_, s) => s % step === 0).concat([this.orbit.q[0]]));
    } else {
      this.view.clearTrail();
      this.view.setPose(p.q_plus);
    }
    this.caption.textContent = [
      `generator ${g.index}, point ${point + 1} of ${g.points.length}`,
      `E = ${p.energy.toFixed(3)} J   f = ${p.frequency_hz.toFixed(3)} Hz   T = ${p.period.toFixed(3)} s`,
      `${p.stable ? 'stable' : 'unstable'}, ${p.within_limits ? 'within joint limits' : 'outside joint limits'}, `
        + `${p.within_deflection_bounds ? 'within deflection bounds' : 'beyond deflection bounds'}`,
      this.orbit ? '' : 'orbit samples arrive with the finished result',
    ].filter(Boolean).join('\n');
    if (fromUser) this.onSelect(this.selection);
  }

  // Advances the replay by dt_s of wall time and poses the arm.
  tick(dt_s) {
    if (!this.orbit) return;
    if (this.playing) this.t += dt_s * Number(this.el['play-speed'].value);
    this.view.setPose(poseAt(this.orbit, this.t));
  }
}
