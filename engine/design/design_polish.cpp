#include "engine/design/design_polish.hpp"

#include <nlopt.h>

#include <algorithm>
#include <memory>

#include "engine/design/design_evaluation.hpp"

namespace nnm {
namespace {

// What an evaluation without a mode (no equilibrium, energy not reached) scores: far above any reachable score
// (terms are O(1)), finite so that the optimiser's model stays defined.
constexpr double kNoModeScore = 100.0;

struct PolishRun {
  const Robot& robot;
  const DesignSpec& spec;
  const DesignVariables& variables;
  int generator;
  int next_index;
  const std::function<void(const DesignSample&)>& on_sample;
  const std::atomic<bool>* cancel;
  nlopt_opt optimiser;
  std::vector<DesignSample> samples;

  double evaluate(const double* x) {
    if (cancel && cancel->load()) {
      nlopt_force_stop(optimiser);
      return kNoModeScore;
    }
    DesignSample sample;
    sample.index = next_index++;
    sample.continued = true;
    sample.setup = variables.setup_at(Eigen::Map<const Eigen::VectorXd>(x, variables.count()));
    auto outcome = continue_setup(robot, spec.target, sample.setup, generator, cancel);
    if (auto* e = std::get_if<DesignEvaluation>(&outcome)) sample.mode = *e;
    else sample.failure = std::get<std::string>(outcome);
    const double score = sample.mode ? sample.mode->score : kNoModeScore;
    if (on_sample) on_sample(sample);
    samples.push_back(std::move(sample));
    return score;
  }
};

double objective(unsigned, const double* x, double*, void* data) { return static_cast<PolishRun*>(data)->evaluate(x); }

}  // namespace

std::vector<DesignSample> polish(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables,
                                 const DesignSample& start, int first_index,
                                 const std::function<void(const DesignSample&)>& on_sample,
                                 const std::atomic<bool>* cancel) {
  const unsigned d = static_cast<unsigned>(variables.count());
  if (d == 0 || spec.polish_evaluations < 1) return {};
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> optimiser(
      nlopt_create(d == 1 ? NLOPT_LN_COBYLA : NLOPT_LN_BOBYQA, d), &nlopt_destroy);
  PolishRun run{robot, spec, variables, start.mode->generator, first_index, on_sample, cancel, optimiser.get(), {}};
  nlopt_set_lower_bounds1(optimiser.get(), 0.0);
  nlopt_set_upper_bounds1(optimiser.get(), 1.0);
  nlopt_set_min_objective(optimiser.get(), objective, &run);
  nlopt_set_maxeval(optimiser.get(), spec.polish_evaluations);
  // The sample's spacing is about samples^(-1/d) of each range: start the trust region well inside it.
  nlopt_set_initial_step1(optimiser.get(), 0.05);
  nlopt_set_xtol_abs1(optimiser.get(), 1e-5);
  Eigen::VectorXd x = variables.unit_of(start.setup).cwiseMax(0.0).cwiseMin(1.0);
  double score = 0.0;
  nlopt_optimize(optimiser.get(), x.data(), &score);  // any stop (budget, tolerance, force stop) keeps what was found
  return std::move(run.samples);
}

}  // namespace nnm
