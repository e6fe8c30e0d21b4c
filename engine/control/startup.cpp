#include "engine/control/startup.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace nnm {

void SmoothRamp::evaluate(double t_s, Eigen::Ref<Eigen::MatrixXd> out) const {
  // s(x) = sum_k c_k x^k, k = 5..9.
  static constexpr std::array<double, 10> kSmoothstep = {0, 0, 0, 0, 0, 126, -420, 540, -315, 70};
  const double x = std::clamp(t_s / duration_s, 0.0, 1.0);
  const bool inside = t_s > 0.0 && t_s < duration_s;
  out.setZero();
  const Eigen::VectorXd step = q_to_rad - q_from_rad;
  for (int m = 0; m <= 4; ++m) {
    if (m > 0 && !inside) break;
    // d^m s / dx^m = sum_k c_k k! / (k - m)! x^(k - m); each time derivative brings 1 / T.
    double derivative = 0.0;
    for (int k = static_cast<int>(kSmoothstep.size()) - 1; k >= m; --k) {
      double falling = 1.0;
      for (int j = 0; j < m; ++j) falling *= k - j;
      derivative += kSmoothstep[k] * falling * std::pow(x, k - m);
    }
    out.col(m) = step * (derivative / std::pow(duration_s, m));
  }
  out.col(0) += q_from_rad;
}

}  // namespace nnm
