#include "engine/control/strike_learning.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace nnm {

StrikeLearning::StrikeLearning(Eigen::Vector3d target_W, Eigen::Matrix<double, 3, 2> axes_W,
                               const Eigen::MatrixXd& sensitivity_m_rad, double gain, int window_hits,
                               RestPotentialShift rest_potential_shift)
    : target_W_(std::move(target_W)), axes_W_(std::move(axes_W)), gain_(gain),
      window_hits_(static_cast<std::size_t>(std::max(window_hits, 1))),
      rest_potential_shift_(std::move(rest_potential_shift)),
      offset_rad_(Eigen::VectorXd::Zero(sensitivity_m_rad.cols())) {
  // The minimum-norm motor offset for a palm shift: S^+ = S^T (S S^T)^-1 through the SVD (S has rank 2 on an arm
  // whose palm can move in the plate's plane).
  correction_rad_m_ = gain * sensitivity_m_rad.completeOrthogonalDecomposition().pseudoInverse();
}

bool StrikeLearning::record_hit(double t_s, const Eigen::Vector3d& p_hit_W) {
  const Eigen::Vector2d miss = axes_W_.transpose() * (target_W_ - p_hit_W);
  cycles_.push_back({t_s, p_hit_W, miss});
  if (gain_ == 0.0) return false;
  const std::size_t count = std::min(window_hits_, cycles_.size());
  Eigen::Vector2d mean_miss = Eigen::Vector2d::Zero();
  for (std::size_t j = cycles_.size() - count; j < cycles_.size(); ++j) mean_miss += cycles_[j].miss_m / count;
  offset_rad_ += correction_rad_m_ * mean_miss;
  if (rest_potential_shift_) rest_potential_shift_J_ = rest_potential_shift_(offset_rad_);
  return true;
}

Eigen::Matrix<double, 3, 2> plate_axes(const Eigen::Vector3d& normal_W) {
  const Eigen::Vector3d n = normal_W.normalized();
  Eigen::Vector3d first = Eigen::Vector3d::UnitX() - n.x() * n;
  if (first.norm() < 1e-6) first = Eigen::Vector3d::UnitY() - n.y() * n;
  first.normalize();
  Eigen::Matrix<double, 3, 2> axes;
  axes.col(0) = first;
  axes.col(1) = n.cross(first);
  return axes;
}

}  // namespace nnm
