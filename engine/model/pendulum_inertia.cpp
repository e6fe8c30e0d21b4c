#include "engine/model/pendulum_inertia.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/common/range_check.hpp"

namespace nnm {
namespace {

// Physical ranges of a swing measurement: beyond them an input is a typing error (a subnormal mass gave J_o with a
// few significant bits, a period of 1e300 s an infinite J_o), and within them J_o is a normal, finite number.
constexpr double kMinMass_kg = 1e-6, kMaxMass_kg = 1e4;
constexpr double kMinDistance_m = 1e-4, kMaxDistance_m = 1e2;
constexpr double kMinPeriod_s = 1e-3, kMaxPeriod_s = 1e4;
constexpr double kMinGravity_m_s2 = 1e-2, kMaxGravity_m_s2 = 1e3;

}  // namespace

PendulumInertia pendulum_inertia(const PendulumMeasurement& measurement) {
  check_within(measurement.mass_kg, kMinMass_kg, kMaxMass_kg, "mass_kg", " kg");
  check_within(measurement.d_m, kMinDistance_m, kMaxDistance_m, "d_m", " m");
  check_within(measurement.period_s, kMinPeriod_s, kMaxPeriod_s, "period_s", " s");
  check_within(measurement.gravity_m_s2, kMinGravity_m_s2, kMaxGravity_m_s2, "gravity_m_s2", " m/s^2");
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
