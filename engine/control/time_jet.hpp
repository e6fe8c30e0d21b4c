#pragma once
// Second-order forward mode along time: a TimeJet2 (engine/dynamics/autodiff.hpp) carries x, x' and x''. ESP needs
// tau_c'' and the baseline theta_d'' exactly (physics.md 3.6: no numerical differentiation of signals).
#include <Eigen/Core>

#include "engine/dynamics/autodiff.hpp"

namespace nnm {

inline TimeJet2 time_jet(double x, double x_d1, double x_d2) { return {x, x_d1, x_d2}; }
inline double jet_value(const TimeJet2& jet) { return jet.x; }
inline double jet_d1(const TimeJet2& jet) { return jet.x_d1; }
inline double jet_d2(const TimeJet2& jet) { return jet.x_d2; }

// Columns 0, 1, 2 of derivatives (n x >= 3) as jets: x, x', x''.
inline Eigen::VectorX<TimeJet2> time_jets(const Eigen::Ref<const Eigen::MatrixXd>& derivatives) {
  Eigen::VectorX<TimeJet2> jets(derivatives.rows());
  for (Eigen::Index i = 0; i < derivatives.rows(); ++i)
    jets(i) = time_jet(derivatives(i, 0), derivatives(i, 1), derivatives(i, 2));
  return jets;
}

// First order along time (x, x'), for a pass that needs one derivative (the link jerk's). Its x and x' are those of
// TimeJet2 arithmetic bit for bit (the same products in the same order); a product with a TimeJet2 drops its x''.
struct TimeJet1 {
  double x = 0.0, x_d1 = 0.0;

  TimeJet1() = default;
  explicit TimeJet1(double value, double d1 = 0.0) : x(value), x_d1(d1) {}
  explicit TimeJet1(const TimeJet2& jet) : x(jet.x), x_d1(jet.x_d1) {}

  friend TimeJet1 operator+(const TimeJet1& a, const TimeJet1& b) { return TimeJet1(a.x + b.x, a.x_d1 + b.x_d1); }
  friend TimeJet1 operator-(const TimeJet1& a, const TimeJet1& b) { return TimeJet1(a.x - b.x, a.x_d1 - b.x_d1); }
  friend TimeJet1 operator*(const TimeJet1& a, const TimeJet1& b) {
    return TimeJet1(a.x * b.x, a.x_d1 * b.x + a.x * b.x_d1);
  }
  friend TimeJet1 operator*(const TimeJet2& a, const TimeJet1& b) { return TimeJet1(a) * b; }
  friend TimeJet1 operator*(const TimeJet1& a, const TimeJet2& b) { return a * TimeJet1(b); }
  friend TimeJet1 operator*(double s, const TimeJet1& b) { return TimeJet1(s * b.x, s * b.x_d1); }
};

}  // namespace nnm
