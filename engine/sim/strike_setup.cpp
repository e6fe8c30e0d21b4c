#include "engine/sim/strike_setup.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/modes/locked_motor_arm.hpp"

namespace nnm {
namespace {

// V_rest(theta_0 + offset) - V_rest(theta_0) by Newton from the last equilibrium found (the offset moves in small steps).
RestPotentialShift rest_potential_shift(const ElasticArm& arm, const Equilibrium& eq) {
  auto shared_arm = std::make_shared<const ElasticArm>(arm);
  auto q_last = std::make_shared<Eigen::VectorXd>(eq.q_rad);
  return [shared_arm, q_last, theta_0 = eq.theta_rad, potential_J = eq.potential_J](const Eigen::VectorXd& offset_rad) {
    LockedMotorArm system(shared_arm, theta_0 + offset_rad);
    *q_last = minimize_potential(system, *q_last, "controller.strike");
    return system.potential(*q_last) - potential_J;
  };
}

}  // namespace

Eigen::MatrixXd palm_sensitivity_at(const ElasticArm& arm, const Equilibrium& eq, const Eigen::VectorXd& q_rad) {
  constexpr double kStep_rad = 1e-4;  // central differences: error ~ step^2 times the third derivative, far below S
  const int n = arm.dof();
  LockedMotorArm system(std::make_shared<const ElasticArm>(arm), eq.theta_rad);
  const auto palm_moved_with = [&](const Eigen::VectorXd& theta_rad) {
    const Equilibrium moved = equilibrium_from_motors(arm, theta_rad, "controller.strike");
    return *system.tcp_position(q_rad + moved.q_rad - eq.q_rad);
  };
  Eigen::MatrixXd sensitivity(3, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd plus = eq.theta_rad, minus = eq.theta_rad;
    plus(i) += kStep_rad;
    minus(i) -= kStep_rad;
    sensitivity.col(i) = (palm_moved_with(plus) - palm_moved_with(minus)) / (2 * kStep_rad);
  }
  return sensitivity;
}

PathCrossing path_crossing(const Eigen::MatrixXd& palm_path_W, const PlatePlane& plane) {
  for (Eigen::Index k = 0; k + 1 < palm_path_W.cols(); ++k) {
    const double above = plane.normal_W.dot(palm_path_W.col(k) - plane.point_W);
    const double next = plane.normal_W.dot(palm_path_W.col(k + 1) - plane.point_W);
    if ((above > 0.0) != (next > 0.0)) return {k, above / (above - next)};
  }
  return {};
}

Eigen::Vector3d path_direction_at_plate(const Eigen::MatrixXd& palm_path_W, const PlatePlane& plane) {
  const PathCrossing crossing = path_crossing(palm_path_W, plane);
  if (crossing.k < 0) return -plane.normal_W;
  const Eigen::Vector3d step = palm_path_W.col(crossing.k + 1) - palm_path_W.col(crossing.k);
  return (plane.normal_W.dot(step) < 0.0 ? step : Eigen::Vector3d(-step)).normalized();
}

int strike_window_hits(double slowest_omega_rad_s, double target_period_s) {
  return std::max(1, static_cast<int>(std::lround(2.0 * std::numbers::pi / slowest_omega_rad_s / target_period_s)));
}

std::shared_ptr<StrikeLearning> make_strike_learning(const ElasticArm& arm, const Equilibrium& eq,
                                                     const ImpactParams& plate, const GeneratorPoint& target,
                                                     double slowest_omega_rad_s, const StrikeLearningParams& params) {
  const OrbitSamples& orbit = target.orbit;
  const PlatePlane plane = plate_plane(plate);
  const Eigen::Matrix<double, 3, 2> axes = plate_axes(plane.normal_W);
  const Eigen::Vector3d on_plate = params.target_W - plane.normal_W * plane.normal_W.dot(params.target_W - plane.point_W);
  const PathCrossing crossing = path_crossing(orbit.p_WTcp_m, plane);
  const Eigen::VectorXd q_hit = crossing.k < 0 ? eq.q_rad
                                               : Eigen::VectorXd((1.0 - crossing.s) * orbit.q_rad.col(crossing.k) +
                                                                 crossing.s * orbit.q_rad.col(crossing.k + 1));
  const Eigen::Vector3d v = path_direction_at_plate(orbit.p_WTcp_m, plane);
  const Eigen::Matrix3d along_path = Eigen::Matrix3d::Identity() - v * plane.normal_W.transpose() / plane.normal_W.dot(v);
  const Eigen::MatrixXd hit_sensitivity = axes.transpose() * along_path * palm_sensitivity_at(arm, eq, q_hit);
  return std::make_shared<StrikeLearning>(on_plate, axes, hit_sensitivity, params.gain,
                                          strike_window_hits(slowest_omega_rad_s, target.period_s),
                                          rest_potential_shift(arm, eq));
}

}  // namespace nnm
