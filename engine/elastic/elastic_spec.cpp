// Elastic specs: validation, sigma ranges, and the element at a sigma.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/common/angles.hpp"
#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/elastic/elastic.hpp"
#include "engine/elastic/polynomial.hpp"

namespace nnm {
namespace {

// Rounding allowed on sigma at the ends of its range (deg -> rad conversions done in another order).
constexpr double kSigmaSlack_rad = 1e-12;

// Spec and element variants list the types in the same order.
constexpr const char* kTypeNames[] = {"linear", "fsj", "table", "polynomial", "none"};
static_assert(std::variant_size_v<ElasticSpec> == std::size(kTypeNames) &&
              std::variant_size_v<ElasticElement> == std::size(kTypeNames));

std::string join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw InputError(field, reason);
}

void require_finite(double value, const std::string& field) {
  require(std::isfinite(value), field, "must be a finite number");
}

// Physical ranges of the parameters (README "Model files"): beyond them the modes' numbers overflow or vanish in
// rounding (k = 1e-300 gave theta ~ 3e300 rad), so they are refused as typing errors.
struct ParameterRange {
  double lowest, highest;
  const char* unit;
};
constexpr ParameterRange kStiffnessRange{1e-3, 1e8, "N m/rad"};
constexpr ParameterRange kFsjStiffnessRange{0.0, kStiffnessRange.highest, "N m/rad"};  // R a x0 at phi = 0: 0 is a pure cubic
constexpr ParameterRange kSpringRateRange{1.0, 1e9, "N/m"};
constexpr ParameterRange kCamRange{1e-4, 10.0, "m/rad^2"};
constexpr ParameterRange kCompressionRange{0.0, 1.0, "m"};
constexpr ParameterRange kAdjusterRange{0.0, 360.0, "deg"};
// Tables and polynomials: a turn either way, a torque a linear spring at its stiffest gives at 1 rad, and that
// stiffness for the curve's slope (a secant between table points, the derivative on a polynomial's range).
constexpr ParameterRange kDeflectionRange{-2.0 * std::numbers::pi, 2.0 * std::numbers::pi, "rad"};
constexpr ParameterRange kTorqueRange{-kStiffnessRange.highest, kStiffnessRange.highest, "N m"};
constexpr ParameterRange kCurveStiffnessRange{0.0, kStiffnessRange.highest, "N m/rad"};

void require_within(double value, const ParameterRange& range, const std::string& field, const std::string& what) {
  require(value >= range.lowest && value <= range.highest, field,
          what + " " + given_number_text(value) + " " + range.unit + " is outside the physical range " +
              number_text(range.lowest) + " .. " + number_text(range.highest) + " " + range.unit);
}

void validate(const LinearSpring& spring, const std::string& prefix) {
  require_finite(spring.k, join(prefix, "k"));
  require(spring.k > 0.0, join(prefix, "k"), "stiffness must be positive (got " + number_text(spring.k) + ")");
  require_within(spring.k, kStiffnessRange, join(prefix, "k"), "stiffness");
}

void require_fsj_ranges(const FloatingSpringJoint& fsj, const std::string& prefix) {
  require_within(fsj.R, kSpringRateRange, join(prefix, "R"), "spring rate");
  require_within(fsj.a, kCamRange, join(prefix, "a"), "cam coefficient");
  require_within(fsj.x_max, kCompressionRange, join(prefix, "x_max"), "saturation compression");
  require_within(fsj.sigma_max_deg, kAdjusterRange, join(prefix, "sigma_max_deg"), "stiffness adjuster range");
  require_within(fsj.R * fsj.a * fsj.x0_max, kFsjStiffnessRange, join(prefix, "R"),
                 "the stiffness at sigma_max, R a x0_max,");
}

void validate(const FloatingSpringJoint& fsj, const std::string& prefix) {
  for (const auto& [value, key] : {std::pair{fsj.R, "R"}, {fsj.a, "a"}, {fsj.x00, "x00"}, {fsj.x0_max, "x0_max"},
                                   {fsj.x_max, "x_max"}, {fsj.sigma_max_deg, "sigma_max_deg"}})
    require_finite(value, join(prefix, key));
  require(fsj.R > 0.0, join(prefix, "R"), "spring rate must be positive (got " + number_text(fsj.R) + ")");
  require(fsj.a > 0.0, join(prefix, "a"), "cam coefficient must be positive (got " + number_text(fsj.a) + ")");
  require(fsj.x00 >= 0.0, join(prefix, "x00"), "preload must not be negative (got " + number_text(fsj.x00) + ")");
  require(fsj.x0_max >= fsj.x00, join(prefix, "x0_max"),
          "preload at sigma_max (" + number_text(fsj.x0_max) + ") must be at least x00 (" + number_text(fsj.x00) + ")");
  require(fsj.x_max > fsj.x0_max, join(prefix, "x_max"),
          "saturation compression (" + number_text(fsj.x_max) + ") must exceed x0_max (" + number_text(fsj.x0_max) + ")");
  require(fsj.sigma_max_deg > 0.0, join(prefix, "sigma_max_deg"),
          "stiffness adjuster range must be positive (got " + number_text(fsj.sigma_max_deg) + ")");
  require_fsj_ranges(fsj, prefix);
}

void validate(const TableSpring& table, const std::string& prefix) {
  require(!table.rows.empty(), join(prefix, "rows"), "needs at least one row");
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const TableRow& row = table.rows[i];
    const std::string row_field = join(prefix, "rows[" + std::to_string(i) + "]");
    require_finite(row.sigma_deg, row_field + ".sigma_deg");
    if (i > 0)
      require(row.sigma_deg > table.rows[i - 1].sigma_deg, row_field + ".sigma_deg",
              "rows must be in strictly increasing sigma_deg (" + number_text(row.sigma_deg) + " after " +
                  number_text(table.rows[i - 1].sigma_deg) + ")");
    require(row.points.size() >= 2, row_field + ".points", "needs at least two (phi, tau) points");
    for (std::size_t j = 0; j < row.points.size(); ++j) {
      const TablePoint& point = row.points[j];
      const std::string point_field = row_field + ".points[" + std::to_string(j) + "]";
      require(std::isfinite(point.phi_rad) && std::isfinite(point.tau_Nm), point_field, "must be finite numbers");
      require_within(point.phi_rad, kDeflectionRange, point_field, "deflection");
      require_within(point.tau_Nm, kTorqueRange, point_field, "torque");
      if (j == 0) continue;
      const TablePoint& previous = row.points[j - 1];
      require(point.phi_rad > previous.phi_rad, point_field,
              "phi must be strictly increasing (" + number_text(point.phi_rad) + " after " + number_text(previous.phi_rad) + ")");
      require(point.tau_Nm > previous.tau_Nm, point_field,
              "torque must be strictly increasing in phi (" + number_text(point.tau_Nm) + " after " + number_text(previous.tau_Nm) +
                  "): the table is not monotone");
      require_within((point.tau_Nm - previous.tau_Nm) / (point.phi_rad - previous.phi_rad), kCurveStiffnessRange,
                     point_field, "the secant stiffness from the point before,");
    }
    require(row.points.front().phi_rad <= 0.0 && row.points.back().phi_rad >= 0.0, row_field + ".points",
            "phi must span 0 (the energy is measured from phi = 0)");
  }
}

void validate(const PolynomialSpring& polynomial, const std::string& prefix) {
  const std::string coefficients_field = join(prefix, "coefficients");
  const std::string range_field = join(prefix, "range");
  require(!polynomial.coefficients.empty(), coefficients_field, "needs at least one coefficient");
  for (std::size_t k = 0; k < polynomial.coefficients.size(); ++k)
    require_finite(polynomial.coefficients[k], coefficients_field + "[" + std::to_string(k) + "]");
  require(std::isfinite(polynomial.phi_min) && std::isfinite(polynomial.phi_max), range_field,
          "must be finite numbers");
  require(polynomial.phi_min < polynomial.phi_max, range_field, "needs phi_min < phi_max");
  require(polynomial.phi_min <= 0.0 && polynomial.phi_max >= 0.0, range_field,
          "must contain 0 (the energy is measured from phi = 0)");
  require_within(polynomial.phi_min, kDeflectionRange, range_field, "phi_min");
  require_within(polynomial.phi_max, kDeflectionRange, range_field, "phi_max");
  // Strictly increasing on the range <=> psi' >= 0 there and psi not constant; psi' may touch 0 at isolated points,
  // so its minimum is compared with its own rounding error.
  const std::vector<double> stiffness = polynomial_derivative(polynomial.coefficients);
  const double a = polynomial.phi_min, b = polynomial.phi_max;
  const double min_stiffness = stiffness.empty() ? 0.0 : polynomial_min_on(stiffness, a, b);
  require(min_stiffness >= -polynomial_rounding_bound(stiffness, a, b) &&
              polynomial_value(polynomial.coefficients, b) > polynomial_value(polynomial.coefficients, a),
          coefficients_field,
          "the torque must be strictly increasing on the range [" + number_text(a) + ", " + number_text(b) +
              "] (its derivative reaches " + number_text(min_stiffness) + ")");
  std::vector<double> negated_stiffness = stiffness;
  for (double& c : negated_stiffness) c = -c;
  const double max_stiffness = stiffness.empty() ? 0.0 : -polynomial_min_on(negated_stiffness, a, b);
  require_within(max_stiffness, kCurveStiffnessRange, coefficients_field, "the largest stiffness on the range,");
  require_within(polynomial_value(polynomial.coefficients, a), kTorqueRange, coefficients_field, "the torque at phi_min");
  require_within(polynomial_value(polynomial.coefficients, b), kTorqueRange, coefficients_field, "the torque at phi_max");
}

void validate(const NoSpring&, const std::string&) {}

MonotoneCubic row_curve(const TableRow& row) {
  std::vector<double> phi, tau;
  for (const TablePoint& point : row.points) {
    phi.push_back(point.phi_rad);
    tau.push_back(point.tau_Nm);
  }
  return MonotoneCubic(std::move(phi), std::move(tau));
}

// sigma clamped into its range; InputError beyond the rounding slack.
double checked_sigma(const SigmaRange& range, double sigma_rad) {
  require(std::isfinite(sigma_rad) && sigma_rad >= range.lower_rad - kSigmaSlack_rad &&
              sigma_rad <= range.upper_rad + kSigmaSlack_rad,
          "sigma_rad",
          "stiffness preset " + number_text(sigma_rad) + " rad is outside the element's range [" + number_text(range.lower_rad) +
              ", " + number_text(range.upper_rad) + "] rad");
  return std::clamp(sigma_rad, range.lower_rad, range.upper_rad);
}

ElasticElement element_at(const LinearSpring& spring, double) { return LinearElement{spring.k}; }

ElasticElement element_at(const FloatingSpringJoint& fsj, double sigma_rad) {
  const double fraction = sigma_rad / (fsj.sigma_max_deg * kRadPerDeg);
  return FsjElement{fsj.R, fsj.a, fsj.x00 + (fsj.x0_max - fsj.x00) * fraction, fsj.x_max};
}

ElasticElement element_at(const TableSpring& table, double sigma_rad) {
  const std::vector<TableRow>& rows = table.rows;
  double sigma_deg = std::clamp(sigma_rad / kRadPerDeg, rows.front().sigma_deg, rows.back().sigma_deg);
  // A sigma within rounding of a row is that row, so the bound is not narrowed by a neighbour of weight 1e-16.
  for (const TableRow& row : rows)
    if (std::abs(sigma_deg - row.sigma_deg) * kRadPerDeg <= kSigmaSlack_rad) sigma_deg = row.sigma_deg;
  // Rows i and i + 1 bracket sigma; a single row (or sigma on a row) gives one curve.
  std::size_t i = 0;
  while (i + 1 < rows.size() && rows[i + 1].sigma_deg <= sigma_deg) ++i;
  TableElement element;
  const double weight = i + 1 < rows.size()
                            ? (sigma_deg - rows[i].sigma_deg) / (rows[i + 1].sigma_deg - rows[i].sigma_deg) : 0.0;
  if (weight < 1.0) element.blend.push_back({1.0 - weight, row_curve(rows[i])});
  if (weight > 0.0) element.blend.push_back({weight, row_curve(rows[i + 1])});
  element.phi_lower_rad = element.blend.front().curve.x_front();
  element.phi_upper_rad = element.blend.front().curve.x_back();
  for (const auto& term : element.blend) {
    element.phi_lower_rad = std::max(element.phi_lower_rad, term.curve.x_front());
    element.phi_upper_rad = std::min(element.phi_upper_rad, term.curve.x_back());
  }
  return element;
}

ElasticElement element_at(const PolynomialSpring& polynomial, double) {
  return PolynomialElement{polynomial.coefficients, polynomial_derivative(polynomial.coefficients),
                           polynomial_antiderivative(polynomial.coefficients), polynomial.phi_min,
                           polynomial.phi_max};
}

ElasticElement element_at(const NoSpring&, double) { return NoSpringElement{}; }

}  // namespace

void validate_elastic_spec(const ElasticSpec& spec, const std::string& prefix) {
  std::visit([&](const auto& parameters) { validate(parameters, prefix); }, spec);
}

SigmaRange sigma_range(const ElasticSpec& spec) {
  if (const auto* fsj = std::get_if<FloatingSpringJoint>(&spec)) return {0.0, fsj->sigma_max_deg * kRadPerDeg};
  if (const auto* table = std::get_if<TableSpring>(&spec); table && !table->rows.empty())
    return {table->rows.front().sigma_deg * kRadPerDeg, table->rows.back().sigma_deg * kRadPerDeg};
  return {0.0, 0.0};
}

ElasticElement make_elastic_element(const ElasticSpec& spec, double sigma_rad) {
  validate_elastic_spec(spec, elastic_type_name(spec));
  const SigmaRange range = sigma_range(spec);
  const double sigma = range.has_effect() ? checked_sigma(range, sigma_rad) : range.lower_rad;
  return std::visit([&](const auto& parameters) { return element_at(parameters, sigma); }, spec);
}

const char* elastic_type_name(const ElasticSpec& spec) { return kTypeNames[spec.index()]; }

const char* elastic_type_name(const ElasticElement& element) { return kTypeNames[element.index()]; }

}  // namespace nnm
