#pragma once
// Elastic joint elements (physics.md 1.1): the model file's parameters (ElasticSpec), the element at one stiffness
// preset sigma (ElasticElement), and its torque psi, energy U, stiffness psi', inverse psi^-1 and deflection bound.
#include <cstddef>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "engine/elastic/monotone_cubic.hpp"

namespace nnm {

// ---- Parameters as the model file gives them; member names are its keys, so errors can name the JSON path.

// psi = k phi.
struct LinearSpring {
  double k = 0.0;                    // stiffness [N m/rad]; no default (0 is rejected)
};

// Floating Spring Joint cam-spring model (physics.md 1.1). Defaults: the David-like arm (david_arm.md).
struct FloatingSpringJoint {
  double R = 2.52e6;                 // spring rate [N/m]
  double a = 0.05;                   // cam lift c(phi) = a phi^2 / 2 [m/rad^2]
  double x00 = 0.317e-3;             // spring preload at sigma = 0 [m]
  double x0_max = 1.624e-3;          // spring preload at sigma = sigma_max [m]
  double x_max = 2.031e-3;           // spring compression at saturation [m]
  double sigma_max_deg = 10.0;       // stiffness adjuster range 0 .. sigma_max [deg]
};

// One sample of a measured torque curve.
struct TablePoint {
  double phi_rad = 0.0;
  double tau_Nm = 0.0;
};

// The torque curve at one stiffness preset: phi and tau strictly increasing, phi spanning 0.
struct TableRow {
  double sigma_deg = 0.0;
  std::vector<TablePoint> points;
};

// Monotone cubic (Fritsch-Carlson) through each row; linear blend between rows. Rows by strictly increasing sigma.
struct TableSpring {
  std::vector<TableRow> rows;
};

// psi = sum_k coefficients[k] phi^k [N m / rad^k], strictly increasing on [phi_min, phi_max] (which holds 0).
struct PolynomialSpring {
  std::vector<double> coefficients;
  double phi_min = 0.0;              // JSON "range"[0] [rad]
  double phi_max = 0.0;              // JSON "range"[1] [rad]
};

// psi = 0: a pure gravity joint (e.g. a pendulum).
struct NoSpring {};

using ElasticSpec = std::variant<LinearSpring, FloatingSpringJoint, TableSpring, PolynomialSpring, NoSpring>;

// Throws InputError on a non-finite or non-physical parameter; field = prefix + "." + key, e.g. "elastic.default.R",
// "elastic.default.rows[1].points[3]" (no leading dot when prefix is empty).
void validate_elastic_spec(const ElasticSpec& spec, const std::string& prefix);

// The stiffness presets a spec accepts. lower_rad == upper_rad means sigma has no effect (linear, polynomial, none,
// a one-row table): make_elastic_element then ignores sigma, so callers pass whatever the model file or user gave
// (a researcher expects sigma to be ignored for a linear spring, not rejected) and a UI may grey the control out.
struct SigmaRange {
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  bool has_effect() const { return upper_rad > lower_rad; }
};

// FSJ: [0, sigma_max]; table: [first row, last row]; others: [0, 0].
SigmaRange sigma_range(const ElasticSpec& spec);

// ---- The element at one sigma (sigma never changes during a motion).

struct LinearElement {
  double k = 0.0;                    // [N m/rad]
};

// psi = R a x0 phi + R a^2 phi^3 / 2, U = 1/2 R ((x0 + a phi^2 / 2)^2 - x0^2).
struct FsjElement {
  double R = 0.0;                    // [N/m]
  double a = 0.0;                    // [m/rad^2]
  double x0 = 0.0;                   // preload at this sigma [m]
  double x_max = 0.0;                // compression at saturation [m]
};

// psi = sum of weight * curve (one curve at a row's sigma, two blended between rows).
struct TableElement {
  struct WeightedCurve {
    double weight = 1.0;
    MonotoneCubic curve;
  };
  std::vector<WeightedCurve> blend;
  double phi_lower_rad = 0.0;        // the curves' common node range: the deflection bound
  double phi_upper_rad = 0.0;
};

struct PolynomialElement {
  std::vector<double> torque_coefficients;      // psi
  std::vector<double> stiffness_coefficients;   // psi'
  std::vector<double> energy_coefficients;      // U, vanishing at 0
  double phi_min_rad = 0.0;
  double phi_max_rad = 0.0;
};

struct NoSpringElement {};

using ElasticElement = std::variant<LinearElement, FsjElement, TableElement, PolynomialElement, NoSpringElement>;

// Validates the spec (InputError fields prefixed with its type name, e.g. "fsj.R") and builds the element at sigma.
// Throws InputError("sigma_rad") when sigma lies outside a range that has an effect (1e-12 rad of rounding allowed).
ElasticElement make_elastic_element(const ElasticSpec& spec, double sigma_rad);

// "linear", "fsj", "table", "polynomial", "none": the model file's type names.
const char* elastic_type_name(const ElasticSpec& spec);
const char* elastic_type_name(const ElasticElement& element);

// Link deflection range the element is valid in (physics.md 1.1; infinite for linear and none).
struct DeflectionBound {
  double lower_rad = 0.0;
  double upper_rad = 0.0;
};
DeflectionBound elastic_deflection_bound(const ElasticElement& element);

// psi'(phi) [N m/rad].
double elastic_stiffness(const ElasticElement& element, double phi_rad);

// psi^-1(tau) [rad]: closed form for linear and FSJ, safeguarded Newton for table and polynomial. Throws
// InputError("tau_Nm") when tau is not finite or beyond the torque the element gives within its deflection bound
// (none: any tau but 0, for which it returns 0).
double elastic_deflection_for_torque(const ElasticElement& element, double tau_Nm);

// Beyond the deflection bound the FSJ and polynomial formulas continue as they are and a table continues linearly with
// its end slopes (C1), so an integrator stepping a little past the bound sees a smooth spring; callers check the bound.

namespace internal {
double torque(const ElasticElement& element, double phi_rad);
double energy(const ElasticElement& element, double phi_rad);
// Every element is piecewise polynomial: coefficients c_j of psi(phi0 + u) (or U) = sum_j c_j u^j about phi0, exact.
std::vector<double> torque_taylor(const ElasticElement& element, double phi0_rad);
std::vector<double> energy_taylor(const ElasticElement& element, double phi0_rad);

// The double value of a double or (nested) Eigen::AutoDiffScalar.
template <class S>
double scalar_value(const S& x) {
  if constexpr (std::is_arithmetic_v<S>) return static_cast<double>(x);
  else return scalar_value(x.value());
}

// sum_j c_j (x - x0)^j in S: u = x - x0 has value 0 and carries all of x's derivatives.
template <class S>
S taylor_value(const std::vector<double>& c, const S& x, double x0) {
  const S u = x - x0;
  S sum = u * 0.0 + c.back();
  for (std::size_t j = c.size() - 1; j-- > 0;) sum = sum * u + c[j];
  return sum;
}
}  // namespace internal

// psi(phi) [N m]; S = double or (nested) Eigen::AutoDiffScalar, whose derivatives are those of the exact local piece.
// Pass a concrete scalar: an AD expression such as theta - q must be evaluated into an AutoDiffScalar first.
template <class S>
S elastic_torque(const ElasticElement& element, const S& phi_rad) {
  if constexpr (std::is_same_v<S, double>) {
    return internal::torque(element, phi_rad);
  } else {
    const double phi0 = internal::scalar_value(phi_rad);
    return internal::taylor_value(internal::torque_taylor(element, phi0), phi_rad, phi0);
  }
}

// U(phi) [J], U(0) = 0, dU/dphi = psi.
template <class S>
S elastic_energy(const ElasticElement& element, const S& phi_rad) {
  if constexpr (std::is_same_v<S, double>) {
    return internal::energy(element, phi_rad);
  } else {
    const double phi0 = internal::scalar_value(phi_rad);
    return internal::taylor_value(internal::energy_taylor(element, phi0), phi_rad, phi0);
  }
}

}  // namespace nnm
