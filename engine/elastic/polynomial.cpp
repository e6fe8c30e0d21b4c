#include "engine/elastic/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nnm {
namespace {

// A point in (lo, hi) where p changes sign, given p(lo) and p(hi) of opposite signs and p monotone between them.
double bisect_sign_change(const std::vector<double>& p, double lo, double hi) {
  const bool lo_negative = polynomial_value(p, lo) < 0.0;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    const double value = polynomial_value(p, mid);
    if (value == 0.0) return mid;
    if ((value < 0.0) == lo_negative) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

// The interior points of (a, b) where p changes sign, ascending. Between two sign changes of p' the polynomial p is
// monotone, so it changes sign at most once there.
std::vector<double> sign_changes(const std::vector<double>& p, double a, double b) {
  std::vector<double> knots{a};
  if (p.size() > 2) {
    const std::vector<double> inner = sign_changes(polynomial_derivative(p), a, b);
    knots.insert(knots.end(), inner.begin(), inner.end());
  }
  knots.push_back(b);
  std::vector<double> changes;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double lo = knots[i], hi = knots[i + 1];
    const double p_lo = polynomial_value(p, lo), p_hi = polynomial_value(p, hi);
    if ((p_lo < 0.0 && p_hi > 0.0) || (p_lo > 0.0 && p_hi < 0.0)) changes.push_back(bisect_sign_change(p, lo, hi));
    // A zero at an interior knot separates a sign change only if the signs on either side differ.
    if (i + 2 < knots.size() && p_hi == 0.0) {
      const double p_next = polynomial_value(p, knots[i + 2]);
      if ((p_lo < 0.0 && p_next > 0.0) || (p_lo > 0.0 && p_next < 0.0)) changes.push_back(hi);
    }
  }
  return changes;
}

}  // namespace

double polynomial_value(const std::vector<double>& c, double x) {
  double value = 0.0;
  for (auto k = c.rbegin(); k != c.rend(); ++k) value = value * x + *k;
  return value;
}

std::vector<double> polynomial_derivative(const std::vector<double>& c) {
  std::vector<double> d;
  for (std::size_t k = 1; k < c.size(); ++k) d.push_back(static_cast<double>(k) * c[k]);
  return d;
}

std::vector<double> polynomial_shift(const std::vector<double>& c, double x0) {
  // Repeated synthetic division by (x - x0): the j-th remainder is the j-th coefficient in (x - x0).
  std::vector<double> d = c;
  const std::size_t n = d.size();
  for (std::size_t j = 0; j + 1 < n; ++j)
    for (std::size_t k = n - 1; k > j; --k) d[k - 1] += x0 * d[k];
  return d;
}

std::vector<double> polynomial_antiderivative(const std::vector<double>& c) {
  std::vector<double> integral{0.0};
  for (std::size_t k = 0; k < c.size(); ++k) integral.push_back(c[k] / static_cast<double>(k + 1));
  return integral;
}

double polynomial_min_on(const std::vector<double>& c, double a, double b) {
  double minimum = std::min(polynomial_value(c, a), polynomial_value(c, b));
  if (c.size() > 2)
    for (double x : sign_changes(polynomial_derivative(c), a, b)) minimum = std::min(minimum, polynomial_value(c, x));
  return minimum;
}

double polynomial_rounding_bound(const std::vector<double>& c, double a, double b) {
  const double r = std::max(std::abs(a), std::abs(b));
  double magnitude = 0.0, power = 1.0;
  for (double ck : c) {
    magnitude += std::abs(ck) * power;
    power *= r;
  }
  return 4.0 * static_cast<double>(c.size() + 1) * std::numeric_limits<double>::epsilon() * magnitude;
}

}  // namespace nnm
