// The dashboard: wires the model box, the tabs, the 3D view, the players and the plots together.
import { api } from './api.js';
import { Live } from './live.js';
import { tablist } from './tabs.js';
import { SetupForm } from './setup_form.js';
import { ArmView } from './arm_view.js';
import { ModesPanel } from './modes_panel.js';
import { ModePlots } from './mode_plots.js';
import { ModePlayer, generatorLabel } from './mode_player.js';
import { SimPanel } from './sim_panel.js';
import { PlateSweepView } from './plate_sweep_view.js';
import { ComparePanel } from './compare_panel.js';
import { HistoryPanel } from './history_panel.js';
import { DesignPanel } from './design_panel.js';
import { PalmArrow } from './design_arrow.js';
import { openCandidate } from './design_open.js';
import { LiveSetup } from './live_setup.js';
import { showLinearModes } from './linear_modes_table.js';
import { setupLabel } from './result_tag.js';
import { JOB_KINDS, jobUrl, parseJobUrl } from './routes.js';
import { generatorColor } from './colors.js';
import { showWarnings } from './warnings.js';
import { ModelUpload } from './model_upload.js';

const $ = (id) => document.getElementById(id);
const DEG = Math.PI / 180;
const DEFAULT_ENERGY_J = 0.5;

function status(id, text, ok) {
  const el = $(id);
  el.textContent = text;
  el.classList.toggle('ok', ok === true);
  el.classList.toggle('bad', ok === false);
}

const live = new Live((state) => status('ws-status', `live: ${state}`, state === 'connected' ? true : state.startsWith('server') ? null : false));
const setup = new SetupForm(() => showSetupPose());
const view = new ArmView($('arm-view'));
const caption = $('view-caption');
let model = null;
let modesResult = null;
let selection = null;
let userChose = false; // a user's pick survives the end of the computation; an automatic one moves up the generator
let showing = 'mode'; // what the arm shows: 'mode' (the player), 'sim', or 'live' (the equilibrium of the live sliders)

const plots = new ModePlots((generator, point) => player.select({ generator, point }));
const player = new ModePlayer({ view, caption, onSelect: (s) => { userChose = true; showing = 'mode'; selectMode(s); } });
const jobHistory = new HistoryPanel();
// A finished job: its URL reopens it (#/simulations/12), and the history lists it.
const onDone = (kind) => (job, result) => {
  shownRoute = jobUrl(kind, job);
  history.replaceState(null, '', shownRoute);
  jobHistory.load();
  showResultWarnings(result);
};
const showResultWarnings = (result) => showWarnings($('result-warnings'), result.warnings, 'Result');
const modes = new ModesPanel({ live, setup, onStart: clearModes, onResult: (result, { final }) => showModes(result, final), onDone: onDone(JOB_KINDS.modes.kind) });
const sim = new SimPanel({ live, setup, view, caption, onShowing: () => show('sim'), onDone: onDone(JOB_KINDS.simulation.kind) });
const plateSweep = new PlateSweepView({ live, container: document.getElementById('plate-sweep'), request: () => sim.request(),
  formError: document.getElementById('sim-error') });
const compare = new ComparePanel({ live, setup, onDone: onDone(JOB_KINDS.comparison.kind) });
const design = new DesignPanel({ live, setup, onDone: onDone(JOB_KINDS.design.kind),
  onOpen: (candidate) => openCandidate(candidate, { setup, tabs, modes, player, modesResult: () => modesResult }).catch(reportError) });
const palmArrow = new PalmArrow(view, (direction) => design.form.setPalmDirection(direction));
design.form.onPalm = (direction) => { if (!$('panel-design').hidden) palmArrow.show(direction); };
const liveModes = new LiveSetup({
  setup,
  onAnswer: showLive,
  onMove: () => { if (showing !== 'live') { showing = 'live'; view.clearTrail(); } },
  onRelease: () => modes.offerCompute(),
});
let shownRoute = '';

// What the arm shows: the chosen mode or the simulation.
function show(what) {
  showing = what;
  $('mode-player').hidden = what !== 'mode';
  $('sim-player').hidden = what !== 'sim';
  if (what === 'mode' && selection) player.select(selection, { fromUser: false });
}

// The modes result leaves the screen (a new computation, a new model): no plot or summary of another setup stays.
function clearModes() {
  modesResult = null;
  selection = null;
  userChose = false;
  player.clear();
  view.clearTrail();
  plots.update(null, null);
  modes.summarize(null);
  sim.setModesResult(null);
}

// The live linear modes in their table; the arm at their equilibrium while the sliders move, or while no mode is shown.
function showLive(answer, fields) {
  showLinearModes($('live-modes'), answer, model);
  if (!answer || !(showing === 'live' || (showing === 'mode' && !modesResult))) return;
  view.setPose(answer.equilibrium.q);
  const palm = answer.p_WTcp_m ? `\npalm at (${answer.p_WTcp_m.map((x) => (1000 * x).toFixed(0)).join(', ')}) mm` : '';
  caption.textContent = `equilibrium of ${setupLabel(fields, model.name)}\n`
    + `linear modes ${answer.linear_modes.map((m) => m.frequency_hz.toFixed(2)).join(' / ')} Hz${palm}`;
}

function showSetupPose() {
  const preset = model?.presets.find((p) => p.name === setup.presetName());
  if (preset && !modesResult) view.setPose(preset.q_eq_deg.map((d) => d * DEG));
}

// The target-generator choices of the Simulate and Compare tabs, labelled with frequency and dominant joint once known.
function fillGeneratorChoices(result) {
  const choices = model.joints.map((_, i) => ({ index: i + 1, label: generatorLabel(result, model, i + 1) }));
  for (const id of ['sim-generator', 'cmp-generator']) {
    const select = $(id), keep = select.value;
    select.replaceChildren(...choices.map((c) => new Option(c.label, String(c.index))));
    if (keep) select.value = keep;
  }
}

function selectMode(s) {
  const otherGenerator = s.generator !== selection?.generator;
  selection = s;
  plots.update(modesResult, selection, { choosePair: otherGenerator }); // a new generator: the joints it moves most
  modes.summarize(modesResult, model, selection, generatorColor);
  const point = modesResult.generators.find((g) => g.index === s.generator)?.points[s.point];
  if (point) {
    sim.setTarget(s.generator, point.energy);
    compare.setTarget(s.generator, point.energy);
  }
}

function showModes(result, final) {
  const first = modesResult !== result;
  modesResult = result;
  player.setResult(result, model);
  const valid = selection && result.generators.some((g) => g.index === selection.generator && g.points.length > selection.point)
    && (userChose || !final);
  if (final || !valid) {
    // a fresh result starts on its first generator near 0.5 J (the study's energies), where the motion is clearly visible
    const g = valid ? result.generators.find((x) => x.index === selection.generator) : result.generators.find((x) => x.points.length);
    if (!g) return;
    const energy = (i) => Math.abs(Math.log(g.points[i].energy / DEFAULT_ENERGY_J));
    const point = valid ? selection.point : g.points.reduce((best, _, i) => (energy(i) < energy(best) ? i : best), 0);
    selection = { generator: g.index, point };
    if (showing === 'mode') player.select(selection, { fromUser: false });
  }
  plots.update(result, selection, { choosePair: final || first });
  modes.summarize(result, model, selection, generatorColor);
  if (final) {
    showResultWarnings(result);
    if (showing === 'live') show('mode'); // the computed modes of the live setup take the arm back
    fillGeneratorChoices(result);
    sim.setModesResult(result);
    if (showing === 'mode') player.select(selection, { fromUser: false });
    selectMode(selection);
  }
}

async function loadModel(id) {
  model = await api.model(id);
  $('model').value = id;
  clearModes();
  setup.setModel(model);
  plots.setModel(model);
  modes.setModel(model);
  modes.clear();
  sim.setModel(model);
  compare.clear();
  design.setModel(model);
  fillGeneratorChoices(null);
  const failures = await view.setModel(model);
  $('model-error').textContent = failures.length ? `meshes not loaded: ${failures.join('; ')}` : '';
  showWarnings($('model-warnings'), model.warnings, 'Model');
  showWarnings($('result-warnings'), [], 'Result');
  showSetupPose();
  caption.textContent = `${model.name}: choose a setup and press Compute`;
  liveModes.setModel(model); // its first answer poses the arm at the setup's equilibrium and captions its modes
}

const tabs = tablist(document.querySelector('.tabs'), (name) => {
  // the History tab leaves the plots as they are
  if (name !== 'history') for (const tab of ['modes', 'simulate', 'compare', 'design']) $(`plots-${tab}`).hidden = tab !== name;
  // a design has its own stiffness and equilibrium: the model box offers only the model; the arrow sets its palm direction
  document.querySelector('.model-box').classList.toggle('model-only', name === 'design');
  palmArrow.show(name === 'design' ? design.form.palmDirection() : null);
  if (name === 'simulate' && sim.frames.t.length) show('sim');
  if (name === 'modes') show('mode');
  if (name === 'history') jobHistory.load();
});

// Every edit of the sidebar's forms: a result computed for other settings says so.
for (const type of ['input', 'change']) {
  document.querySelector('.sidebar').addEventListener(type, () => {
    modes.tag.check(modes.formKey());
    sim.tag.check(sim.formKey());
    compare.tag.check(compare.formKey());
    design.tag.check(design.formKey());
  });
}

// How each kind's stored result goes on screen (its tab already chosen).
const SHOW_STORED = {
  modes: (job, result, entry) => { clearModes(); modes.showStored(job, result, entry); },
  simulation: (job, result, entry) => { sim.showStored(job, result, entry); show('sim'); },
  comparison: (job, result, entry) => compare.showStored(job, result, entry),
  design: (job, result, entry) => design.showStored(job, result, entry),
  plate_sweep: (job, result) => plateSweep.showStored(job, result),
};

// #/modes/12, #/simulations/12, #/comparisons/12, #/designs/12, #/plate_sweeps/12: reopens that job's result, with the model it was computed for.
async function openRoute() {
  const target = parseJobUrl(location.hash);
  if (!target || location.hash === shownRoute) return;
  shownRoute = location.hash;
  const { kind, job } = target;
  const entry = await api.jobEntry(job);
  if (!entry || entry.kind !== kind.kind) throw new Error(`no ${kind.route} job ${job} on this server`);
  // done, or interrupted by a server restart with what it computed until then
  if (!entry.result) throw new Error(`job ${job} is ${entry.state}: it has no result to show`);
  if (entry.model !== $('model').value) await loadModel(entry.model);
  const result = await api.result(job);
  tabs.select(kind.tab);
  SHOW_STORED[kind.kind](job, result, entry);
  showResultWarnings(result);
}
window.addEventListener('hashchange', () => openRoute().catch(reportError));
$('show-mode').addEventListener('click', () => show('mode'));
$('follow-palm').addEventListener('change', () => view.setFollow($('follow-palm').checked));
$('model').addEventListener('change', () => loadModel($('model').value).catch(reportError));
new ModelUpload($('model-upload'), {
  onAdded: async (id) => {
    setup.setModels((await api.models()).models);
    await loadModel(id);
    $('model-upload').open = false;
  },
});

// Space plays or pauses whatever the arm shows, unless a control has the focus.
document.addEventListener('keydown', (event) => {
  if (event.key !== ' ' || event.target.closest('input, select, button, textarea, a')) return;
  event.preventDefault();
  if (showing === 'mode') player.setPlaying(!player.playing);
  else sim.setPlaying(!sim.playing);
});

function reportError(error) {
  status('server-status', `error: ${error.message ?? error}`, false);
}
window.addEventListener('unhandledrejection', (event) => reportError(event.reason));

let last = performance.now();
function frame(now) {
  const dt_s = Math.min((now - last) / 1000, 0.1);
  last = now;
  if (showing === 'mode') player.tick(dt_s);
  sim.tick(dt_s);
  view.render();
  plots.render();
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

(async () => {
  try {
    const health = await api.health();
    status('server-status', `server ${health.version}, ${health.workers} workers`, true);
    const { models } = await api.models();
    setup.setModels(models);
    const first = models.find((m) => m.id === 'david_arm') ?? models[0];
    if (!first) throw new Error('the server offers no model');
    await loadModel(first.id);
    await openRoute().catch(reportError);
    document.body.dataset.ready = 'true';
  } catch (error) {
    reportError(error);
  }
})();
