#include "engine/model/equilibrium_margins.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace nnm {
namespace {
std::string degrees(double rad) {
  std::ostringstream out;
  out.precision(4);
  out << rad * 180.0 / std::numbers::pi << " deg";
  return out.str();
}
}  // namespace

std::vector<InputWarning> equilibrium_margin_warnings(const Robot& robot, const std::vector<DeflectionBound>& bounds,
                                                      const Eigen::VectorXd& q_eq_rad, const Eigen::VectorXd& theta_rad,
                                                      const std::string& field) {
  std::vector<InputWarning> warnings;
  for (int i = 0; i < robot.dof(); ++i) {
    const Body& body = robot.rigid.bodies[i];
    const double margin_rad = kNearLimitFraction * (body.upper - body.lower);  // inf - inf: no limits, no warning
    if (std::isfinite(margin_rad) && (q_eq_rad[i] - body.lower < margin_rad || body.upper - q_eq_rad[i] < margin_rad))
      warnings.push_back({field, "joint '" + body.joint_name + "' rests at " + degrees(q_eq_rad[i]) + ", within " +
                                     degrees(margin_rad) + " of its limits " + degrees(body.lower) + " .. " +
                                     degrees(body.upper) + ": generators will soon end at the joint limit"});
    const double phi_rad = theta_rad[i] - q_eq_rad[i];
    const DeflectionBound& bound = bounds[i];
    const double limit_rad = phi_rad >= 0.0 ? bound.upper_rad : bound.lower_rad;
    if (std::isfinite(limit_rad) && std::abs(phi_rad) > kNearDeflectionBoundFraction * std::abs(limit_rad))
      warnings.push_back({field, "joint '" + body.joint_name + "' holds gravity at a deflection of " + degrees(phi_rad) +
                                     ", beyond " + std::to_string(static_cast<int>(100 * kNearDeflectionBoundFraction)) +
                                     "% of its bound " + degrees(limit_rad) +
                                     ": generators will soon end at the deflection bound"});
  }
  return warnings;
}

}  // namespace nnm
