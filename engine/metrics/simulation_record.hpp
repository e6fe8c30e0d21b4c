#pragma once
// What a simulation records for its metrics (frames, palm marks, the windows) and the metrics themselves
// (physics.md 5): plain structs below engine/sim, so that the metrics need nothing of the simulation.
#include <Eigen/Core>
#include <limits>

namespace nnm {

inline constexpr double kNoEnergyTarget = std::numeric_limits<double>::quiet_NaN();

// The state and signals at one instant.
struct SimulationFrame {
  double t_s = 0.0;
  Eigen::VectorXd q_rad, qd_rad_s, theta_rad, thetad_rad_s;
  Eigen::VectorXd u_Nm;                               // motor input (locked motors: the holding torque)
  double energy_J = 0.0;                              // E of (3)
  double energy_target_J = kNoEnergyTarget;           // E_d, NaN without a target
  double supplied_energy_J = 0.0;                     // integral of psi^T theta' - q'^T D_l q' + q'^T tau_ext from 0
  double link_damping_Nms_rad = 0.0;                  // d of controllers 1 and 2 (else D_l of joint 1)
  Eigen::Vector3d p_WTcp_W = Eigen::Vector3d::Zero(); // TCP position in the base frame [m]
  double contact_force_N = 0.0;                       // F_z >= 0
};

// An instant found by root finding where the palm metric looks: a modal rest point (Dq^T q' = 0, arriving at the q+
// or the q- side) or a downward crossing of the plate height z*.
struct PalmMark {
  enum class Kind { rest_plus, rest_minus, plate_crossing };
  Kind kind = Kind::rest_plus;
  double t_s = 0.0;
  Eigen::Vector3d p_WTcp_W = Eigen::Vector3d::Zero();
  Eigen::VectorXd q_rad;
};

// An interval in which the input of one motor sat at its torque limit (the end of the run closes an open one).
struct SaturationInterval {
  int joint = 0;
  double begin_s = 0.0;
  double end_s = 0.0;
};

// Where the steady state starts and the mechanical-power window (study 4.19: 5 .. 10 s).
struct MetricWindows {
  double settle_time_s = 5.0;
  double power_start_s = 5.0;
  double power_end_s = 10.0;
};

// physics.md 5, computed by engine/metrics from the frames (and the rest points found by root finding).
struct SimulationMetrics {
  double settle_time_s = 0.0;
  double energy_error_ss_mean_J = kNoEnergyTarget;    // E - E_d over t >= settle_time_s
  double energy_error_ss_rms_J = kNoEnergyTarget;
  double energy_error_ss_min_J = kNoEnergyTarget;
  double energy_error_ss_max_J = kNoEnergyTarget;
  double distance_to_mode_rad = kNoEnergyTarget;      // RMS of the phase-free distance to the target orbit
  Eigen::Vector2d palm_var_xy_m2 = Eigen::Vector2d::Constant(kNoEnergyTarget);  // unbiased, study 4.15
  int palm_samples = 0;                               // rest points (or downward z* crossings) after settling
  double mechanical_power_W = kNoEnergyTarget;        // mean of sum |u_i theta_i'| over the power window
  double energy_balance_error_J = 0.0;                // max |E(t) - E(0) - supplied(t)|: integration accuracy
  double final_energy_J = 0.0;
  Eigen::VectorXd saturated_time_s;                   // per joint: time with the input at its torque limit
  Eigen::VectorXi saturation_count;                   // per joint: how many times it reached the limit
};

}  // namespace nnm
