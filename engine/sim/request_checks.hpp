#pragma once
// Checks of a simulation or comparison request against the model before anything is computed: sizes, sigma, the
// equilibrium (within the joint limits), mode numbers, and bounds on every number beyond which a run is meaningless or
// cannot end (README "Scenario files"). InputError naming the scenario field.
#include <Eigen/Core>

#include "engine/model/robot.hpp"
#include "engine/modes/modes.hpp"
#include "engine/sim/compare.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

// Bounds on request numbers (README "Scenario files" lists them with their reasons).
struct ScenarioBounds {
  static constexpr double max_duration_s = 1e4;                   // also bounds the palm marks (a few per period)
  static constexpr double min_sample_rate_Hz = 1e-3, max_sample_rate_Hz = 1e5;
  static constexpr double max_frames = 5e5;                       // duration times sample rate: 1.5 GB at the cap
  static constexpr double max_steps = 1e7;                        // duration / integrator.max_step: minutes of CPU
  static constexpr double min_rtol = 1e-12, max_rtol = 1e-2;
  static constexpr double min_atol = 1e-14, max_atol = 1e-2;
  static constexpr double min_max_step_s = 1e-6, max_max_step_s = 1.0;
  static constexpr double max_plate_stiffness_N_m = 1e7;          // impacts.K: K > 0
  static constexpr double max_plate_damping_Ns_m = 1e5;           // impacts.d: d >= 0
  static constexpr double plate_reach_margin_m = 0.1;             // the plate's distance from the base <= reach + this
  static constexpr double max_hunt_crossley_stiffness_N_mn = 1e12;  // impacts.K of Hunt-Crossley: k > 0
  static constexpr double max_hunt_crossley_damping_Ns_mn1 = 1e12;  // impacts.lambda >= 0
  static constexpr double max_hunt_crossley_exponent = 3.0;       // impacts.n within 1 .. 3
  static constexpr double max_stiffness_gain_Nm_rad = 1e7;        // kp, K_theta
  static constexpr double max_damping_gain_Nms_rad = 1e5;         // kd, D, D_theta, friction
  static constexpr double max_link_damping_Nms_rad = 1e3;         // |d| of free release, K_E
  static constexpr double min_energy_J = kMinModeEnergyJ, max_energy_J = 1e4;  // mode energies
  static constexpr double max_eps = 10.0, max_velocity_scale_rad2_s = 1e4;  // energy pumping
};

// Everything of a simulation request that does not need the modes (an energy beyond a branch's reach does).
void check_simulation_request(const Robot& robot, const SimulationRequest& request);

// The same for a comparison: "generator", "energy", "duration", "sample_rate" and the equilibrium fields.
void check_comparison_request(const Robot& robot, const ComparisonRequest& request);

}  // namespace nnm
