#pragma once
// Linear normal modes at an equilibrium: K v = omega^2 M0 v (physics.md 2).
#include <vector>

#include "engine/modes/conservative_system.hpp"
#include "engine/modes/modes.hpp"

namespace nnm {

// Modes by ascending frequency, M0-normalized, each with its largest component positive. Throws InputError("q_eq_deg")
// when the Hessian is not positive definite.
std::vector<LinearMode> linear_modes(ConservativeSystem& system, const Eigen::VectorXd& q_eq);

}  // namespace nnm
