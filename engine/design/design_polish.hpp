#pragma once
// The local polish of a candidate: a derivative-free NLopt run over the box of the free variables, each evaluation a
// continuation to the target energy (the same as the global sample's).
#include <atomic>
#include <functional>
#include <vector>

#include "engine/design/design.hpp"
#include "engine/design/design_space.hpp"

namespace nnm {

// Polishes start (which has a mode) on its generator with BOBYQA (COBYLA for a single variable, which BOBYQA's
// quadratic model cannot take) in the unit box, at most spec.polish_evaluations evaluations numbered from
// first_index. Its first evaluations are taken from probes (polish_probe's, in order) where their points agree;
// on_sample sees each setup evaluated here. Returns them all in evaluation order.
std::vector<DesignSample> polish(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables,
                                 const DesignSample& start, int first_index, const std::vector<DesignSample>& probes,
                                 const std::function<void(const DesignSample&)>& on_sample,
                                 const std::atomic<bool>* cancel);

// The unit points the polish from start evaluates first whatever their scores (the optimiser's initial set: BOBYQA's
// start and one step either way along each variable, 2 d + 1 points; COBYLA's 2 for d = 1), at most its budget: what
// a dry run with a constant objective asks for.
std::vector<Eigen::VectorXd> polish_probe_points(const DesignSpec& spec, const DesignVariables& variables,
                                                 const DesignSample& start);

// Evaluation `evaluation` (< polish_probe_points' count) of the polish from start, made ahead of the run.
DesignSample polish_probe(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables,
                          const DesignSample& start, int first_index, int evaluation, const std::atomic<bool>* cancel);

}  // namespace nnm
