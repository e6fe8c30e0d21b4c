#include "engine/modes/fourier_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace nnm {

void FourierReference::evaluate(double t_s, int max_order, Eigen::Ref<Eigen::MatrixXd> out) const {
  if (max_order < 0 || max_order > 4 || out.rows() != dof() || out.cols() != max_order + 1)
    throw std::invalid_argument("FourierReference::evaluate: order 0..4 and an n x (order + 1) output");
  const double w = 2.0 * std::numbers::pi / period_s;
  out.setZero();
  out.col(0) = mean_rad;
  // cos(k w t), sin(k w t) by the angle-addition recurrence: one sin/cos pair for all harmonics.
  const double c1 = std::cos(w * t_s), s1 = std::sin(w * t_s);
  double ck = c1, sk = s1;
  // Entry by entry: column expressions on n = 4 rows cost more in Eigen's set-up than in arithmetic (the ESP law's
  // reference was 15 % of a tracking simulation); the same products in the same order.
  for (int k = 1; k <= harmonics(); ++k) {
    const double wk = k * w;
    // d^m/dt^m of a cos + b sin cycles through (a c + b s), (-a s + b c), -(a c + b s), -(-a s + b c), ...: the
    // factor of order m is sign * (k w)^m.
    double factor[5], scale = 1.0;
    for (int m = 0; m <= max_order; ++m) {
      factor[m] = ((m % 4 < 2) ? 1.0 : -1.0) * scale;
      scale *= wk;
    }
    for (int i = 0; i < dof(); ++i) {
      const double a = cos_rad(i, k - 1), b = sin_rad(i, k - 1);
      const double even = a * ck + b * sk, odd = b * ck - a * sk;
      for (int m = 0; m <= max_order; m += 2) out(i, m) += factor[m] * even;
      for (int m = 1; m <= max_order; m += 2) out(i, m) += factor[m] * odd;
    }
    const double next_c = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1;
    ck = next_c;
  }
}

Eigen::VectorXd FourierReference::derivative(double t_s, int order) const {
  Eigen::MatrixXd out(dof(), order + 1);
  evaluate(t_s, order, out);
  return out.col(order);
}

FourierReference fit_brake_orbit_reference(double period_s, const Eigen::MatrixXd& q_samples, int max_harmonics,
                                           double relative_truncation) {
  const int n = static_cast<int>(q_samples.rows());
  const int N = static_cast<int>(q_samples.cols()) - 1;
  if (N < 2 || max_harmonics < 0 || !(period_s > 0.0))
    throw std::invalid_argument("fit_brake_orbit_reference: needs >= 3 samples and a positive period");
  // DCT-I of the even extension: a_k = (2/N) [q_0/2 + sum_{j=1}^{N-1} q_j cos(pi k j / N) + (-1)^k q_N / 2].
  const int K = std::min(max_harmonics, N - 1);
  Eigen::MatrixXd a(n, K + 1);
  for (int k = 0; k <= K; ++k) {
    Eigen::VectorXd sum = 0.5 * (q_samples.col(0) + ((k % 2 == 0) ? 1.0 : -1.0) * q_samples.col(N));
    for (int j = 1; j < N; ++j) sum += std::cos(std::numbers::pi * k * j / N) * q_samples.col(j);
    a.col(k) = (2.0 / N) * sum;
  }
  const double largest = K > 0 ? a.rightCols(K).cwiseAbs().maxCoeff() : 0.0;
  int kept = K;
  while (kept > 0 && a.col(kept).cwiseAbs().maxCoeff() <= relative_truncation * largest) --kept;
  FourierReference reference;
  reference.period_s = period_s;
  reference.mean_rad = 0.5 * a.col(0);
  reference.cos_rad = a.middleCols(1, kept);
  reference.sin_rad = Eigen::MatrixXd::Zero(n, kept);
  return reference;
}

}  // namespace nnm
