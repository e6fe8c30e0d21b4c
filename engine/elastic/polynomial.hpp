#pragma once
// Real polynomials as coefficient vectors c_0..c_m of sum_k c_k x^k: evaluation, derivative, shift, minimum on an interval.
#include <vector>

namespace nnm {

// sum_k c_k x^k by Horner's rule (0 for an empty vector).
double polynomial_value(const std::vector<double>& c, double x);

// Coefficients of the derivative (empty for a constant).
std::vector<double> polynomial_derivative(const std::vector<double>& c);

// Coefficients d of the same polynomial in (x - x0): sum_k c_k x^k = sum_j d_j (x - x0)^j.
std::vector<double> polynomial_shift(const std::vector<double>& c, double x0);

// Coefficients of the antiderivative that vanishes at 0.
std::vector<double> polynomial_antiderivative(const std::vector<double>& c);

// Minimum of the polynomial on [a, b], a <= b: the endpoints and the interior points where its derivative changes sign,
// found by bisection between the sign changes of the next derivative (recursively), so no root is missed.
double polynomial_min_on(const std::vector<double>& c, double a, double b);

// Bound on the rounding error of polynomial_value on [a, b]: a few ulps of sum_k |c_k| max(|a|, |b|)^k per Horner step.
double polynomial_rounding_bound(const std::vector<double>& c, double a, double b);

}  // namespace nnm
