#include "engine/metrics/palm_consistency.hpp"

#include <limits>

namespace nnm {

Eigen::Vector2d palm_variance_xy(const Eigen::Ref<const Eigen::Matrix3Xd>& p_W) {
  const Eigen::Index count = p_W.cols();
  if (count < 2) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Vector2d mean = p_W.topRows<2>().rowwise().mean();
  const Eigen::Matrix2Xd centred = p_W.topRows<2>().colwise() - mean;
  return centred.rowwise().squaredNorm() / static_cast<double>(count - 1);
}

}  // namespace nnm
