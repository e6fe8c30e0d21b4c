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

using Optimiser = std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)>;

// The optimiser of a polish over d > 0 variables, objective(x, data) not yet set; x0 gets the start.
Optimiser make_optimiser(const DesignSpec& spec, const DesignVariables& variables, const DesignSample& start,
                         Eigen::VectorXd& x0) {
  const unsigned d = static_cast<unsigned>(variables.count());
  Optimiser optimiser(nlopt_create(d == 1 ? NLOPT_LN_COBYLA : NLOPT_LN_BOBYQA, d), &nlopt_destroy);
  nlopt_set_lower_bounds1(optimiser.get(), 0.0);
  nlopt_set_upper_bounds1(optimiser.get(), 1.0);
  nlopt_set_maxeval(optimiser.get(), spec.polish_evaluations);
  // The sample's spacing is about samples^(-1/d) of each range: start the trust region well inside it.
  nlopt_set_initial_step1(optimiser.get(), 0.05);
  nlopt_set_xtol_abs1(optimiser.get(), 1e-5);
  x0 = variables.unit_of(start.setup).cwiseMax(0.0).cwiseMin(1.0);
  return optimiser;
}

// The polish's evaluation at unit point x, numbered index.
DesignSample evaluated_at(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables, int generator,
                          const Eigen::VectorXd& x, int index, const std::atomic<bool>* cancel) {
  DesignSample sample;
  sample.index = index;
  sample.continued = true;
  sample.setup = variables.setup_at(x);
  auto outcome = continue_setup(robot, spec.target, sample.setup, generator, cancel);
  if (auto* e = std::get_if<DesignEvaluation>(&outcome)) sample.mode = *e;
  else sample.failure = std::get<std::string>(outcome);
  return sample;
}

struct PolishRun {
  const Robot& robot;
  const DesignSpec& spec;
  const DesignVariables& variables;
  int generator;
  int first_index;
  const std::vector<DesignSample>& probes;
  std::vector<Eigen::VectorXd> probe_points;
  const std::function<void(const DesignSample&)>& on_sample;
  const std::atomic<bool>* cancel;
  nlopt_opt optimiser;
  std::vector<DesignSample> samples;

  double evaluate(const double* x_data) {
    if (cancel && cancel->load()) {
      nlopt_force_stop(optimiser);
      return kNoModeScore;
    }
    const Eigen::Map<const Eigen::VectorXd> x(x_data, variables.count());
    const std::size_t k = samples.size();
    if (k < probes.size() && k < probe_points.size() && x == probe_points[k]) {
      samples.push_back(probes[k]);  // already reported by its probe task
    } else {
      samples.push_back(evaluated_at(robot, spec, variables, generator, x, first_index + static_cast<int>(k), cancel));
      if (on_sample) on_sample(samples.back());
    }
    return samples.back().mode ? samples.back().mode->score : kNoModeScore;
  }
};

double objective(unsigned, const double* x, double*, void* data) { return static_cast<PolishRun*>(data)->evaluate(x); }

// Records the points asked for and scores them all alike.
double recording_objective(unsigned d, const double* x, double*, void* data) {
  static_cast<std::vector<Eigen::VectorXd>*>(data)->push_back(Eigen::Map<const Eigen::VectorXd>(x, d));
  return 0.0;
}

}  // namespace

std::vector<DesignSample> polish(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables,
                                 const DesignSample& start, int first_index, const std::vector<DesignSample>& probes,
                                 const std::function<void(const DesignSample&)>& on_sample,
                                 const std::atomic<bool>* cancel) {
  if (variables.count() == 0 || spec.polish_evaluations < 1) return {};
  Eigen::VectorXd x;
  Optimiser optimiser = make_optimiser(spec, variables, start, x);
  PolishRun run{robot,   spec,     variables, start.mode->generator, first_index, probes,
                probes.empty() ? std::vector<Eigen::VectorXd>{} : polish_probe_points(spec, variables, start),
                on_sample, cancel,    optimiser.get(),         {}};
  nlopt_set_min_objective(optimiser.get(), objective, &run);
  double score = 0.0;
  nlopt_optimize(optimiser.get(), x.data(), &score);  // any stop (budget, tolerance, force stop) keeps what was found
  return std::move(run.samples);
}

std::vector<Eigen::VectorXd> polish_probe_points(const DesignSpec& spec, const DesignVariables& variables,
                                                 const DesignSample& start) {
  const int d = variables.count();
  if (d == 0 || spec.polish_evaluations < 1) return {};
  Eigen::VectorXd x;
  Optimiser optimiser = make_optimiser(spec, variables, start, x);
  nlopt_set_maxeval(optimiser.get(), std::min(spec.polish_evaluations, d == 1 ? 2 : 2 * d + 1));
  std::vector<Eigen::VectorXd> points;
  nlopt_set_min_objective(optimiser.get(), recording_objective, &points);
  double score = 0.0;
  nlopt_optimize(optimiser.get(), x.data(), &score);
  return points;
}

DesignSample polish_probe(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables,
                          const DesignSample& start, int first_index, int evaluation, const std::atomic<bool>* cancel) {
  const std::vector<Eigen::VectorXd> points = polish_probe_points(spec, variables, start);
  return evaluated_at(robot, spec, variables, start.mode->generator, points.at(evaluation), first_index + evaluation,
                      cancel);
}

}  // namespace nnm
