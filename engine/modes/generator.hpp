#pragma once
// The generator of one mode (physics.md 2): brake orbits continued by pseudo-arclength from the linear mode, with an
// adaptive step, a branch-jump guard, events landed on by regula falsi, and one stop reason.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "engine/modes/conservative_system.hpp"
#include "engine/modes/modes.hpp"

namespace nnm {

// What each orbit is checked against; empty vectors mean no limit (analytic systems).
struct OrbitBounds {
  Eigen::VectorXd q_lower_rad, q_upper_rad;      // joint limits
  Eigen::VectorXd theta0_rad;                    // locked motors: phi = theta_0 - q
  Eigen::VectorXd phi_lower_rad, phi_upper_rad;  // deflection bounds
  std::vector<std::string> joint_names;          // for stop details; empty: "joint i"
};

struct GeneratorSetup {
  Eigen::VectorXd q_eq_rad;
  double potential_eq_J = 0.0;                   // V(q_eq)
  LinearMode mode;
  OrbitBounds bounds;
  double max_energy_J = 10.0;
  int max_points = 50;
  int orbit_samples = 33;
  ContinuationOptions options;
};

// Traces the generator of setup.mode in system (used by this thread only). on_point sees each point as it is accepted;
// cancel is polled before every shot.
GeneratorResult trace_generator(ConservativeSystem& system, const GeneratorSetup& setup,
                                const std::function<void(const GeneratorPoint&)>& on_point = {},
                                const std::atomic<bool>* cancel = nullptr);

}  // namespace nnm
