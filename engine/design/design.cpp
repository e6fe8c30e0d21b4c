#include "engine/design/design.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/design/design_evaluation.hpp"
#include "engine/design/design_polish.hpp"
#include "engine/design/design_space.hpp"

namespace nnm {
namespace {

// Runs task(0 .. count-1) on `threads` threads (the caller's too), taking tasks from a shared counter; rethrows the
// first exception.
template <class Task>
void parallel_for(int count, int threads, const Task& task) {
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  auto work = [&] {
    try {
      for (int i = next++; i < count; i = next++) task(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, count); ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

// Serializes the callbacks and keeps the best score seen (for on_best).
class Reporter {
 public:
  Reporter(const DesignCallbacks& callbacks, int budget) : callbacks_(callbacks), budget_(budget) {}
  void report(const DesignSample& sample) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++evaluated_;
    if (sample.mode && (!best_ || sample.mode->score < *best_)) {
      best_ = sample.mode->score;
      if (callbacks_.on_best) callbacks_.on_best(sample);
    }
    if (callbacks_.on_progress) callbacks_.on_progress({evaluated_, budget_, &sample});
  }

 private:
  const DesignCallbacks& callbacks_;
  int budget_;
  std::mutex mutex_;
  int evaluated_ = 0;
  std::optional<double> best_;
};

bool cancelled(const DesignCallbacks& callbacks) { return callbacks.cancel && callbacks.cancel->load(); }

// Order by score, then by index: the same order on any number of threads.
template <class Score>
void sort_by(std::vector<const DesignSample*>& samples, const Score& score) {
  std::sort(samples.begin(), samples.end(), [&](const DesignSample* a, const DesignSample* b) {
    return score(*a) != score(*b) ? score(*a) < score(*b) : a->index < b->index;
  });
}

// The unit points of the Sobol sample or of the grid (then with their grid indices).
std::vector<Eigen::VectorXd> sample_points(const DesignSpec& spec, const DesignVariables& variables,
                                           std::vector<std::vector<int>>& grid_index) {
  if (!spec.grid.empty()) return grid_sample(spec.grid, grid_index);
  return sobol_sample(variables.count(), spec.samples, spec.seed);
}

// The sample with its best generator by the screen, or with the failure of its equilibrium.
DesignSample screened(const Robot& robot, const DesignTarget& target, DesignSample s) {
  try {
    const std::vector<DesignEvaluation> evaluations = screen_setup(robot, target, s.setup);
    s.screen = *std::min_element(evaluations.begin(), evaluations.end(),
                                 [](const DesignEvaluation& a, const DesignEvaluation& b) { return a.score < b.score; });
  } catch (const InputError& e) {
    s.failure = "no equilibrium: " + std::string(e.what());
  }
  return s;
}

DesignSample continued(const Robot& robot, const DesignTarget& target, DesignSample s, const std::atomic<bool>* cancel) {
  s.continued = true;
  auto outcome = continue_setup(robot, target, s.setup, s.screen->generator, cancel);
  if (auto* e = std::get_if<DesignEvaluation>(&outcome)) s.mode = *e;
  else s.failure = std::get<std::string>(outcome);
  return s;
}

// The stage's tasks on `threads` threads of this process.
std::vector<std::vector<DesignSample>> run_here(const Robot& robot, const DesignSpec& spec, int threads,
                                                const std::vector<DesignTask>& tasks, const DesignSampleSink& on_sample,
                                                const std::atomic<bool>* cancel) {
  std::vector<std::vector<DesignSample>> outcomes(tasks.size());
  parallel_for(static_cast<int>(tasks.size()), threads, [&](int i) {
    if (!(cancel && cancel->load())) outcomes[i] = run_design_task(robot, spec, tasks[i], on_sample, cancel);
  });
  return outcomes;
}

// Runs a stage's tasks on the executor of the callbacks (or here), each evaluated setup reported.
class Stages {
 public:
  Stages(const Robot& robot, const DesignSpec& spec, const DesignCallbacks& callbacks, int threads, Reporter& reporter)
      : robot_(robot), spec_(spec), callbacks_(callbacks), threads_(threads), reporter_(reporter) {}
  std::vector<std::vector<DesignSample>> run(std::vector<DesignTask> tasks) const {
    for (std::size_t i = 0; i < tasks.size(); ++i) tasks[i].number = static_cast<int>(i);
    const DesignSampleSink report = [this](const DesignSample& s) { reporter_.report(s); };
    if (callbacks_.executor.run) return callbacks_.executor.run(tasks, report);
    return run_here(robot_, spec_, threads_, tasks, report, callbacks_.cancel);
  }

 private:
  const Robot& robot_;
  const DesignSpec& spec_;
  const DesignCallbacks& callbacks_;
  int threads_;
  Reporter& reporter_;
};

// The global sample (or the grid) with each setup's best generator by the screen.
std::vector<DesignSample> screen(const DesignSpec& spec, const DesignVariables& variables, const Stages& stages) {
  std::vector<std::vector<int>> grid_index;
  const std::vector<Eigen::VectorXd> points = sample_points(spec, variables, grid_index);
  std::vector<DesignTask> tasks(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    DesignSample& s = tasks[i].sample;
    s.index = static_cast<int>(i);
    if (!grid_index.empty()) s.grid_index = grid_index[i];
    s.setup = variables.setup_at(points[i]);
  }
  std::vector<std::vector<DesignSample>> outcomes = stages.run(tasks);
  std::vector<DesignSample> samples;
  samples.reserve(tasks.size());
  // A task cancelled before it ran keeps its unscreened setup.
  for (std::size_t i = 0; i < tasks.size(); ++i)
    samples.push_back(std::move(outcomes[i].empty() ? tasks[i].sample : outcomes[i][0]));
  return samples;
}

// Setups of the global sample or points of the grid.
int sample_count(const DesignSpec& spec) {
  if (spec.grid.empty()) return spec.samples;
  int count = 1;
  for (int n : spec.grid) count *= n;
  return count;
}

// Polished candidates: none for a grid, which is a plain sweep.
int refined_count(const DesignSpec& spec) { return spec.grid.empty() ? spec.refine : 0; }

}  // namespace

namespace {

std::string range_text(const DesignInterval& r, double unit) {
  return "[" + std::to_string(r.lower * unit) + ", " + std::to_string(r.upper * unit) + "]";
}

// Each interval non-empty and inside [lower, upper] (the joint limits or the element's sigma range), in degrees.
void check_interval(const DesignInterval& r, double lower, double upper, const std::string& field, const std::string& what) {
  if (!std::isfinite(r.lower) || !std::isfinite(r.upper)) throw InputError(field, "must be finite");
  if (r.lower > r.upper) throw InputError(field, "empty range " + range_text(r, kDegPerRad) + " (lower above upper)");
  if (r.lower < lower || r.upper > upper)
    throw InputError(field, range_text(r, kDegPerRad) + " deg is outside " + what + " " +
                                range_text({lower, upper}, kDegPerRad) + " deg");
}

void validate_space(const Robot& robot, const DesignSpace& space) {
  const int n = robot.dof();
  const bool link = space.equilibrium == DesignEquilibrium::link;
  const std::string eq_field = link ? "q_eq_deg" : "theta_deg";
  if (static_cast<int>(space.sigma_rad.size()) != n) throw InputError("sigma_deg", "one range per joint expected");
  if (static_cast<int>(space.equilibrium_rad.size()) != n) throw InputError(eq_field, "one entry per joint expected");
  for (int i = 0; i < n; ++i) {
    const std::string sigma_field = space.sigma_shared ? "sigma_deg" : "sigma_deg[" + std::to_string(i) + "]";
    const SigmaRange range = sigma_range(robot.elastic[i]);
    if (range.has_effect()) check_interval(space.sigma_rad[i], range.lower_rad, range.upper_rad, sigma_field,
                                           "the sigma range of joint '" + robot.rigid.bodies[i].joint_name + "'");
    else if (!space.sigma_rad[i].fixed())
      throw InputError(sigma_field, "joint '" + robot.rigid.bodies[i].joint_name + "' has an element sigma does not change: give one number");
    const Body& body = robot.rigid.bodies[i];
    check_interval(space.equilibrium_rad[i], body.lower, body.upper, eq_field + "[" + std::to_string(i) + "]",
                   "the limits of joint '" + body.joint_name + "'");
  }
}

void validate_target(const Robot& robot, const DesignTarget& target) {
  check_mode_energy(target.energy_J, "target.energy");
  if (target.frequency_hz && !(*target.frequency_hz > 0.0 && std::isfinite(*target.frequency_hz)))
    throw InputError("target.frequency_hz", "must be a positive number of hertz");
  if (target.palm_direction_W && !(target.palm_direction_W->allFinite() && target.palm_direction_W->stableNorm() > 0.0))
    throw InputError("target.palm_direction", "must be a non-zero finite 3-vector");
  if (target.min_stroke_m && !(*target.min_stroke_m > 0.0 && std::isfinite(*target.min_stroke_m)))
    throw InputError("target.min_stroke_m", "must be a positive number of metres");
  if ((target.palm_direction_W || target.min_stroke_m) && robot.tcp_frame < 0)
    throw InputError(target.palm_direction_W ? "target.palm_direction" : "target.min_stroke_m",
                     "the model has no TCP (palm) frame");
  for (std::size_t i = 0; i < target.generators.size(); ++i)
    if (target.generators[i] < 1 || target.generators[i] > robot.dof())
      throw InputError("target.generators[" + std::to_string(i) + "]",
                       "mode " + std::to_string(target.generators[i]) + " does not exist (1.." + std::to_string(robot.dof()) + ")");
  const DesignWeights& w = target.weights;
  for (const auto& [name, weight] : {std::pair{"frequency", w.frequency}, {"direction", w.direction}, {"stroke", w.stroke},
                                     {"straightness", w.straightness}, {"stable", w.stable}})
    if (!(weight >= 0.0) || !std::isfinite(weight))
      throw InputError(std::string("target.weights.") + name, "must be a finite number >= 0");
}

// One or two point counts, each within kMinGridPoints..kMaxGridPoints, one per free variable.
void validate_grid(const DesignSpec& spec) {
  if (spec.grid.empty()) return;
  const int variables = DesignVariables(spec.space).count();
  if (spec.grid.size() > 2) throw InputError("grid", "must have one or two entries (a sweep over one or two variables)");
  if (static_cast<int>(spec.grid.size()) != variables)
    throw InputError("grid", "has " + std::to_string(spec.grid.size()) + " entries but the spec has " +
                                 std::to_string(variables) + " ranged variables (one entry per range expected)");
  for (std::size_t i = 0; i < spec.grid.size(); ++i)
    if (spec.grid[i] < kMinGridPoints || spec.grid[i] > kMaxGridPoints)
      throw InputError("grid[" + std::to_string(i) + "]", "must be " + std::to_string(kMinGridPoints) + ".." +
                                                              std::to_string(kMaxGridPoints) + " points");
}

}  // namespace

// A grid continues every point (no screen cut).
int continued_count(const DesignSpec& spec) {
  if (!spec.grid.empty()) return sample_count(spec);
  return spec.continued > 0 ? spec.continued : std::max({1, spec.refine, spec.samples / 4});
}

void validate_design_spec(const Robot& robot, const DesignSpec& spec) {
  validate_space(robot, spec.space);
  validate_target(robot, spec.target);
  if (spec.samples < 1) throw InputError("samples", "must be at least 1");
  if (spec.continued < 0) throw InputError("continued", "must be 0 (automatic) or more");
  if (spec.refine < 0) throw InputError("refine", "must be 0 or more");
  if (spec.candidates < 1) throw InputError("candidates", "must be at least 1");
  if (spec.polish_evaluations < 0) throw InputError("polish_evaluations", "must be 0 or more");
  validate_grid(spec);
}

namespace {

// The best screened setups continued on their best generator to the target energy.
void continue_best(const DesignSpec& spec, std::vector<DesignSample>& samples, const Stages& stages) {
  std::vector<const DesignSample*> screened;
  for (const DesignSample& s : samples)
    if (s.screen) screened.push_back(&s);
  sort_by(screened, [](const DesignSample& s) { return s.screen->score; });
  screened.resize(std::min<std::size_t>(screened.size(), continued_count(spec)));
  std::vector<DesignTask> tasks;
  for (const DesignSample* s : screened) tasks.push_back({DesignTask::Kind::continuation, 0, *s, 0, 0, {}});
  const std::vector<std::vector<DesignSample>> outcomes = stages.run(tasks);
  for (const std::vector<DesignSample>& outcome : outcomes)
    if (!outcome.empty()) samples[outcome[0].index] = outcome[0];
}

std::vector<const DesignSample*> ranked_modes(const std::vector<DesignSample>& samples) {
  std::vector<const DesignSample*> ranked;
  for (const DesignSample& s : samples)
    if (s.mode) ranked.push_back(&s);
  sort_by(ranked, [](const DesignSample& s) { return s.mode->score; });
  return ranked;
}

// The best `refine` continued setups polished, their evaluations appended to samples in index order. Returns the
// indices that stand for a polish as candidates: each run's best replaces its start and its other evaluations.
std::vector<int> polish_best(const DesignSpec& spec, std::vector<DesignSample>& samples, const Stages& stages) {
  std::vector<const DesignSample*> best = ranked_modes(samples);
  best.resize(std::min<std::size_t>(best.size(), refined_count(spec)));
  const int first_index = static_cast<int>(samples.size());
  std::vector<DesignTask> tasks;
  for (std::size_t r = 0; r < best.size(); ++r)
    tasks.push_back(
        {DesignTask::Kind::polish, 0, *best[r], first_index + static_cast<int>(r) * spec.polish_evaluations, 0, {}});
  // Each run's first evaluations do not depend on its scores: all of them at once first, as probe tasks.
  const DesignVariables variables(spec.space);
  std::vector<DesignTask> probes;
  for (const DesignTask& run : tasks) {
    const int count = static_cast<int>(polish_probe_points(spec, variables, run.sample).size());
    for (int k = 0; k < count; ++k)
      probes.push_back({DesignTask::Kind::probe, 0, run.sample, run.first_index, k, {}});
  }
  const std::vector<std::vector<DesignSample>> probed = stages.run(probes);
  for (std::size_t p = 0; p < probes.size(); ++p) {
    DesignTask& run = tasks[static_cast<std::size_t>(probes[p].first_index - first_index) / spec.polish_evaluations];
    // A probe cancelled before it ran ends the run's list: the run evaluates from there itself.
    if (!probed[p].empty() && static_cast<int>(run.probes.size()) == probes[p].evaluation) run.probes.push_back(probed[p][0]);
  }
  std::vector<std::vector<DesignSample>> runs = stages.run(tasks);
  std::vector<int> superseded;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    // A run without a mode (cancelled at once) leaves its start standing.
    const std::vector<const DesignSample*> ranked = ranked_modes(runs[r]);
    const DesignSample* run_best = ranked.empty() ? nullptr : ranked.front();
    if (run_best) superseded.push_back(best[r]->index);
    for (const DesignSample& s : runs[r])
      if (&s != run_best) superseded.push_back(s.index);
  }
  for (std::vector<DesignSample>& run : runs)
    for (DesignSample& s : run) samples.push_back(std::move(s));
  return superseded;
}

std::string no_candidate_reason(const DesignSpec& spec, const std::vector<DesignSample>& samples) {
  std::string reason = "no evaluated setup reaches the target energy " + std::to_string(spec.target.energy_J) +
                       " J within joint limits and deflection bounds";
  for (const DesignSample& s : samples)
    if (!s.failure.empty()) return reason + " (e.g. sample " + std::to_string(s.index) + ": " + s.failure + ")";
  return reason;
}

}  // namespace

std::vector<DesignSample> run_design_task(const Robot& robot, const DesignSpec& spec, const DesignTask& task,
                                          const DesignSampleSink& on_sample, const std::atomic<bool>* cancel) {
  std::vector<DesignSample> out;
  switch (task.kind) {
    case DesignTask::Kind::screen: out.push_back(screened(robot, spec.target, task.sample)); break;
    case DesignTask::Kind::continuation: out.push_back(continued(robot, spec.target, task.sample, cancel)); break;
    case DesignTask::Kind::probe:
      out.push_back(polish_probe(robot, spec, DesignVariables(spec.space), task.sample, task.first_index,
                                 task.evaluation, cancel));
      break;
    case DesignTask::Kind::polish:
      return polish(robot, spec, DesignVariables(spec.space), task.sample, task.first_index, task.probes, on_sample,
                    cancel);
  }
  if (on_sample) on_sample(out.front());
  return out;
}

DesignResult run_design(const Robot& robot, const DesignSpec& spec, const DesignCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  validate_design_spec(robot, spec);
  const DesignVariables variables(spec.space);
  const int threads = spec.threads > 0 ? spec.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Reporter reporter(callbacks, sample_count(spec) + continued_count(spec) + refined_count(spec) * spec.polish_evaluations);
  const Stages stages(robot, spec, callbacks, threads, reporter);
  DesignResult result;
  result.samples = screen(spec, variables, stages);
  std::vector<int> superseded;
  // Cancelled: the stages' tasks would all be skipped, but copying 1e5 setups into them held a worker for seconds.
  if (!cancelled(callbacks)) {
    continue_best(spec, result.samples, stages);
    if (variables.count() > 0) superseded = polish_best(spec, result.samples, stages);
  }
  for (const DesignSample* s : ranked_modes(result.samples)) {
    if (static_cast<int>(result.candidates.size()) == spec.candidates) break;
    if (std::find(superseded.begin(), superseded.end(), s->index) == superseded.end()) result.candidates.push_back(*s);
  }
  for (const DesignSample& s : result.samples) result.evaluations += s.continued;
  if (result.candidates.empty()) result.failure = no_candidate_reason(spec, result.samples);
  result.cancelled = cancelled(callbacks);
  result.processes = callbacks.executor.run ? callbacks.executor.processes : 1;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace nnm
