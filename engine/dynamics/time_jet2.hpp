#pragma once
// A second-order Taylor jet along one direction (e.g. time along a motion): x, x' and x'' as three plain doubles, with
// exact arithmetic and elementary functions. It replaces a nested Eigen::AutoDiffScalar, whose expression templates
// the compiler did not inline (RNEA in nested AutoDiff was 87 % of an ESP simulation).
#include <cmath>

#include <Eigen/Core>

namespace nnm {

struct TimeJet2 {
  double x = 0.0, x_d1 = 0.0, x_d2 = 0.0;

  TimeJet2() = default;
  TimeJet2(double value) : x(value) {}  // NOLINT: implicit, constants enter expressions as in double arithmetic
  TimeJet2(double value, double d1, double d2) : x(value), x_d1(d1), x_d2(d2) {}
  double value() const { return x; }

  TimeJet2& operator+=(const TimeJet2& b) { x += b.x; x_d1 += b.x_d1; x_d2 += b.x_d2; return *this; }
  TimeJet2& operator-=(const TimeJet2& b) { x -= b.x; x_d1 -= b.x_d1; x_d2 -= b.x_d2; return *this; }
  TimeJet2& operator*=(const TimeJet2& b) { return *this = *this * b; }
  TimeJet2& operator/=(const TimeJet2& b) { return *this = *this / b; }

  friend TimeJet2 operator-(const TimeJet2& a) { return {-a.x, -a.x_d1, -a.x_d2}; }
  friend TimeJet2 operator+(const TimeJet2& a, const TimeJet2& b) { return {a.x + b.x, a.x_d1 + b.x_d1, a.x_d2 + b.x_d2}; }
  friend TimeJet2 operator-(const TimeJet2& a, const TimeJet2& b) { return {a.x - b.x, a.x_d1 - b.x_d1, a.x_d2 - b.x_d2}; }
  // Leibniz: (ab)'' = a'' b + 2 a' b' + a b''.
  friend TimeJet2 operator*(const TimeJet2& a, const TimeJet2& b) {
    return {a.x * b.x, a.x_d1 * b.x + a.x * b.x_d1, a.x_d2 * b.x + 2.0 * a.x_d1 * b.x_d1 + a.x * b.x_d2};
  }
  // A constant factor: the same numbers as its jet (s, 0, 0) gives, without the products by zero.
  friend TimeJet2 operator*(double s, const TimeJet2& b) { return {s * b.x, s * b.x_d1, s * b.x_d2}; }
  friend TimeJet2 operator*(const TimeJet2& a, double s) { return {a.x * s, a.x_d1 * s, a.x_d2 * s}; }
  // q = a / b from a = q b, differentiated twice.
  friend TimeJet2 operator/(const TimeJet2& a, const TimeJet2& b) {
    const double q = a.x / b.x, q_d1 = (a.x_d1 - q * b.x_d1) / b.x;
    return {q, q_d1, (a.x_d2 - 2.0 * q_d1 * b.x_d1 - q * b.x_d2) / b.x};
  }
  friend bool operator==(const TimeJet2& a, const TimeJet2& b) { return a.x == b.x && a.x_d1 == b.x_d1 && a.x_d2 == b.x_d2; }
  friend bool operator!=(const TimeJet2& a, const TimeJet2& b) { return !(a == b); }
};

// f(a) for f(a.x), f'(a.x), f''(a.x): the chain rule to second order.
inline TimeJet2 chain(const TimeJet2& a, double f, double f_d1, double f_d2) {
  return {f, f_d1 * a.x_d1, f_d2 * a.x_d1 * a.x_d1 + f_d1 * a.x_d2};
}
inline TimeJet2 sin(const TimeJet2& a) {
  const double s = std::sin(a.x), c = std::cos(a.x);
  return chain(a, s, c, -s);
}
inline TimeJet2 cos(const TimeJet2& a) {
  const double s = std::sin(a.x), c = std::cos(a.x);
  return chain(a, c, -s, -c);
}
inline TimeJet2 exp(const TimeJet2& a) {
  const double e = std::exp(a.x);
  return chain(a, e, e, e);
}
inline TimeJet2 log(const TimeJet2& a) { return chain(a, std::log(a.x), 1.0 / a.x, -1.0 / (a.x * a.x)); }
inline TimeJet2 sqrt(const TimeJet2& a) {
  const double r = std::sqrt(a.x);
  return chain(a, r, 0.5 / r, -0.25 / (r * a.x));
}

}  // namespace nnm

template <>
struct Eigen::NumTraits<nnm::TimeJet2> : Eigen::NumTraits<double> {
  using Real = nnm::TimeJet2;
  using NonInteger = nnm::TimeJet2;
  using Nested = nnm::TimeJet2;
  using Literal = double;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 0, ReadCost = 3, AddCost = 3, MulCost = 9 };
};
