#include "engine/model/pendulum_inertia.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/common/parameter_range.hpp"
#include "engine/elastic/number_text.hpp"

namespace nnm {
namespace {

// Physical ranges of a swing measurement: beyond them an input is a typing error (a subnormal mass gave J_o with a
// few significant bits, a period of 1e300 s an infinite J_o), and within them J_o is a normal, finite number.
constexpr ParameterRange kMassRange{1e-6, 1e4, "kg"};
constexpr ParameterRange kDistanceRange{1e-4, 1e2, "m"};
constexpr ParameterRange kPeriodRange{1e-3, 1e4, "s"};
constexpr ParameterRange kGravityRange{1e-2, 1e3, "m/s^2"};

void require_within(double value, const ParameterRange& range, const char* field) {
  if (!range.contains(value))
    throw InputError(field, "must be within " + number_text(range.lowest) + " .. " + number_text(range.highest) + " " +
                                range.unit + ", not " + given_number_text(value));
}

}  // namespace

PendulumInertia pendulum_inertia(const PendulumMeasurement& measurement) {
  require_within(measurement.mass_kg, kMassRange, "mass_kg");
  require_within(measurement.d_m, kDistanceRange, "d_m");
  require_within(measurement.period_s, kPeriodRange, "period_s");
  require_within(measurement.gravity_m_s2, kGravityRange, "gravity_m_s2");
  const double m = measurement.mass_kg, d = measurement.d_m, T = measurement.period_s;
  const double J_o = m * measurement.gravity_m_s2 * d * T * T / (4.0 * std::numbers::pi * std::numbers::pi);
  const double J_cm = J_o - m * d * d;
  if (!(J_cm > 0.0)) {
    const double point_mass_period_s = 2.0 * std::numbers::pi * std::sqrt(d / measurement.gravity_m_s2);
    std::ostringstream reason;
    reason << "a period of " << T << " s at d = " << d << " m gives J_cm = " << J_cm
           << " kg m^2 <= 0; it must exceed the point-mass period " << point_mass_period_s << " s";
    throw InputError("period_s", reason.str());
  }
  return {J_o, J_cm};
}

}  // namespace nnm
