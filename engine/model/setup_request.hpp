#pragma once
// The stiffness preset and equilibrium a computation starts from: the one input of modes, simulations, comparisons and
// design setups, and its one check. engine/modes/equilibrium resolves it to (q_eq, theta_0).
#include <Eigen/Core>
#include <optional>

#include "engine/model/robot.hpp"

namespace nnm {

// sigma and exactly one of q_eq_rad (the study's way) and theta_rad; no defaults (a request body's sigma defaults to
// the model's, server/api/setup_json).
struct SetupRequest {
  Eigen::VectorXd sigma_rad;                 // stiffness preset, one per joint
  std::optional<Eigen::VectorXd> q_eq_rad;   // desired link equilibrium: theta_0 = q_eq + psi^-1(g(q_eq))
  std::optional<Eigen::VectorXd> theta_rad;  // locked motor positions theta_0: q_eq solves dV/dq = 0 from theta_0
};

// A preset's sigma and q_eq.
SetupRequest preset_setup(const Preset& preset);

// Throws InputError naming the field as a request body does: "sigma_deg" (not one per joint, not finite, outside an
// element's range), "q_eq_deg" (neither or both of q_eq and theta given; q_eq not one finite value per joint),
// "theta_deg" (not one finite value per joint). Whether the equilibrium exists is resolve_equilibrium's check.
void validate_setup(const Robot& robot, const SetupRequest& setup);

}  // namespace nnm
