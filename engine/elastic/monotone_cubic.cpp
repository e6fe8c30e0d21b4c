#include "engine/elastic/monotone_cubic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nnm {
namespace {

double piece_integral(const MonotoneCubic::Piece& piece, double u) {
  return u * (piece.c[0] + u * (piece.c[1] / 2.0 + u * (piece.c[2] / 3.0 + u * piece.c[3] / 4.0)));
}

// Node slopes (Fritsch & Carlson 1980): three-point estimates, then each interval's (alpha, beta) = slopes / secant
// pulled into the disk of radius 3, which makes every cubic piece monotone.
std::vector<double> fritsch_carlson_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), secant(n - 1), m(n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    secant[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) return {secant[0], secant[0]};
  // Interior: slope at x_k of the parabola through three nodes; ends: the one-sided three-point formula.
  for (std::size_t k = 1; k + 1 < n; ++k)
    m[k] = (h[k] * secant[k - 1] + h[k - 1] * secant[k]) / (h[k - 1] + h[k]);
  m[0] = ((2.0 * h[0] + h[1]) * secant[0] - h[0] * secant[1]) / (h[0] + h[1]);
  m[n - 1] = ((2.0 * h[n - 2] + h[n - 3]) * secant[n - 2] - h[n - 2] * secant[n - 3]) / (h[n - 2] + h[n - 3]);
  m[0] = std::max(m[0], 0.0);
  m[n - 1] = std::max(m[n - 1], 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double alpha = m[k] / secant[k], beta = m[k + 1] / secant[k];
    const double radius_sq = alpha * alpha + beta * beta;
    if (radius_sq > 9.0) {
      const double scale = 3.0 / std::sqrt(radius_sq);
      m[k] = scale * alpha * secant[k];
      m[k + 1] = scale * beta * secant[k];
    }
  }
  return m;
}

}  // namespace

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  const std::size_t n = x_.size();
  bool valid = n >= 2 && y_.size() == n && x_.front() <= 0.0 && 0.0 <= x_.back();
  for (std::size_t k = 0; valid && k + 1 < n; ++k) valid = x_[k] < x_[k + 1] && y_[k] < y_[k + 1];
  if (!valid) throw std::logic_error("MonotoneCubic: nodes must be strictly increasing in x and y and span 0");
  slope_ = fritsch_carlson_slopes(x_, y_);
  // Integrate outward from the piece holding 0, negating that piece's own integral so that the integral at 0 is 0.
  integral_.assign(n, 0.0);
  const auto k0 = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), 0.0) - x_.begin() - 1);
  if (k0 + 1 < n) integral_[k0] = -piece_integral(interval_piece(k0), 0.0 - x_[k0]);
  for (std::size_t k = k0; k + 1 < n; ++k) integral_[k + 1] = integral_[k] + piece_integral(interval_piece(k), x_[k + 1] - x_[k]);
  for (std::size_t k = k0; k-- > 0;) integral_[k] = integral_[k + 1] - piece_integral(interval_piece(k), x_[k + 1] - x_[k]);
}

MonotoneCubic::Piece MonotoneCubic::interval_piece(std::size_t k) const {
  const double h = x_[k + 1] - x_[k];
  const double secant = (y_[k + 1] - y_[k]) / h;
  const double m0 = slope_[k], m1 = slope_[k + 1];
  return {x_[k], {y_[k], m0, (3.0 * secant - 2.0 * m0 - m1) / h, (m0 + m1 - 2.0 * secant) / (h * h)}, integral_[k]};
}

MonotoneCubic::Piece MonotoneCubic::piece_at(double x) const {
  const std::size_t n = x_.size();
  if (x < x_.front()) return {x_.front(), {y_.front(), slope_.front(), 0.0, 0.0}, integral_.front()};
  if (x >= x_.back()) return {x_.back(), {y_.back(), slope_.back(), 0.0, 0.0}, integral_.back()};
  const auto k = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin() - 1);
  return interval_piece(std::min(k, n - 2));
}

double MonotoneCubic::value(double x) const {
  const Piece piece = piece_at(x);
  const double u = x - piece.base;
  return piece.c[0] + u * (piece.c[1] + u * (piece.c[2] + u * piece.c[3]));
}

double MonotoneCubic::slope(double x) const {
  const Piece piece = piece_at(x);
  const double u = x - piece.base;
  return piece.c[1] + u * (2.0 * piece.c[2] + u * 3.0 * piece.c[3]);
}

double MonotoneCubic::integral(double x) const {
  const Piece piece = piece_at(x);
  return piece.integral_at_base + piece_integral(piece, x - piece.base);
}

}  // namespace nnm
