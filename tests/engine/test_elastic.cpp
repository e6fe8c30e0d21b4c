// Elastic elements (physics.md 1.1): the David-like FSJ figures of david_arm.md, psi = dU/dphi and psi' against AD and
// five-point central differences, psi^-1 round trips, the Fritsch-Carlson table, polynomials, model-file errors.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "engine/common/errors.hpp"
#include "engine/elastic/elastic.hpp"
#include "engine/model/elastic_json.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kEps;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD, Eigen::Dynamic, 1>>;

// x as an independent variable of second-order (nested) forward AD.
AD2 second_order_variable(double x) {
  AD2 v;
  v.value() = AD(x, 1, 0);
  v.derivatives().resize(1);
  v.derivatives()(0) = AD(1.0, 1, 0);
  v.derivatives()(0).derivatives()(0) = 0.0;   // the seed's own derivative
  return v;
}
double first_derivative(const AD2& f) { return f.derivatives()(0).value(); }
double second_derivative(const AD2& f) { return f.derivatives()(0).derivatives()(0); }

// The David-like arm's FSJ as its model file states it (david_arm.md).
const char* kDavidFsjJson =
    R"({"type": "fsj", "R": 2.52e6, "a": 0.05, "x00": 0.317e-3, "x0_max": 1.624e-3, "x_max": 2.031e-3,
        "sigma_max_deg": 10})";

ElasticSpec david_fsj() { return parse_elastic_spec(nlohmann::json::parse(kDavidFsjJson), "elastic.default"); }

// A table row sampling the FSJ torque on n uniform nodes over its deflection bound at sigma (n odd: 0 is a node).
TableRow fsj_row(double sigma_deg, int n) {
  const ElasticElement fsj = make_elastic_element(david_fsj(), sigma_deg * kRadPerDeg);
  const double phi_max = elastic_deflection_bound(fsj).upper_rad;
  TableRow row{sigma_deg, {}};
  for (int i = 0; i < n; ++i) {
    const double phi = -phi_max + 2.0 * phi_max * i / (n - 1);
    row.points.push_back({phi, elastic_torque(fsj, phi)});
  }
  return row;
}

// Data whose three-point slopes overshoot (a near-flat step, a jump, a near-flat step): Fritsch-Carlson limiting acts.
TableSpring step_table() {
  return TableSpring{{TableRow{0.0, {{-1.0, -20.0}, {-0.5, -19.99}, {0.0, 0.0}, {0.1, 0.02}, {0.6, 30.0}, {1.0, 30.05}}}}};
}

// A cubic torque, so that U is a quartic and five-point differences of both are exact up to rounding.
PolynomialSpring cubic_polynomial() { return PolynomialSpring{{0.0, 50.0, 0.0, 30.0}, -0.5, 0.6}; }

struct Case {
  std::string name;
  ElasticElement element;
  std::vector<double> phi_rad;   // sample points, each with its five-point step below
  std::vector<double> step_rad;
};

// Sample points inside the bound; for a table, the middle of each node interval with a step that keeps the five-point
// stencil inside that cubic piece.
Case make_case(const std::string& name, const ElasticSpec& spec, double sigma_rad) {
  Case c{name, make_elastic_element(spec, sigma_rad), {}, {}};
  if (const auto* table = std::get_if<TableSpring>(&spec)) {
    const std::vector<TablePoint>& points = table->rows.front().points;
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      const double width = points[k + 1].phi_rad - points[k].phi_rad;
      c.phi_rad.push_back(points[k].phi_rad + 0.5 * width);
      c.step_rad.push_back(width / 5.0);
    }
    return c;
  }
  const DeflectionBound bound = elastic_deflection_bound(c.element);
  const double lo = std::max(bound.lower_rad, -0.3), hi = std::min(bound.upper_rad, 0.3);
  for (int i = 0; i <= 20; ++i) {
    c.phi_rad.push_back(lo + (hi - lo) * (0.02 + 0.96 * i / 20.0));
    c.step_rad.push_back(1e-3);
  }
  return c;
}

std::vector<Case> strictly_increasing_cases() {
  return {make_case("linear", LinearSpring{120.0}, 0.0),
          make_case("fsj sigma 0", david_fsj(), 0.0),
          make_case("fsj sigma 5 deg", david_fsj(), 5.0 * kRadPerDeg),
          make_case("fsj sigma 10 deg", david_fsj(), 10.0 * kRadPerDeg),
          make_case("table of fsj", TableSpring{{fsj_row(5.0, 9)}}, 0.0),
          make_case("step table", step_table(), 0.0),
          make_case("polynomial", cubic_polynomial(), 0.0)};
}

TEST(ElasticFsj, ReproducesTheDavidArmFigures) {
  const ElasticSpec spec = david_fsj();
  // Printed to the unit (N m/rad): within half a unit.
  const double stiffness_printed[] = {40.0, 122.0, 205.0};
  // Printed to 0.1 deg: within 0.05 deg.
  const double bound_printed_deg[] = {15.0, 11.8, 7.3};
  for (int i = 0; i < 3; ++i) {
    const ElasticElement fsj = make_elastic_element(spec, 5.0 * i * kRadPerDeg);
    EXPECT_NEAR(elastic_stiffness(fsj, 0.0), stiffness_printed[i], 0.5) << "sigma " << 5 * i << " deg";
    const DeflectionBound bound = elastic_deflection_bound(fsj);
    EXPECT_NEAR(bound.upper_rad / kRadPerDeg, bound_printed_deg[i], 0.05) << "sigma " << 5 * i << " deg";
    EXPECT_EQ(bound.lower_rad, -bound.upper_rad);
  }
  const ElasticElement soft = make_elastic_element(spec, 0.0);
  const double phi_max = elastic_deflection_bound(soft).upper_rad;
  EXPECT_NEAR(elastic_torque(soft, phi_max), 67.0, 0.5);   // "67 N m", printed to the unit
  EXPECT_NEAR(elastic_energy(soft, phi_max), 5.0, 0.5);    // "about 5 J", printed to the unit
}

TEST(ElasticFsj, MatchesTheCamSpringFormulaAndSaturatesAtXmax) {
  const FloatingSpringJoint p;   // defaults = david_arm.md
  for (double sigma_deg : {0.0, 3.0, 7.5, 10.0}) {
    const ElasticElement fsj = make_elastic_element(FloatingSpringJoint{}, sigma_deg * kRadPerDeg);
    const double x0 = p.x00 + (p.x0_max - p.x00) * sigma_deg / p.sigma_max_deg;
    for (double phi : {-0.2, -0.05, 0.01, 0.1, 0.17}) {
      const double dx = x0 + p.a * phi * phi / 2.0, c_prime = p.a * phi;
      // psi = R dx c': the same product in another order, a few ulps.
      EXPECT_NEAR(elastic_torque(fsj, phi), p.R * dx * c_prime, 8 * kEps * std::abs(p.R * dx * c_prime));
      // U = 1/2 R (dx^2 - x0^2) cancels: its rounding is eps (dx^2 + x0^2) relative to dx^2 - x0^2, times a few.
      const double U = 0.5 * p.R * (dx * dx - x0 * x0);
      EXPECT_NEAR(elastic_energy(fsj, phi), U, 8 * kEps * 0.5 * p.R * (dx * dx + x0 * x0));
    }
    // Delta x at the bound is x_max (to rounding).
    const double phi_max = elastic_deflection_bound(fsj).upper_rad;
    EXPECT_NEAR(x0 + p.a * phi_max * phi_max / 2.0, p.x_max, 4 * kEps * p.x_max);
    EXPECT_EQ(elastic_energy(fsj, 0.0), 0.0);
  }
}

TEST(ElasticFsj, SigmaOutsideItsRangeIsAnInputError) {
  const ElasticSpec spec = david_fsj();
  const SigmaRange range = sigma_range(spec);
  EXPECT_EQ(range.lower_rad, 0.0);
  EXPECT_DOUBLE_EQ(range.upper_rad, 10.0 * kRadPerDeg);
  EXPECT_TRUE(range.has_effect());
  // 10 deg converted in another order lands an ulp away and is accepted.
  EXPECT_NO_THROW(make_elastic_element(spec, 10.0 / 180.0 * std::numbers::pi));
  for (double sigma_rad : {-0.01, 10.5 * kRadPerDeg, std::nan("")}) {
    try {
      make_elastic_element(spec, sigma_rad);
      ADD_FAILURE() << "sigma " << sigma_rad << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "sigma_rad");
    }
  }
}

// psi = dU/dphi and psi' = dpsi/dphi through first-order and nested AD against the double path. The AD path evaluates
// the element's local polynomial about phi, the double path the element's own formula: they differ by rounding only,
// a few ulps of the terms' magnitude (1e-13 relative to |psi| + |psi'| h covers degree 3 sums with margin).
TEST(ElasticElement, AutoDiffDerivativesMatchTorqueAndStiffness) {
  for (const Case& c : strictly_increasing_cases()) {
    for (double phi : c.phi_rad) {
      const double psi = elastic_torque(c.element, phi), k = elastic_stiffness(c.element, phi);
      const double scale = std::abs(psi) + std::abs(k) * (std::abs(phi) + 1.0);
      const AD x(phi, 1, 0);
      const AD U = elastic_energy(c.element, x), tau = elastic_torque(c.element, x);
      EXPECT_NEAR(U.value(), elastic_energy(c.element, phi), 1e-13 * std::abs(elastic_energy(c.element, phi)) + 1e-300)
          << c.name << " phi " << phi;
      EXPECT_NEAR(U.derivatives()(0), psi, 1e-13 * scale) << c.name << " phi " << phi;
      EXPECT_NEAR(tau.derivatives()(0), k, 1e-13 * scale) << c.name << " phi " << phi;
      const AD2 x2 = second_order_variable(phi);
      const AD2 U2 = elastic_energy(c.element, x2);
      EXPECT_NEAR(first_derivative(U2), psi, 1e-13 * scale) << c.name << " phi " << phi;
      EXPECT_NEAR(second_derivative(U2), k, 1e-13 * scale) << c.name << " phi " << phi;
    }
  }
  // Second derivative of the FSJ torque against its formula psi'' = 3 R a^2 phi (same rounding argument).
  const FloatingSpringJoint p;
  const ElasticElement fsj = make_elastic_element(p, 5.0 * kRadPerDeg);
  for (double phi : {-0.15, 0.0, 0.08}) {
    const AD2 tau = elastic_torque(fsj, second_order_variable(phi));
    EXPECT_NEAR(second_derivative(tau), 3.0 * p.R * p.a * p.a * phi, 1e-12 * 3.0 * p.R * p.a * p.a);
  }
}

// The chain rule through a fixed-size derivative vector: phi = theta - q.
TEST(ElasticElement, AutoDiffChainRuleThroughTwoVariables) {
  using AD2v = Eigen::AutoDiffScalar<Eigen::Vector2d>;
  const ElasticElement fsj = make_elastic_element(david_fsj(), 5.0 * kRadPerDeg);
  const AD2v theta(0.3, 2, 0), q(0.21, 2, 1);
  const AD2v tau = elastic_torque(fsj, AD2v(theta - q));
  const double k = elastic_stiffness(fsj, 0.3 - 0.21);
  EXPECT_NEAR(tau.derivatives()(0), k, 1e-13 * k);    // rounding of the AD path, as above
  EXPECT_NEAR(tau.derivatives()(1), -k, 1e-13 * k);
}

// Independent of the AD path: the five-point central difference (8 (f(x+h) - f(x-h)) - (f(x+2h) - f(x-2h))) / (12 h)
// is exact for polynomials of degree <= 4, and every case here is piecewise cubic in psi (quartic in U) with the
// stencil inside one piece, so only rounding remains: 18 evaluations' errors of a few ulps of max|f| over 12 h, plus
// the rounding of x +- h, |f'| eps |x| / h each; bound = 32 eps (max|f| + |f'| (|x| + 2h)) / h.
TEST(ElasticElement, FivePointDifferencesMatchTorqueAndStiffness) {
  const auto five_point = [](const auto& f, double x, double h) {
    return (8.0 * (f(x + h) - f(x - h)) - (f(x + 2 * h) - f(x - 2 * h))) / (12.0 * h);
  };
  const auto bound = [](const auto& f, double slope, double x, double h) {
    double f_max = 0.0;
    for (int j = -2; j <= 2; ++j) f_max = std::max(f_max, std::abs(f(x + j * h)));
    return 32.0 * kEps * (f_max + std::abs(slope) * (std::abs(x) + 2.0 * h)) / h;
  };
  for (const Case& c : strictly_increasing_cases()) {
    const auto U = [&](double x) { return elastic_energy(c.element, x); };
    const auto psi = [&](double x) { return elastic_torque(c.element, x); };
    for (std::size_t i = 0; i < c.phi_rad.size(); ++i) {
      const double x = c.phi_rad[i], h = c.step_rad[i];
      const double tau = psi(x), k = elastic_stiffness(c.element, x);
      EXPECT_NEAR(five_point(U, x, h), tau, bound(U, tau, x, h)) << c.name << " phi " << x;
      EXPECT_NEAR(five_point(psi, x, h), k, bound(psi, k, x, h)) << c.name << " phi " << x;
    }
  }
}

// psi^-1(psi(phi)) = phi: evaluating psi rounds by a few ulps of its terms' magnitude (at most max|psi| over the
// sampled range), which moves phi by that over psi'; bound 16 eps (|phi| + max|psi| / psi'(phi)), ends included.
TEST(ElasticElement, InverseRoundTripsOverTheBound) {
  for (const Case& c : strictly_increasing_cases()) {
    const DeflectionBound bound = elastic_deflection_bound(c.element);
    const double lo = std::max(bound.lower_rad, -0.3), hi = std::min(bound.upper_rad, 0.3);
    const double tau_scale = std::max(std::abs(elastic_torque(c.element, lo)), std::abs(elastic_torque(c.element, hi)));
    for (int i = 0; i <= 200; ++i) {
      const double phi = lo + (hi - lo) * i / 200.0;
      const double tau = elastic_torque(c.element, phi);
      const double tolerance = 16 * kEps * (std::abs(phi) + tau_scale / elastic_stiffness(c.element, phi));
      EXPECT_NEAR(elastic_deflection_for_torque(c.element, tau), phi, tolerance) << c.name << " phi " << phi;
    }
  }
}

TEST(ElasticElement, InverseRefusesTorqueBeyondTheBound) {
  const auto expect_refused = [](const ElasticElement& element, double tau) {
    try {
      elastic_deflection_for_torque(element, tau);
      ADD_FAILURE() << elastic_type_name(element) << " inverted tau = " << tau;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "tau_Nm");
    }
  };
  const ElasticElement fsj = make_elastic_element(david_fsj(), 0.0);
  const double tau_max = elastic_torque(fsj, elastic_deflection_bound(fsj).upper_rad);
  expect_refused(fsj, tau_max * (1 + 1e-9));
  expect_refused(fsj, -tau_max * (1 + 1e-9));
  expect_refused(fsj, std::nan(""));
  const ElasticElement table = make_elastic_element(step_table(), 0.0);
  expect_refused(table, 30.06);
  expect_refused(table, -20.01);
  const ElasticElement polynomial = make_elastic_element(cubic_polynomial(), 0.0);
  expect_refused(polynomial, elastic_torque(polynomial, 0.61));
  const ElasticElement none = make_elastic_element(NoSpring{}, 0.0);
  expect_refused(none, 1e-3);
  EXPECT_EQ(elastic_deflection_for_torque(none, 0.0), 0.0);
  // A linear spring has no bound.
  EXPECT_EQ(elastic_deflection_for_torque(make_elastic_element(LinearSpring{100.0}, 0.0), 1e6), 1e4);
}

TEST(ElasticLinearAndNone, FormulasAndSigmaIgnored) {
  for (const ElasticSpec& spec : {ElasticSpec{LinearSpring{80.0}}, ElasticSpec{NoSpring{}},
                                  ElasticSpec{cubic_polynomial()}}) {
    const SigmaRange range = sigma_range(spec);
    EXPECT_FALSE(range.has_effect()) << elastic_type_name(spec);
    EXPECT_EQ(range.lower_rad, 0.0);
    EXPECT_EQ(range.upper_rad, 0.0);
    // sigma has no effect: any value is accepted and gives the same element.
    EXPECT_EQ(elastic_torque(make_elastic_element(spec, 1.0), 0.2), elastic_torque(make_elastic_element(spec, 0.0), 0.2));
  }
  const ElasticElement linear = make_elastic_element(LinearSpring{80.0}, 0.3);
  EXPECT_EQ(elastic_torque(linear, 0.25), 20.0);
  EXPECT_EQ(elastic_energy(linear, 0.25), 2.5);
  EXPECT_EQ(elastic_stiffness(linear, -3.0), 80.0);
  EXPECT_EQ(elastic_deflection_bound(linear).upper_rad, std::numeric_limits<double>::infinity());
  EXPECT_STREQ(elastic_type_name(linear), "linear");
  const ElasticElement none = make_elastic_element(NoSpring{}, 0.0);
  EXPECT_EQ(elastic_torque(none, 0.7), 0.0);
  EXPECT_EQ(elastic_energy(none, 0.7), 0.0);
  EXPECT_EQ(elastic_stiffness(none, 0.7), 0.0);
  const AD2 tau = elastic_torque(none, second_order_variable(0.7));
  EXPECT_EQ(first_derivative(tau), 0.0);
  EXPECT_EQ(elastic_deflection_bound(none).lower_rad, -std::numeric_limits<double>::infinity());
  EXPECT_STREQ(elastic_type_name(none), "none");
}

TEST(ElasticTable, InterpolatesItsNodesExactly) {
  for (const TableSpring& table : {step_table(), TableSpring{{fsj_row(0.0, 11)}}}) {
    const ElasticElement element = make_elastic_element(table, 0.0);
    for (const TablePoint& point : table.rows.front().points)
      EXPECT_EQ(elastic_torque(element, point.phi_rad), point.tau_Nm) << "phi " << point.phi_rad;
    EXPECT_EQ(elastic_energy(element, 0.0), 0.0);
    const DeflectionBound bound = elastic_deflection_bound(element);
    EXPECT_EQ(bound.lower_rad, table.rows.front().points.front().phi_rad);
    EXPECT_EQ(bound.upper_rad, table.rows.front().points.back().phi_rad);
  }
}

// On data where the unlimited three-point slopes overshoot, the interpolant stays monotone and between the values
// of each interval's nodes (exact comparisons: monotone pieces cannot leave their end values).
TEST(ElasticTable, IsMonotoneOnSteppedData) {
  const TableSpring table = step_table();
  const ElasticElement element = make_elastic_element(table, 0.0);
  const std::vector<TablePoint>& points = table.rows.front().points;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    double previous = elastic_torque(element, points[k].phi_rad);
    for (int i = 1; i <= 1000; ++i) {
      const double phi = points[k].phi_rad + (points[k + 1].phi_rad - points[k].phi_rad) * i / 1000.0;
      const double tau = elastic_torque(element, phi);
      EXPECT_GT(tau, previous) << "interval " << k << " phi " << phi;
      EXPECT_LE(tau, points[k + 1].tau_Nm) << "interval " << k << " phi " << phi;
      EXPECT_GE(elastic_stiffness(element, phi), 0.0) << "interval " << k << " phi " << phi;
      previous = tau;
    }
  }
}

// U is the exact integral of the interpolant: two-point Gauss-Legendre is exact for cubics, applied piece by piece
// (nodes, 0 and phi split the pieces); rounding of a few ulps of the integral of |psi| per piece, 1e-13 of it in all.
TEST(ElasticTable, EnergyIsTheExactIntegralOfTheTorque) {
  for (const TableSpring& table : {step_table(), TableSpring{{fsj_row(5.0, 7)}}}) {
    const ElasticElement element = make_elastic_element(table, 0.0);
    const std::vector<TablePoint>& points = table.rows.front().points;
    const double lo = points.front().phi_rad, hi = points.back().phi_rad;
    for (int i = 0; i <= 60; ++i) {
      // Also 10 % beyond each end, where the torque continues linearly.
      const double phi = lo - 0.1 * (hi - lo) + 1.2 * (hi - lo) * i / 60.0;
      std::vector<double> cuts{0.0, phi};
      for (const TablePoint& point : points)
        if ((point.phi_rad - 0.0) * (point.phi_rad - phi) < 0.0) cuts.push_back(point.phi_rad);
      std::sort(cuts.begin(), cuts.end());
      double integral = 0.0, magnitude = 0.0;
      for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double mid = 0.5 * (cuts[k] + cuts[k + 1]), half = 0.5 * (cuts[k + 1] - cuts[k]);
        const double gauss = half / std::sqrt(3.0);
        const double piece = half * (elastic_torque(element, mid - gauss) + elastic_torque(element, mid + gauss));
        integral += piece;
        magnitude += std::abs(piece);
      }
      if (phi < 0.0) integral = -integral;
      EXPECT_NEAR(elastic_energy(element, phi), integral, 1e-13 * magnitude + 1e-300) << "phi " << phi;
    }
  }
}

// Fine tables of the FSJ torque (a cubic, f''' = 3 R a^2) on uniform nodes: with three-point slopes the interior
// slope error is h^2 f''' / 6, the end ones -h^2 f''' / 3, so the interpolation error is exactly
// h (e0 t (1-t)^2 - e1 t^2 (1-t)) per interval, largest in the end intervals: 0.3849 h^3 f''' / 6 (at t = 1 - 1/sqrt 3).
// The measured maximum must equal that bound to the sampling's resolution: third-order convergence, no limiting.
TEST(ElasticTable, ConvergesOnFineTablesOfTheFsjTorque) {
  const FloatingSpringJoint p;
  const ElasticElement fsj = make_elastic_element(p, 0.0);
  const double third_derivative = 3.0 * p.R * p.a * p.a;
  const double peak = (1.0 - 1.0 / std::sqrt(3.0)) * (1.0 / std::sqrt(3.0)) * (1.0 + 1.0 / std::sqrt(3.0));
  for (int n : {11, 21, 41, 81}) {
    const TableRow row = fsj_row(0.0, n);
    const ElasticElement table = make_elastic_element(TableSpring{{row}}, 0.0);
    const double h = row.points[1].phi_rad - row.points[0].phi_rad;
    double max_error = 0.0;
    for (std::size_t k = 0; k + 1 < row.points.size(); ++k)
      for (int i = 0; i <= 400; ++i) {
        const double phi = row.points[k].phi_rad + h * i / 400.0;
        max_error = std::max(max_error, std::abs(elastic_torque(table, phi) - elastic_torque(fsj, phi)));
      }
    const double bound = peak * h * h * h * third_derivative / 6.0;
    // Sampling t in steps of 1/400 finds the peak to 1e-5 relative; rounding adds ~1e-14 N m.
    EXPECT_LE(max_error, bound * (1.0 + 1e-9) + 1e-12) << n << " nodes";
    EXPECT_GE(max_error, bound * (1.0 - 1e-4)) << n << " nodes";
  }
}

// Between rows the torque is the linear blend of the rows' interpolants. The FSJ torque is linear in sigma, so the
// blend of its 0 and 10 deg tables approximates the 5 deg FSJ within the mean of the rows' interpolation bounds.
TEST(ElasticTable, BlendsLinearlyBetweenSigmaRows) {
  const TableRow row0 = fsj_row(0.0, 21), row10 = fsj_row(10.0, 21);
  const TableSpring table{{row0, row10}};
  const SigmaRange range = sigma_range(table);
  EXPECT_EQ(range.lower_rad, 0.0);
  EXPECT_DOUBLE_EQ(range.upper_rad, 10.0 * kRadPerDeg);
  const ElasticElement blend = make_elastic_element(table, 5.0 * kRadPerDeg);
  const ElasticElement at0 = make_elastic_element(TableSpring{{row0}}, 0.0);
  const ElasticElement at10 = make_elastic_element(TableSpring{{row10}}, 0.0);
  const ElasticElement fsj5 = make_elastic_element(david_fsj(), 5.0 * kRadPerDeg);
  // The bound is the rows' common range: the stiffer row's.
  EXPECT_EQ(elastic_deflection_bound(blend).upper_rad, row10.points.back().phi_rad);
  const FloatingSpringJoint p;
  const double h0 = row0.points[1].phi_rad - row0.points[0].phi_rad, h10 = row10.points[1].phi_rad - row10.points[0].phi_rad;
  const double interpolation_bound = 0.385 * 3.0 * p.R * p.a * p.a / 6.0 * 0.5 * (h0 * h0 * h0 + h10 * h10 * h10);
  for (int i = -20; i <= 20; ++i) {
    const double phi = row10.points.back().phi_rad * i / 20.0;
    const double expected = 0.5 * elastic_torque(at0, phi) + 0.5 * elastic_torque(at10, phi);
    EXPECT_NEAR(elastic_torque(blend, phi), expected, 4 * kEps * std::abs(expected) + 1e-300) << "phi " << phi;
    EXPECT_NEAR(elastic_energy(blend, phi), 0.5 * elastic_energy(at0, phi) + 0.5 * elastic_energy(at10, phi),
                4 * kEps * elastic_energy(at0, phi) + 1e-300);
    EXPECT_NEAR(elastic_torque(blend, phi), elastic_torque(fsj5, phi), interpolation_bound + 1e-12) << "phi " << phi;
  }
  // On a row, the element is that row alone (its full range).
  const ElasticElement on_row = make_elastic_element(table, 0.0);
  EXPECT_EQ(elastic_deflection_bound(on_row).upper_rad, row0.points.back().phi_rad);
  try {
    make_elastic_element(table, 11.0 * kRadPerDeg);
    ADD_FAILURE() << "sigma beyond the last row accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "sigma_rad");
  }
  // A single row: sigma has no effect.
  EXPECT_FALSE(sigma_range(TableSpring{{row0}}).has_effect());
  EXPECT_NO_THROW(make_elastic_element(TableSpring{{row0}}, 0.4));
}

// psi = 50 phi + 30 phi^3 + 2 phi^5: U = 25 phi^2 + 7.5 phi^4 + phi^6 / 3, psi' = 50 + 90 phi^2 + 10 phi^4.
// Horner versus the closed forms: each rounds to a few ulps of sum |term| at |phi| <= 1.2; 8 eps of that bounds both.
TEST(ElasticPolynomial, TorqueEnergyStiffnessAndInverse) {
  const ElasticElement poly = make_elastic_element(PolynomialSpring{{0.0, 50.0, 0.0, 30.0, 0.0, 2.0}, -1.0, 1.2}, 0.0);
  const double r = 1.2, r2 = r * r;
  const double torque_scale = 50 * r + 30 * r * r2 + 2 * r * r2 * r2;
  const double energy_scale = 25 * r2 + 7.5 * r2 * r2 + r2 * r2 * r2 / 3;
  const double stiffness_scale = 50 + 90 * r2 + 10 * r2 * r2;
  for (int i = 0; i <= 22; ++i) {
    const double x = std::min(-1.0 + 0.1 * i, r), x2 = x * x;
    EXPECT_NEAR(elastic_torque(poly, x), 50 * x + 30 * x * x2 + 2 * x * x2 * x2, 8 * kEps * torque_scale);
    EXPECT_NEAR(elastic_energy(poly, x), 25 * x2 + 7.5 * x2 * x2 + x2 * x2 * x2 / 3, 8 * kEps * energy_scale);
    EXPECT_NEAR(elastic_stiffness(poly, x), 50 + 90 * x2 + 10 * x2 * x2, 8 * kEps * stiffness_scale);
    // Through nested AD (the shifted polynomial): same rounding argument, its coefficients grow by (1 + |x|)^k.
    const AD2 U = elastic_energy(poly, second_order_variable(x));
    EXPECT_NEAR(second_derivative(U), 50 + 90 * x2 + 10 * x2 * x2, 1e-13 * stiffness_scale);
    // Round trip (as in InverseRoundTripsOverTheBound): 16 eps (|phi| + max|psi| / psi'), psi' >= 50.
    const double tau = elastic_torque(poly, x);
    EXPECT_NEAR(elastic_deflection_for_torque(poly, tau), x, 16 * kEps * (std::abs(x) + torque_scale / 50.0));
  }
  const DeflectionBound bound = elastic_deflection_bound(poly);
  EXPECT_EQ(bound.lower_rad, -1.0);
  EXPECT_EQ(bound.upper_rad, 1.2);
}

// Strictly increasing on the range is required; psi' may touch 0 at isolated points.
TEST(ElasticPolynomial, MonotonicityIsChecked) {
  const auto accepted = [](std::vector<double> coefficients, double lo, double hi) {
    try {
      validate_elastic_spec(PolynomialSpring{std::move(coefficients), lo, hi}, "elastic.p");
      return true;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "elastic.p.coefficients");
      return false;
    }
  };
  EXPECT_TRUE(accepted({0.0, 1.0, 0.0, -1.0}, -0.5, 0.5));     // phi - phi^3: psi' = 1 - 3 phi^2 >= 0.25
  EXPECT_FALSE(accepted({0.0, 1.0, 0.0, -1.0}, -1.0, 1.0));    // psi' = -2 at the ends
  EXPECT_FALSE(accepted({0.0, 1.0, 0.0, -1.0}, -0.2, 0.6));    // psi' < 0 from 0.577 on
  EXPECT_TRUE(accepted({0.0, 0.0, 0.0, 1.0}, -1.0, 1.0));      // phi^3: psi'(0) = 0, still strictly increasing
  // (phi - 0.3)^3 expanded: psi' = 3 (phi - 0.3)^2 touches 0 inside; with - 1e-6 phi it dips to -1e-6 there.
  EXPECT_TRUE(accepted({-0.027, 0.27, -0.9, 1.0}, -1.0, 1.0));
  EXPECT_FALSE(accepted({-0.027, 0.27 - 1e-6, -0.9, 1.0}, -1.0, 1.0));
  // phi^5 - 10 phi^3 + 30 phi: psi' = 5 phi^4 - 30 phi^2 + 30 has minima -15 at +-sqrt 3, found between its roots.
  EXPECT_TRUE(accepted({0.0, 30.0, 0.0, -10.0, 0.0, 1.0}, -1.0, 1.0));
  EXPECT_FALSE(accepted({0.0, 30.0, 0.0, -10.0, 0.0, 1.0}, -0.5, 1.9));
  EXPECT_FALSE(accepted({5.0}, -1.0, 1.0));                    // constant
  EXPECT_FALSE(accepted({0.0, -2.0}, -1.0, 1.0));              // decreasing
}

// Model-file JSON: every defect names its field.
TEST(ElasticJson, ParsesEachType) {
  const FloatingSpringJoint parsed = std::get<FloatingSpringJoint>(david_fsj());
  const FloatingSpringJoint defaults;
  EXPECT_EQ(parsed.R, defaults.R);
  EXPECT_EQ(parsed.a, defaults.a);
  EXPECT_EQ(parsed.x00, defaults.x00);
  EXPECT_EQ(parsed.x0_max, defaults.x0_max);
  EXPECT_EQ(parsed.x_max, defaults.x_max);
  EXPECT_EQ(parsed.sigma_max_deg, defaults.sigma_max_deg);
  using nlohmann::json;
  EXPECT_EQ(std::get<LinearSpring>(parse_elastic_spec(json::parse(R"({"type": "linear", "k": 40})"), "e")).k, 40.0);
  const TableSpring table = std::get<TableSpring>(parse_elastic_spec(
      json::parse(R"({"type": "table", "rows": [{"sigma_deg": 0, "points": [[-0.1, -4], [0, 0], [0.2, 9]]},
                                                {"sigma_deg": 10, "points": [[-0.1, -20], [0.1, 20]]}]})"), "e"));
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0].points[2].phi_rad, 0.2);
  EXPECT_EQ(table.rows[0].points[2].tau_Nm, 9.0);
  EXPECT_EQ(table.rows[1].sigma_deg, 10.0);
  const PolynomialSpring polynomial = std::get<PolynomialSpring>(
      parse_elastic_spec(json::parse(R"({"type": "polynomial", "coefficients": [0, 40, 0, 5], "range": [-0.3, 0.25]})"), "e"));
  EXPECT_EQ(polynomial.coefficients, (std::vector<double>{0.0, 40.0, 0.0, 5.0}));
  EXPECT_EQ(polynomial.phi_min, -0.3);
  EXPECT_EQ(polynomial.phi_max, 0.25);
  EXPECT_TRUE(std::holds_alternative<NoSpring>(parse_elastic_spec(json::parse(R"({"type": "none"})"), "e")));
}

TEST(ElasticJson, ErrorsNameTheField) {
  const std::string fsj_head = R"("type": "fsj", "a": 0.05, "x00": 0.317e-3, "sigma_max_deg": 10)";
  const std::string table_head = R"({"type": "table", "rows": )";
  const struct {
    std::string json;
    std::string field;
  } cases[] = {
      {"[1, 2]", "elastic.default"},
      {R"({"k": 3})", "elastic.default.type"},
      {R"({"type": 3})", "elastic.default.type"},
      {R"({"type": "spring"})", "elastic.default.type"},
      {"{" + fsj_head + R"(, "R": -1, "x0_max": 1.624e-3, "x_max": 2.031e-3})", "elastic.default.R"},
      {"{" + fsj_head + R"(, "R": "stiff", "x0_max": 1.624e-3, "x_max": 2.031e-3})", "elastic.default.R"},
      {"{" + fsj_head + R"(, "R": true, "x0_max": 1.624e-3, "x_max": 2.031e-3})", "elastic.default.R"},
      {"{" + fsj_head + R"(, "R": 2.52e6, "x0_max": 1.624e-3})", "elastic.default.x_max"},
      {"{" + fsj_head + R"(, "R": 2.52e6, "x0_max": 1.624e-3, "x_max": 2.031e-3, "b": 1})", "elastic.default.b"},
      {"{" + fsj_head + R"(, "R": 2.52e6, "x0_max": 0.2e-3, "x_max": 2.031e-3})", "elastic.default.x0_max"},
      {"{" + fsj_head + R"(, "R": 2.52e6, "x0_max": 1.624e-3, "x_max": 1.624e-3})", "elastic.default.x_max"},
      {R"({"type": "fsj", "R": 2.52e6, "a": 0, "x00": 0.317e-3, "x0_max": 1.624e-3, "x_max": 2.031e-3, "sigma_max_deg": 10})",
       "elastic.default.a"},
      {R"({"type": "fsj", "R": 2.52e6, "a": 0.05, "x00": -1e-4, "x0_max": 1.624e-3, "x_max": 2.031e-3, "sigma_max_deg": 10})",
       "elastic.default.x00"},
      {R"({"type": "fsj", "R": 2.52e6, "a": 0.05, "x00": 0.317e-3, "x0_max": 1.624e-3, "x_max": 2.031e-3, "sigma_max_deg": 0})",
       "elastic.default.sigma_max_deg"},
      {R"({"type": "linear"})", "elastic.default.k"},
      {R"({"type": "linear", "k": 0})", "elastic.default.k"},
      {R"({"type": "none", "k": 1})", "elastic.default.k"},
      {table_head + "[]}", "elastic.default.rows"},
      {table_head + "{}}", "elastic.default.rows"},
      {table_head + R"([{"sigma_deg": 0, "points": [[-0.1, -4], [0, 0], [0.2, -1]]}]})", "elastic.default.rows[0].points[2]"},
      {table_head + R"([{"sigma_deg": 0, "points": [[-0.1, -4], [-0.1, 0], [0.2, 1]]}]})", "elastic.default.rows[0].points[1]"},
      {table_head + R"([{"sigma_deg": 0, "points": [[-0.1, -4], [0.2]]}]})", "elastic.default.rows[0].points[1]"},
      {table_head + R"([{"sigma_deg": 0, "points": [[-0.1, -4], [0.2, "x"]]}]})", "elastic.default.rows[0].points[1][1]"},
      {table_head + R"([{"sigma_deg": 0, "points": [[-0.1, -4]]}]})", "elastic.default.rows[0].points"},
      {table_head + R"([{"sigma_deg": 0, "points": [[0.1, 4], [0.2, 5]]}]})", "elastic.default.rows[0].points"},
      {table_head + R"([{"sigma": 0, "points": [[-0.1, -4], [0.2, 5]]}]})", "elastic.default.rows[0].sigma"},
      {table_head + R"([{"points": [[-0.1, -4], [0.2, 5]]}]})", "elastic.default.rows[0].sigma_deg"},
      {table_head + R"([{"sigma_deg": 5, "points": [[-0.1, -4], [0.2, 5]]},
                        {"sigma_deg": 5, "points": [[-0.1, -4], [0.2, 5]]}]})", "elastic.default.rows[1].sigma_deg"},
      {R"({"type": "polynomial", "coefficients": [0, 1, 0, -1], "range": [-1, 1]})", "elastic.default.coefficients"},
      {R"({"type": "polynomial", "coefficients": [0, 1, "2"], "range": [-1, 1]})", "elastic.default.coefficients[2]"},
      {R"({"type": "polynomial", "coefficients": [0, 1], "range": [-1]})", "elastic.default.range"},
      {R"({"type": "polynomial", "coefficients": [0, 1], "range": [0.1, 1]})", "elastic.default.range"},
      {R"({"type": "polynomial", "coefficients": [0, 1], "range": [1, -1]})", "elastic.default.range"},
      {R"({"type": "polynomial", "coefficients": [0, 1]})", "elastic.default.range"},
  };
  for (const auto& c : cases) {
    try {
      parse_elastic_spec(nlohmann::json::parse(c.json), "elastic.default");
      ADD_FAILURE() << "accepted: " << c.json;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << c.json << "\n  -> " << e.what();
      EXPECT_FALSE(e.reason().empty());
    }
  }
}

}  // namespace
}  // namespace nnm
