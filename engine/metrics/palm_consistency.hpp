#pragma once
// Palm consistency (physics.md 5): the spread of the TCP's x and y where the hammer would hit.
#include <Eigen/Core>

namespace nnm {

// Unbiased variances (Var(x), Var(y)) [m^2] of the columns of p_W (3 x N), study eq. 4.15; NaN for N < 2.
Eigen::Vector2d palm_variance_xy(const Eigen::Ref<const Eigen::Matrix3Xd>& p_W);

}  // namespace nnm
