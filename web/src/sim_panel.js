// The Simulate tab: controller and its parameters, target mode and energy, friction, impacts, duration; Run streams
// pose frames into the arm and the live plots; a finished run can be replayed with play, pause and a time slider.
import { api } from './api.js';
import { runJob, StoppedError } from './jobs.js';
import { JobPanel } from './job_panel.js';
import { SimPlots } from './sim_plots.js';
import { setupLabel } from './result_tag.js';
import { plateAboveOrbit } from './plate.js';
import { formatNumber } from './format.js';
import { setResultLinks } from './download_link.js';
import { JOB_KINDS } from './routes.js';
import { StrikeView } from './strike_view.js';

// Parameters per controller (physics.md 3); an empty value leaves the server's default; an array of values is a choice.
const PARAMETERS = {
  free: [['d', 'link damping d [N m s/rad]', 0.1]],
  link_damping_regulation: [['K_E', 'gain K_E', 0.2]],
  pd_hold: [['kp', 'Kp [N m/rad]', 8000], ['kd', 'Kd [N m s/rad]', 100]],
  energy_pumping: [['eps', 'eps', ''], ['v_s', 'v_s [rad²/s] (empty: the orbit\'s peak)', '']],
  esp_tracking: [['K_theta', 'K_theta [N m/rad]', ''], ['D_theta', 'D_theta [N m s/rad]', ''], ['D', 'link D [N m s/rad]', ''],
    ['reference', 'reference (seamed: the study\'s)', ['fourier', 'seamed']], ['reference_step', 'seamed reference step h [s]', '']],
  non_modal: [],
};

function emptyFrames() {
  return { t: [], E: [], E_d: [], q: [], tcp: [] };
}

// Each metric's unit (result.metrics); palm_samples is a count.
const METRIC_UNITS = {
  settle_time: 's', energy_error_ss: 'J', energy_error_mean: 'J', energy_error_band: 'J', distance_to_mode: 'rad',
  palm_var_xy: 'm²', palm_samples: 'samples', mechanical_power: 'W', energy_balance_error: 'J', final_energy: 'J',
  saturated_time: 's per joint', saturation_count: 'saturations per joint',
};

// A number to 3 significant figures, null (not defined for this run) as a dash.
function formatValue(value) {
  if (Array.isArray(value)) return value.map(formatValue).join(', ');
  if (value === null || value === undefined) return '–';
  if (typeof value !== 'number') return String(value);
  return formatNumber(value);
}

// "5.00 s", "x 1.2e-5, y 3.4e-6 m²", "412 samples".
function formatMetric(key, value) {
  const unit = METRIC_UNITS[key] ?? '';
  if (key === 'palm_samples') return `${value} ${unit}`;
  if ([value].flat().every((v) => v === null || v === undefined)) return '–'; // not defined for this run
  const text = key === 'palm_var_xy' && Array.isArray(value) ? `x ${formatValue(value[0])}, y ${formatValue(value[1])}`
    : key === 'energy_error_band' && Array.isArray(value) ? `${formatValue(value[0])} .. ${formatValue(value[1])}` : formatValue(value);
  return text === '–' ? text : `${text} ${unit}`.trim();
}

function numberInput(value) {
  const input = document.createElement('input');
  input.type = 'number';
  input.step = 'any';
  input.value = String(value);
  input.placeholder = 'default';
  input.dataset.optional = 'true'; // empty leaves the server's default
  return input;
}

function choiceInput(values) {
  const select = document.createElement('select');
  select.append(...values.map((v) => new Option(v, v)));
  return select;
}

export class SimPanel extends JobPanel {
  constructor({ live, setup, view, caption, onShowing, onDone }) {
    super({ live, setup, prefix: 'sim', ids: ['sim-form', 'controller', 'controller-params', 'sim-generator', 'sim-energy', 'sim-initial',
      'friction', 'impacts', 'impact-params', 'impact-z', 'impact-k', 'impact-d', 'impact-law', 'impact-hc-k', 'impact-lambda',
      'impact-n', 'impact-nx', 'impact-ny', 'impact-nz', 'torque-limits', 'duration', 'sample-rate', 'run', 'run-cancel',
      'sim-metrics', 'sim-play', 'sim-time', 'sim-time-value', 'download-json', 'download-csv', 'sim-whole', 'impact-hint'] });
    this.view = view;
    this.caption = caption;
    this.onShowing = onShowing; // called when the arm should show the simulation instead of the mode
    this.onDone = onDone; // (job, result) a finished run is on screen
    this.plots = new SimPlots();
    this.strike = new StrikeView();
    this.modesResult = null; // the target mode's orbits place the impact plate
    this.zEdited = false; // a z* the user typed is kept; the default follows the target mode
    this.names = [];
    this.frames = emptyFrames();
    this.palmMarks = null; // palm positions at the engine's rest points, once a run is finished
    this.job = null;
    this.askedStrike = false; // the run on screen asked for controller.strike
    this.running = false;
    this.playing = false;
    this.cursor = 0;
    this.playTime = 0;
    this.dirty = false;
    this.el.controller.addEventListener('change', () => { this.fillParameters(); this.offerStrike(); });
    this.el.impacts.addEventListener('change', () => {
      this.el['impact-params'].hidden = !this.el.impacts.checked;
      this.offerStrike();
      this.placePlate();
    });
    this.el['impact-z'].addEventListener('input', () => { this.zEdited = true; this.placePlate(); });
    this.el['impact-law'].addEventListener('change', () => this.showLaw());
    for (const id of ['sim-generator', 'sim-energy']) this.el[id].addEventListener('change', () => this.placePlate());
    this.el['sim-form'].addEventListener('submit', (event) => { event.preventDefault(); this.run(); });
    this.el['run-cancel'].addEventListener('click', () => this.stop());
    this.el['sim-whole'].addEventListener('click', () => this.loadWhole());
    this.el['sim-play'].addEventListener('click', () => this.setPlaying(!this.playing));
    this.el['sim-time'].addEventListener('input', () => { this.setPlaying(false); this.showFrame(Number(this.el['sim-time'].value)); });
    this.fillParameters();
  }

  setModel(model) {
    this.names = model.joints.map((j) => j.name);
    this.fillTorqueLimits(model.joints);
    this.modesResult = null;
    this.zEdited = false;
    this.clear();
  }

  // Nothing on screen: a new model, or a new run starting.
  clear() {
    this.setPlaying(false);
    this.frames = emptyFrames();
    this.palmMarks = null;
    this.events = [];
    this.result = null;
    this.tag.clear();
    this.setDownloads(null);
    this.el['sim-metrics'].replaceChildren();
    this.strike.show(null, false);
    this.el['sim-whole'].hidden = true;
    this.el['sim-time'].disabled = true;
    this.el['sim-play'].disabled = true;
    this.el['sim-time-value'].textContent = '–';
    this.view.clearTrail();
    this.progress(0, '');
    this.dirty = true;
  }

  // The modes result whose orbits give the impact plate's default height.
  setModesResult(result) {
    this.modesResult = result;
    this.placePlate();
  }

  // The target follows the mode chosen in the player.
  setTarget(generator, energy_J) {
    this.el['sim-generator'].value = String(generator);
    this.el['sim-energy'].value = energy_J.toPrecision(3);
    this.placePlate();
  }

  // The plate, drawn while impacts are ticked: at z* as typed, or by default just above the palm's lowest point on the
  // target mode's orbit (the study's placement), which the field then shows.
  placePlate() {
    const on = this.el.impacts.checked;
    const placed = plateAboveOrbit(this.modesResult, Number(this.el['sim-generator'].value), Number(this.el['sim-energy'].value));
    if (on && placed && !this.zEdited) this.el['impact-z'].value = placed.z_m.toFixed(3);
    if (this.el['impact-z'].value === '') this.zEdited = false; // emptied: the default returns at the next placement
    this.el['impact-hint'].textContent = !on ? ''
      : this.zEdited ? 'z* as typed (empty it and tick impacts again for the target mode\'s default)'
        : placed ? `default: 1 cm above the palm's lowest point (${placed.low_m.toFixed(3)} m) on the target mode's orbit`
          : 'compute the modes first: the default plate height comes from the target mode\'s orbit';
    const z = Number(this.el['impact-z'].value);
    this.strike.place(placed, this.el['impact-z'].value === '' ? NaN : z);
    this.view.setPlate(on && this.el['impact-z'].value !== '' ? z : null, placed?.p_xy ?? this.view.palmPosition().toArray());
  }

  // One field per motor, its model file's limit as the value (empty: the model's, unlimited where it has none).
  fillTorqueLimits(joints) {
    this.el['torque-limits'].replaceChildren(...joints.map((joint, i) => {
      const label = document.createElement('label');
      label.append(joint.name);
      const input = numberInput(joint.torque_limit_Nm ?? '');
      input.placeholder = 'unlimited';
      input.dataset.field = `torque_limit_Nm.${joint.name}`;
      input.dataset.joint = joint.name;
      input.dataset.positive = 'true';
      input.id = `torque-limit-${i}`;
      label.append(input);
      return label;
    }));
  }

  // The fields of the chosen contact law: K and d (linear) or k, lambda and n (Hunt-Crossley).
  showLaw() {
    const hunt = this.el['impact-law'].value === 'hunt_crossley';
    for (const el of this.el['impact-params'].querySelectorAll('.hunt-crossley')) el.hidden = !hunt;
    for (const id of ['impact-k', 'impact-d']) {
      this.el[id].hidden = hunt;
      this.el[id].labels[0].hidden = hunt;
    }
  }

  // The plate of the form: horizontal at z* unless the normal is tilted, then through (0, 0, z*) with that normal.
  impacts() {
    const value = (id) => Number(this.el[id].value);
    const normal = [value('impact-nx'), value('impact-ny'), value('impact-nz')];
    const plate = normal[0] === 0 && normal[1] === 0 && normal[2] > 0 ? { z: value('impact-z') }
      : { point: [0, 0, value('impact-z')], normal };
    if (this.el['impact-law'].value === 'linear') return { ...plate, law: 'linear', K: value('impact-k'), d: value('impact-d') };
    return { ...plate, law: 'hunt_crossley', K: value('impact-hc-k'), lambda: value('impact-lambda'), n: value('impact-n') };
  }

  // Strike learning is Energy Pumping's, with a plate to strike.
  offerStrike() {
    this.strike.setAvailable(this.el.controller.value === 'energy_pumping' && this.el.impacts.checked);
  }

  fillParameters() {
    const grid = this.el['controller-params'];
    grid.replaceChildren(...PARAMETERS[this.el.controller.value].flatMap(([key, text, value]) => {
      const label = document.createElement('label');
      const input = Array.isArray(value) ? choiceInput(value) : numberInput(value);
      input.id = `param-${key}`;
      input.dataset.field = `controller.${key}`;
      input.dataset.key = key;
      label.htmlFor = input.id;
      label.textContent = text;
      return [label, input];
    }));
  }

  request() {
    const type = this.el.controller.value;
    const controller = { type };
    for (const input of this.el['controller-params'].querySelectorAll('input')) {
      if (input.value !== '') controller[input.dataset.key] = Number(input.value);
    }
    for (const select of this.el['controller-params'].querySelectorAll('select')) controller[select.dataset.key] = select.value;
    // free release and the PD hold need no target; given, it feeds the distance-to-mode metric
    const target = { generator: Number(this.el['sim-generator'].value), energy: Number(this.el['sim-energy'].value) };
    controller.target = target;
    const strike = this.strike.request();
    if (strike) controller.strike = strike;
    const start = this.el['sim-initial'].value;
    const body = {
      ...this.setup.fields(),
      initial: start === 'on_generator' ? { on_generator: target.generator, energy: target.energy } : { at: 'equilibrium' },
      controller,
      friction: this.el.friction.value,
      duration: Number(this.el.duration.value),
      sample_rate: Number(this.el['sample-rate'].value),
    };
    if (start === 'startup') body.startup = { target };
    if (this.el.impacts.checked) body.impacts = this.impacts();
    const limits = [...this.el['torque-limits'].querySelectorAll('input')].filter((input) => input.value !== '');
    if (limits.length) body.torque_limit_Nm = Object.fromEntries(limits.map((input) => [input.dataset.joint, Number(input.value)]));
    return body;
  }

  plateZ() {
    return this.el.impacts.checked ? Number(this.el['impact-z'].value) : null;
  }

  label(body) {
    const c = body.controller;
    return `${setupLabel(body, this.setup.modelName())}, ${c.type.replaceAll('_', ' ')}, G${c.target.generator} at ${c.target.energy} J, `
      + `${body.duration} s${body.impacts ? `, impacts z* ${body.impacts.z ?? body.impacts.point[2]} m, ${body.impacts.law}` : ''}`
      + `${c.strike ? `, strike learning gain ${c.strike.gain}` : ''}`;
  }

  async run() {
    if (!this.readyToSend()) return;
    const body = this.request(), key = JSON.stringify(body), label = this.label(body);
    this.clear();
    this.runLabel = label;
    this.runKey = key;
    this.askedStrike = Boolean(body.controller.strike); // a run that asked for strike learning says when it had no hit
    this.tag.show('running:', label, key);
    this.onShowing();
    this.running = true;
    this.stopper = new AbortController();
    this.el.run.disabled = true;
    this.el['run-cancel'].disabled = false;
    this.progress(0, 'submitting…');
    try {
      const { job, result } = await runJob(this.live, JOB_KINDS.simulation.route, body, {
        onStarted: (id) => { this.job = id; },
        onProgress: (f, m) => this.progress(f, m),
        onFrame: (frame) => this.addFrame(frame),
        signal: this.stopper.signal,
      });
      this.tag.show(`job ${job}:`, label, key);
      this.finish(job, result);
      this.onDone(job, result);
    } catch (error) {
      if (!(error instanceof StoppedError)) {
        this.progress(0, 'failed');
        this.tag.show('failed:', label, key);
        this.showError(error);
      }
    } finally {
      this.running = false;
      this.job = null;
      this.el.run.disabled = false;
      this.el['run-cancel'].disabled = true;
    }
  }

  // Stop: what is on screen halts at once (unsubscribed: no frame arrives after this), then the job is cancelled if
  // it is still computing; the message says which happened and how to see the rest.
  async stop() {
    const job = this.job, t_s = this.frames.t.at(-1) ?? 0;
    this.stopper?.abort();
    this.el['run-cancel'].disabled = true;
    this.enablePlayback(this.frames.t.length - 1);
    const where = `Stopped at t = ${t_s.toFixed(2)} s`;
    if (job === null) { this.progress(0, `${where}, before the job started.`); return; }
    let state;
    try {
      state = (await api.cancel(job)).state;
    } catch (error) {
      this.showError(error);
      return;
    }
    this.stoppedJob = job;
    const done = state === 'done';
    this.tag.show(`job ${job}, stopped:`, this.runLabel, this.runKey);
    this.el['sim-whole'].hidden = !done;
    this.progress(this.el['sim-progress'].value, done
      ? `${where}: the stream is stopped, but the run had already been computed to the end (job ${job}). `
        + 'The slider replays what arrived; "Whole run" loads all of it.'
      : `${where}: the computation was cancelled (job ${job} ${state}). The slider replays the ${this.frames.t.length} frames that arrived.`);
  }

  // The whole of a run that was stopped after it had been computed.
  async loadWhole() {
    const job = this.stoppedJob;
    this.el['sim-whole'].hidden = true;
    const result = await api.result(job);
    this.finish(job, result);
    this.tag.show(`job ${job}:`, this.runLabel, this.runKey);
    this.onDone(job, result);
  }

  // A stored run reopened from the history or a URL: entry is its GET /api/jobs entry.
  showStored(job, result, entry) {
    this.clear();
    this.askedStrike = false; // the stored request is not at hand: a run without hits shows no strike plot
    this.tagStored(job, entry);
    this.finish(job, result);
  }

  addFrame(frame) {
    const f = this.frames;
    if (f.t.length && frame.t <= f.t.at(-1)) return;
    f.t.push(frame.t); f.E.push(frame.E); f.E_d.push(frame.E_d); f.q.push(frame.q); f.tcp.push(frame.tcp);
    this.view.setPose(frame.q);
    this.view.pushTrail(frame.tcp);
    // streamed frames run at real-time pace, so simulated time is the surest measure of progress
    const fraction = frame.t / Number(this.el.duration.value);
    if (fraction > this.el['sim-progress'].value) this.progress(Math.min(fraction, 1), null);
    this.caption.textContent = `simulation, t = ${frame.t.toFixed(2)} s\nE = ${frame.E.toFixed(3)} J`
      + `${frame.E_d === null ? '' : `   E_d = ${frame.E_d.toFixed(3)} J`}${frame.F_z > 0 ? `   F_z = ${frame.F_z.toFixed(1)} N` : ''}`;
    this.dirty = true;
  }

  finish(job, result) {
    this.result = result;
    const f = result.frames;
    this.frames = { t: f.t, E: f.E, E_d: f.E_d, q: f.q, tcp: f.tcp };
    // the engine's own rest points (root finding) replace the ones guessed from the stream
    const marks = result.palm_marks ?? [];
    const kind = marks.some((m) => m.kind === 'plate_crossing') ? 'plate_crossing' : 'rest_plus';
    this.palmMarks = marks.filter((m) => m.kind === kind).map((m) => m.tcp);
    this.events = result.events ?? [];
    this.setDownloads(job);
    this.strike.show(result.strike ?? null, this.askedStrike);
    const metrics = result.metrics ?? {};
    this.el['sim-metrics'].replaceChildren(...Object.entries(metrics).flatMap(([key, value]) => {
      const dt = document.createElement('dt'), dd = document.createElement('dd');
      dt.textContent = key.replaceAll('_', ' ');
      dd.textContent = formatMetric(key, value);
      return [dt, dd];
    }));
    this.enablePlayback(this.frames.t.length - 1);
    this.progress(1, `${this.frames.t.length} frames, ${result.timing.realtime_factor.toFixed(0)}x real time`);
    // a run the engine ended early (a deflection bound is a hard stop, the integrator may fail) says why
    if (result.stop.reason !== 'completed') {
      this.el['sim-error'].textContent = `stopped at t = ${result.stop.end_time.toFixed(3)} s: ${result.stop.message || result.stop.reason.replaceAll('_', ' ')}`;
      this.el['sim-error'].scrollIntoView({ block: 'nearest' });
    }
  }

  // The slider and Play over the frames on screen, the arm at frame `index`.
  enablePlayback(index) {
    const last = this.frames.t.length - 1;
    this.el['sim-time'].max = String(Math.max(last, 0));
    this.el['sim-time'].disabled = last < 1;
    this.el['sim-play'].disabled = last < 1;
    this.showFrame(index);
  }

  setDownloads(job) {
    setResultLinks(job, 'simulation', [[this.el['download-json'], 'json'], [this.el['download-csv'], 'csv']]);
  }

  setPlaying(playing) {
    this.playing = playing;
    this.el['sim-play'].textContent = playing ? 'Pause' : 'Play';
    if (playing) {
      if (this.cursor >= this.frames.t.length - 1) this.cursor = 0;
      this.playTime = this.frames.t[this.cursor] ?? 0;
    }
  }

  // Poses the arm at frame `index` of a finished run; the trail shows the palm's path up to it.
  showFrame(index) {
    const f = this.frames;
    if (!f.t.length) return;
    this.cursor = Math.max(0, Math.min(index, f.t.length - 1));
    this.el['sim-time'].value = String(this.cursor);
    this.el['sim-time-value'].textContent = `${f.t[this.cursor].toFixed(2)} s`;
    this.view.setPose(f.q[this.cursor]);
    this.view.clearTrail();
    const from = Math.max(0, this.cursor - 1500);
    for (let s = from; s <= this.cursor; ++s) this.view.pushTrail(f.tcp[s]);
    this.caption.textContent = `simulation replay, t = ${f.t[this.cursor].toFixed(2)} s\nE = ${f.E[this.cursor].toFixed(3)} J`;
    this.dirty = true;
  }

  // Called every animation frame: plays a finished run back in real time, redraws the plots when new data came.
  tick(dt_s) {
    if (this.playing && !this.running) {
      this.playTime += dt_s;
      let s = this.cursor;
      while (s + 1 < this.frames.t.length && this.frames.t[s + 1] <= this.playTime) ++s;
      if (s !== this.cursor) this.showFrame(s);
      if (s >= this.frames.t.length - 1) this.setPlaying(false);
    }
    if (!this.dirty) return;
    this.dirty = false;
    const duration_s = this.result ? this.frames.t.at(-1) : Number(this.el.duration.value) || null;
    this.plots.update(this.frames, this.names, { palmMarks: this.palmMarks, events: this.events,
      plateZ_m: this.plateZ(), cursor: this.running ? null : this.cursor, duration_s });
  }
}
