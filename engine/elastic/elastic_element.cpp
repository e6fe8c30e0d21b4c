// Elastic elements: torque, energy, their exact local polynomials, stiffness, inverse and deflection bound.
#include <cmath>
#include <limits>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/elastic/elastic.hpp"
#include "engine/elastic/polynomial.hpp"

namespace nnm {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
// clang 14 (the fuzz preset) has no deduction of aggregate templates from their initialisers.
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

double fsj_phi_max(const FsjElement& fsj) { return std::sqrt(2.0 * (fsj.x_max - fsj.x0) / fsj.a); }

// phi with psi(phi) = tau for the FSJ: the one real root of phi^3 + p phi = t (p = 2 x0 / a >= 0, t = 2 tau / (R a^2)).
// Cardano's u - v, written as t / (u^2 + u v + v^2) so that nothing cancels for small t.
double fsj_deflection(const FsjElement& fsj, double tau) {
  if (tau == 0.0) return 0.0;
  const double p = 2.0 * fsj.x0 / fsj.a;
  const double t = 2.0 * std::abs(tau) / (fsj.R * fsj.a * fsj.a);
  const double u = std::cbrt(0.5 * t + std::sqrt(0.25 * t * t + p * p * p / 27.0));
  const double v = p / (3.0 * u);
  return std::copysign(t / (u * u + p / 3.0 + v * v), tau);
}

// The root of psi(phi) = tau in [lo, hi] for increasing psi with psi(lo) <= tau <= psi(hi): Newton steps, bisection
// whenever a step would leave the shrinking bracket.
double bracketed_deflection(const ElasticElement& element, double tau, double lo, double hi) {
  const double tau_lo = internal::torque(element, lo), tau_hi = internal::torque(element, hi);
  double phi = lo + (hi - lo) * (tau - tau_lo) / (tau_hi - tau_lo);
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double residual = internal::torque(element, phi) - tau;
    if (residual == 0.0) return phi;
    if (residual < 0.0) lo = phi; else hi = phi;
    const double slope = elastic_stiffness(element, phi);
    double next = slope > 0.0 ? phi - residual / slope : lo;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - phi) <= 2.0 * kEpsilon * std::abs(next) || hi - lo <= 2.0 * kEpsilon * std::abs(next))
      return next;
    phi = next;
  }
  return phi;
}

void require_within(double tau, double tau_lo, double tau_hi, const ElasticElement& element) {
  if (tau < tau_lo || tau > tau_hi)
    throw InputError("tau_Nm", "torque " + number_text(tau) + " N m is beyond what the " + elastic_type_name(element) +
                                   " element gives within its deflection bound [" + number_text(tau_lo) + ", " +
                                   number_text(tau_hi) + "] N m");
}

std::vector<double> table_torque_taylor(const TableElement& table, double phi0) {
  std::vector<double> sum(4, 0.0);
  for (const auto& term : table.blend) {
    const MonotoneCubic::Piece piece = term.curve.piece_at(phi0);
    const std::vector<double> local = polynomial_shift({piece.c.begin(), piece.c.end()}, phi0 - piece.base);
    for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += term.weight * local[j];
  }
  return sum;
}

}  // namespace

namespace internal {

double torque(const ElasticElement& element, double phi) {
  return std::visit(
      Overloaded{
          [&](const LinearElement& linear) { return linear.k * phi; },
          [&](const FsjElement& fsj) { return fsj.R * (fsj.x0 + 0.5 * fsj.a * phi * phi) * (fsj.a * phi); },
          [&](const TableElement& table) {
            double sum = 0.0;
            for (const auto& term : table.blend) sum += term.weight * term.curve.value(phi);
            return sum;
          },
          [&](const PolynomialElement& polynomial) { return polynomial_value(polynomial.torque_coefficients, phi); },
          [&](const NoSpringElement&) { return 0.0; }},
      element);
}

double energy(const ElasticElement& element, double phi) {
  return std::visit(
      Overloaded{
          [&](const LinearElement& linear) { return 0.5 * linear.k * phi * phi; },
          [&](const FsjElement& fsj) {
            // 1/2 R ((x0 + c)^2 - x0^2) = R c (x0 + c / 2), without the cancellation.
            const double lift = 0.5 * fsj.a * phi * phi;
            return fsj.R * lift * (fsj.x0 + 0.5 * lift);
          },
          [&](const TableElement& table) {
            double sum = 0.0;
            for (const auto& term : table.blend) sum += term.weight * term.curve.integral(phi);
            return sum;
          },
          [&](const PolynomialElement& polynomial) { return polynomial_value(polynomial.energy_coefficients, phi); },
          [&](const NoSpringElement&) { return 0.0; }},
      element);
}

std::vector<double> torque_taylor(const ElasticElement& element, double phi0) {
  return std::visit(
      Overloaded{
          [&](const LinearElement& linear) { return std::vector<double>{linear.k * phi0, linear.k}; },
          [&](const FsjElement& fsj) {
            const double cubic = 0.5 * fsj.R * fsj.a * fsj.a;
            return std::vector<double>{torque(element, phi0), elastic_stiffness(element, phi0), 3.0 * cubic * phi0,
                                       cubic};
          },
          [&](const TableElement& table) { return table_torque_taylor(table, phi0); },
          [&](const PolynomialElement& polynomial) { return polynomial_shift(polynomial.torque_coefficients, phi0); },
          [&](const NoSpringElement&) { return std::vector<double>{0.0}; }},
      element);
}

std::vector<double> energy_taylor(const ElasticElement& element, double phi0) {
  // U(phi0 + u) = U(phi0) + integral of psi's local polynomial from 0 to u.
  std::vector<double> coefficients = polynomial_antiderivative(torque_taylor(element, phi0));
  coefficients[0] = energy(element, phi0);
  return coefficients;
}

}  // namespace internal

double elastic_stiffness(const ElasticElement& element, double phi) {
  return std::visit(
      Overloaded{
          [&](const LinearElement& linear) { return linear.k; },
          [&](const FsjElement& fsj) { return fsj.R * fsj.a * (fsj.x0 + 1.5 * fsj.a * phi * phi); },
          [&](const TableElement& table) {
            double sum = 0.0;
            for (const auto& term : table.blend) sum += term.weight * term.curve.slope(phi);
            return sum;
          },
          [&](const PolynomialElement& polynomial) {
            return polynomial_value(polynomial.stiffness_coefficients, phi);
          },
          [&](const NoSpringElement&) { return 0.0; }},
      element);
}

DeflectionBound elastic_deflection_bound(const ElasticElement& element) {
  return std::visit(
      Overloaded{
          [&](const LinearElement&) { return DeflectionBound{-kInfinity, kInfinity}; },
          [&](const FsjElement& fsj) { return DeflectionBound{-fsj_phi_max(fsj), fsj_phi_max(fsj)}; },
          [&](const TableElement& table) { return DeflectionBound{table.phi_lower_rad, table.phi_upper_rad}; },
          [&](const PolynomialElement& polynomial) {
            return DeflectionBound{polynomial.phi_min_rad, polynomial.phi_max_rad};
          },
          [&](const NoSpringElement&) { return DeflectionBound{-kInfinity, kInfinity}; }},
      element);
}

double elastic_deflection_for_torque(const ElasticElement& element, double tau) {
  if (!std::isfinite(tau)) throw InputError("tau_Nm", "torque must be a finite number");
  return std::visit(
      Overloaded{
          [&](const LinearElement& linear) { return tau / linear.k; },
          [&](const FsjElement& fsj) {
            const double tau_max = internal::torque(element, fsj_phi_max(fsj));
            require_within(tau, -tau_max, tau_max, element);
            return fsj_deflection(fsj, tau);
          },
          [&](const auto& bounded) -> double {
            using Element = std::decay_t<decltype(bounded)>;
            if constexpr (std::is_same_v<Element, NoSpringElement>) {
              require_within(tau, 0.0, 0.0, element);
              return 0.0;
            } else {
              const DeflectionBound bound = elastic_deflection_bound(element);
              require_within(tau, internal::torque(element, bound.lower_rad),
                             internal::torque(element, bound.upper_rad), element);
              return bracketed_deflection(element, tau, bound.lower_rad, bound.upper_rad);
            }
          }},
      element);
}

}  // namespace nnm
