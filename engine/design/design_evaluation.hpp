#pragma once
// A setup's generators judged against the target: cheaply by the linear modes and the TCP Jacobian (the screen), and
// exactly by compute_modes up to the target energy.
#include <string>
#include <variant>
#include <vector>

#include "engine/design/design.hpp"

namespace nnm {

// Direction error, terms and score of an evaluation whose frequency, palm direction, stroke, straightness and
// stability are set.
void judge(const DesignTarget& target, DesignEvaluation& evaluation);

// The setup's equilibrium (fills the one of q_eq and theta_0 it was not made from) and, per generator the target
// considers, the linear mode's frequency and its palm stroke at the target energy (amplitude sqrt(2 E) / omega along
// the M0-normalised shape). Throws InputError when the setup has no admissible equilibrium.
std::vector<DesignEvaluation> screen_setup(const Robot& robot, const DesignTarget& target, DesignSetup& setup);

// The generator at the target energy by compute_modes (which also fills the setup's other equilibrium side), or why
// not (the stop detail of a generator ending before it, or the equilibrium's InputError).
std::variant<DesignEvaluation, std::string> continue_setup(const Robot& robot, const DesignTarget& target,
                                                           DesignSetup& setup, int generator,
                                                           const std::atomic<bool>* cancel);

}  // namespace nnm
