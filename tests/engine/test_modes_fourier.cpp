// The Fourier reference: exact recovery of a known cosine series, analytic derivatives up to the 4th, periodicity.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/modes/fourier_reference.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kPi;

// q(t) = 0.3 + 0.2 cos(w t) - 0.05 cos(3 w t) + 0.01 cos(4 w t) per joint (scaled), even in t like a brake orbit.
Eigen::Vector2d known_series(double t, double w, int order) {
  const double c[5] = {0.3, 0.2, 0.0, -0.05, 0.01};
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (int k = 0; k <= 4; ++k) {
    const double wk = k * w;
    // d^m/dt^m cos(wk t) = wk^m cos(wk t + m pi / 2).
    const double value = (order == 0 && k == 0) ? 1.0 : (k == 0 ? 0.0 : std::pow(wk, order) * std::cos(wk * t + order * kPi / 2));
    q += c[k] * value * Eigen::Vector2d(1.0, -2.0);
  }
  return q;
}

TEST(FourierReference, RecoversAKnownCosineSeriesWithItsDerivatives) {
  const double period = 0.4, w = 2.0 * kPi / period;
  const int N = 16;  // samples on the half period, t = j T / (2N)
  Eigen::MatrixXd samples(2, N + 1);
  for (int j = 0; j <= N; ++j) samples.col(j) = known_series(j * period / (2.0 * N), w, 0);
  const FourierReference ref = fit_brake_orbit_reference(period, samples, N - 1);
  // The DCT of a band-limited series is exact up to rounding (coefficients O(0.1), 17 samples): 1e-14.
  EXPECT_EQ(ref.harmonics(), 4);  // harmonics above the 4th vanish and are truncated
  EXPECT_NEAR(ref.mean_rad(0), 0.3, 1e-14);
  EXPECT_NEAR(ref.cos_rad(0, 0), 0.2, 1e-14);
  EXPECT_NEAR(ref.cos_rad(0, 1), 0.0, 1e-14);
  EXPECT_NEAR(ref.cos_rad(1, 2), 0.1, 1e-14);
  EXPECT_NEAR(ref.sin_rad.cwiseAbs().maxCoeff(), 0.0, 0.0);
  // Derivatives against the closed form, relative to the order's scale (w^m): rounding only, 1e-12.
  Eigen::MatrixXd out(2, 5);
  for (double t : {0.0, 0.013, 0.17, 0.33, 1.234}) {
    ref.evaluate(t, 4, out);
    for (int m = 0; m <= 4; ++m) {
      const double scale = std::pow(w, m);
      EXPECT_NEAR((out.col(m) - known_series(t, w, m)).cwiseAbs().maxCoeff() / scale, 0.0, 1e-12) << "order " << m;
      EXPECT_NEAR((ref.derivative(t, m) - out.col(m)).norm(), 0.0, 0.0);
    }
  }
}

TEST(FourierReference, IsExactlyPeriodicInEveryDerivative) {
  FourierReference ref;
  ref.period_s = 0.37;
  ref.mean_rad = Eigen::Vector3d(0.1, -0.2, 0.3);
  ref.cos_rad = Eigen::MatrixXd::Random(3, 6);
  ref.sin_rad = Eigen::MatrixXd::Random(3, 6);  // a general reference (e.g. a phase-shifted baseline) has sines too
  Eigen::MatrixXd a(3, 5), b(3, 5);
  for (double t : {0.0, 0.05, 0.2}) {
    ref.evaluate(t, 4, a);
    ref.evaluate(t + 3.0 * ref.period_s, 4, b);
    for (int m = 0; m <= 4; ++m) {
      // The angle recurrence and t + 3T round at 1e-15 relative to (6 w)^m: 1e-11 of that scale.
      const double scale = std::pow(6.0 * 2.0 * kPi / ref.period_s, m);
      EXPECT_NEAR((a.col(m) - b.col(m)).cwiseAbs().maxCoeff() / scale, 0.0, 1e-11) << "order " << m;
    }
  }
  // The first derivative of b sin(w t) at 0 is b w: a check of the sine branch.
  ref.mean_rad.setZero();
  ref.cos_rad.setZero();
  ref.sin_rad.setZero();
  ref.sin_rad(1, 1) = 0.5;  // harmonic 2
  EXPECT_NEAR(ref.derivative(0.0, 1)(1), 0.5 * 2.0 * 2.0 * kPi / ref.period_s, 1e-12);
  EXPECT_NEAR(ref.derivative(0.0, 3)(1), -0.5 * std::pow(2.0 * 2.0 * kPi / ref.period_s, 3), 1e-9);
}

}  // namespace
}  // namespace nnm
