#pragma once
// Mode design (issue 11): from the mode a task needs (frequency, palm stroke direction at an energy) to the stiffness
// presets and equilibria that give it. A space-filling sample of the setups is screened by its linear modes, the
// promising ones are continued with compute_modes up to the target energy, and the best are polished with NLopt.
#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/robot.hpp"
#include "engine/modes/modes.hpp"

namespace nnm {

// A closed interval of one setup variable; lower == upper fixes it.
struct DesignInterval {
  double lower = 0.0;
  double upper = 0.0;
  bool fixed() const { return lower == upper; }
};

// Which equilibrium the ranges give: the link equilibrium q_eq (the study's way) or the locked motor positions theta_0.
enum class DesignEquilibrium { link, motors };

// The setups searched: per joint a sigma interval (or one interval shared by all joints) and an equilibrium interval.
struct DesignSpace {
  std::vector<DesignInterval> sigma_rad;      // one per joint; with sigma_shared, all equal and one variable
  bool sigma_shared = false;
  DesignEquilibrium equilibrium = DesignEquilibrium::link;
  std::vector<DesignInterval> equilibrium_rad;  // q_eq or theta_0, one per joint
};

// Weights of the soft terms of the score (physics of each term: DesignTerms).
struct DesignWeights {
  double frequency = 1.0;
  double direction = 1.0;
  double stroke = 1.0;
  double straightness = 0.0;
  double stable = 1.0;
};

// The mode asked for: judged on its orbit at energy_J; every other field is optional.
struct DesignTarget {
  double energy_J = 0.0;
  std::optional<double> frequency_hz;
  std::optional<Eigen::Vector3d> palm_direction_W;  // stroke direction in the base frame, sign ignored
  std::optional<double> min_stroke_m;
  std::optional<bool> stable;
  std::vector<int> generators;                      // 1-based; empty = all
  DesignWeights weights;
};

struct DesignSpec {
  DesignSpace space;
  DesignTarget target;
  int samples = 64;              // setups of the global sample
  int continued = 0;             // best screened setups continued to the target energy; 0 = max(1, refine, samples / 4)
  int refine = 3;                // best candidates polished locally
  int candidates = 10;           // candidates the result lists
  std::uint32_t seed = 1;        // the same seed gives the same result on any number of threads or processes
  int polish_evaluations = 40;   // NLopt evaluations per polished candidate
  int threads = 0;               // 0 = all cores
  // A plain sweep instead of the search: points per free variable (one or two, in DesignVariables order), ends
  // included; every point is screened and continued, no polish. Empty: the Sobol search.
  std::vector<int> grid;
};

// The terms of a candidate's score, each 0 when the target has no such wish.
struct DesignTerms {
  double frequency = 0.0;        // (f - f_target) / f_target
  double direction_rad = 0.0;    // angle between stroke and target direction, sign ignored
  double stroke = 0.0;           // max(0, 1 - stroke / min_stroke)
  double straightness = 0.0;     // 1 - straightness
  double stable = 0.0;           // 1 when the stability asked for is not met
};

// One setup: a stiffness preset and the equilibrium searched (q_eq or theta_0), and both once an evaluation found it.
struct DesignSetup {
  SetupRequest request;                    // a point of the design space
  std::optional<Equilibrium> equilibrium;  // its q_eq and theta_0; none until screened, or when there is none
};

// One generator of one setup judged against the target, at the target energy (nonlinear) or at small energy (screen).
struct DesignEvaluation {
  int generator = 0;
  bool nonlinear = false;        // false: the screen's linear-mode estimate
  double energy_J = 0.0;
  double frequency_hz = 0.0;
  Eigen::Vector3d palm_direction_W = Eigen::Vector3d::Zero();  // unit, from q+ to q-
  double direction_error_deg = 0.0;
  double stroke_m = 0.0;         // palm distance between the turning points
  double straightness = 1.0;     // stroke / palm path length (1: a straight line)
  bool stable = false;
  DesignTerms terms;
  double score = 0.0;            // sum of weight * term^2
};

// An evaluated setup of the global sample or the polish.
struct DesignSample {
  int index = 0;                 // order of the global sample; polish evaluations continue the count
  std::vector<int> grid_index;   // with a grid: the point's index along each grid variable
  DesignSetup setup;
  std::optional<DesignEvaluation> screen;  // the best generator by its linear mode (global sample only)
  bool continued = false;                  // a compute_modes run to the target energy was made
  std::optional<DesignEvaluation> mode;    // that generator at the target energy, when continued and reached
  std::string failure;           // why a screen or a continuation has no evaluation (no equilibrium, energy not reached)
};

struct DesignResult {
  std::vector<DesignSample> candidates;  // best first by mode->score, each continued to the target energy
  std::vector<DesignSample> samples;     // every setup evaluated, in index order
  std::string failure;           // non-empty when there is no candidate: why
  double seconds = 0.0;
  int evaluations = 0;           // compute_modes continuations
  int processes = 1;
  bool cancelled = false;
};

struct DesignProgress {
  int evaluated = 0;             // setups evaluated so far
  int budget = 0;                // setups the design will evaluate at most
  const DesignSample* sample = nullptr;  // the one just evaluated
};

// One unit of a design's work: screening a setup, continuing it on its screened generator, one of the evaluations a
// polish run makes whatever the scores (a probe, made ahead so that a run's first evaluations run at once), or a
// polish run from a start. Evaluated by run_design_task wherever the design's executor puts it (this process's
// threads, or other processes).
struct DesignTask {
  enum class Kind { screen, continuation, probe, polish };
  Kind kind = Kind::screen;
  int number = 0;         // the task's place in its stage's list
  DesignSample sample;    // screen: index, grid_index and setup; continuation: the screened sample; probe, polish: the start
  int first_index = 0;    // probe, polish: the index of the run's first evaluation
  int evaluation = 0;     // probe: which of the run's evaluations
  std::vector<DesignSample> probes;  // polish: its first evaluations, made by probe tasks
};

using DesignSampleSink = std::function<void(const DesignSample&)>;

// Where a design's tasks run (default: this process's spec.threads threads). run evaluates every task once and
// returns their outcomes (what run_design_task returns) in task order; it must call on_sample (thread-safe) once for
// every evaluated setup, when it is known. The result does not depend on where or in which order tasks ran.
struct DesignExecutor {
  std::function<std::vector<std::vector<DesignSample>>(const std::vector<DesignTask>& tasks,
                                                       const DesignSampleSink& on_sample)>
      run;
  int processes = 1;  // for the result's timing
};

// Callbacks are optional and called one at a time (a mutex serializes them), from worker threads.
struct DesignCallbacks {
  std::function<void(const DesignProgress&)> on_progress;
  std::function<void(const DesignSample& best)> on_best;  // each new best candidate
  const std::atomic<bool>* cancel = nullptr;
  DesignExecutor executor;  // run empty: this process's threads
};

// Throws InputError naming the spec field at fault (sigma_deg[i], q_eq_deg[i] / theta_deg[i], target.energy,
// target.frequency_hz, target.palm_direction, target.generators, samples, refine, grid) before computing anything.
void validate_design_spec(const Robot& robot, const DesignSpec& spec);

// Setups the run continues to the target energy: spec.continued, its automatic value when 0, every point of a grid.
int continued_count(const DesignSpec& spec);

// The modes request that computes a setup's generator at the target energy: what `nnm modes --generators k
// --max-energy E` computes at that setup.
ModesRequest design_modes_request(const DesignSetup& setup, int generator, double energy_J);

// Evaluates one task here: a screen or a continuation gives the one sample, a polish run its evaluations in order
// (none when cancelled); on_sample sees each as it is made.
std::vector<DesignSample> run_design_task(const Robot& robot, const DesignSpec& spec, const DesignTask& task,
                                          const DesignSampleSink& on_sample, const std::atomic<bool>* cancel = nullptr);

// Runs the design. Unreachable targets are not an error: the result then has no candidate and says why.
DesignResult run_design(const Robot& robot, const DesignSpec& spec, const DesignCallbacks& callbacks = {});

}  // namespace nnm
