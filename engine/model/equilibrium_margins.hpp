#pragma once
// Warnings for an equilibrium that is valid but close to where the modes stop: a joint limit or a deflection bound.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/common/warnings.hpp"
#include "engine/elastic/elastic.hpp"
#include "engine/model/robot.hpp"

namespace nnm {

// Within this fraction of a joint's range from a limit, or beyond it of a deflection bound, is "near".
inline constexpr double kNearLimitFraction = 0.05;
inline constexpr double kNearDeflectionBoundFraction = 0.9;

// One warning (field `field`) per joint (bounds: each joint's element's) whose q_eq lies within kNearLimitFraction of its range from a limit, or whose
// deflection theta - q exceeds kNearDeflectionBoundFraction of its bound: generators from there soon end at it.
std::vector<InputWarning> equilibrium_margin_warnings(const Robot& robot, const std::vector<DeflectionBound>& bounds,
                                                      const Eigen::VectorXd& q_eq_rad, const Eigen::VectorXd& theta_rad,
                                                      const std::string& field);

}  // namespace nnm
