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
// first_index. on_sample sees each evaluated setup. Returns them in evaluation order.
std::vector<DesignSample> polish(const Robot& robot, const DesignSpec& spec, const DesignVariables& variables,
                                 const DesignSample& start, int first_index,
                                 const std::function<void(const DesignSample&)>& on_sample,
                                 const std::atomic<bool>* cancel);

}  // namespace nnm
