#pragma once
// A periodic reference q(t) as a truncated Fourier series: exactly periodic, with analytic derivatives up to the 4th
// (the ESP controller's q_d; physics.md 2, "Periodic reference for control").
#include <Eigen/Core>

namespace nnm {

// q(t) = mean + sum_{k=1..K} cos_k cos(k w t) + sin_k sin(k w t), w = 2 pi / period.
struct FourierReference {
  double period_s = 0.0;
  Eigen::VectorXd mean_rad;              // n
  Eigen::MatrixXd cos_rad;               // n x K, column k-1 is harmonic k
  Eigen::MatrixXd sin_rad;               // n x K
  int dof() const { return static_cast<int>(mean_rad.size()); }
  int harmonics() const { return static_cast<int>(cos_rad.cols()); }

  // Column m of out (n x (max_order + 1)) = d^m q / dt^m at t, m = 0..max_order <= 4. Allocation-free.
  void evaluate(double t_s, int max_order, Eigen::Ref<Eigen::MatrixXd> out) const;
  // d^order q / dt^order at t, order 0..4 (allocates).
  Eigen::VectorXd derivative(double t_s, int order) const;
};

// Fits one half period of a brake orbit, q_samples (n x (N + 1)) at t = j T/(2N), j = 0..N, from rest to rest. The orbit
// is even in t (time reversibility), so the series is a cosine series, whose coefficients come from the discrete cosine
// transform (spectrally accurate for smooth periodic q). At most max_harmonics (< N) are kept, and of those the top ones
// whose coefficients all stay below relative_truncation times the largest harmonic coefficient are dropped (they are
// at the level of the integration error).
FourierReference fit_brake_orbit_reference(double period_s, const Eigen::MatrixXd& q_samples, int max_harmonics,
                                           double relative_truncation = 1e-10);

}  // namespace nnm
