#pragma once
// The equilibrium of the arm with locked motors (physics.md 2), both ways round, and the check that it is a strict
// minimum of V inside the joint limits and deflection bounds.
#include <string>

#include "engine/model/setup_request.hpp"
#include "engine/modes/conservative_system.hpp"
#include "engine/modes/modes.hpp"
#include "engine/plant/elastic_arm.hpp"

namespace nnm {

// A stationary point of V by Newton's method with a backtracking line search on V (Hessian shifted where it is not
// positive definite), from q_start. Throws InputError(field) when it does not converge.
Eigen::VectorXd minimize_potential(ConservativeSystem& system, const Eigen::VectorXd& q_start, const std::string& field);

// q_eq for motors locked at theta_0 (Newton from q = theta_0). Throws InputError(field) unless q_eq is a strict
// minimum inside the joint limits and deflection bounds.
Equilibrium equilibrium_from_motors(const ElasticArm& arm, const Eigen::VectorXd& theta0_rad,
                                    const std::string& field = "theta_deg");

// theta_0 = q_eq + psi^-1(g(q_eq)) for a desired link equilibrium. Throws InputError(field) when a spring cannot hold
// g(q_eq) within its deflection bound, or q_eq is not a strict minimum inside the joint limits.
Equilibrium equilibrium_from_link(const ElasticArm& arm, const Eigen::VectorXd& q_eq_rad,
                                  const std::string& field = "q_eq_deg");

// The equilibrium of a setup on `arm` (the robot at setup.sigma_rad): from q_eq or from theta_0, whichever it gives.
// Throws InputError "sigma_deg", "q_eq_deg" or "theta_deg" (validate_setup, then the checks above).
Equilibrium resolve_equilibrium(const ElasticArm& arm, const SetupRequest& setup);

// The same for the robot at the setup's sigma: the check of a request before anything is computed.
Equilibrium checked_equilibrium(const Robot& robot, const SetupRequest& setup);

}  // namespace nnm
