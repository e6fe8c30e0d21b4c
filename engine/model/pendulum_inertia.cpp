#include "engine/model/pendulum_inertia.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/common/errors.hpp"

namespace nnm {

PendulumInertia pendulum_inertia(const PendulumMeasurement& measurement) {
  const auto require_positive = [](double value, const char* field) {
    if (!(std::isfinite(value) && value > 0.0)) {
      std::ostringstream reason;
      reason << "must be a finite positive number (got " << value << ")";
      throw InputError(field, reason.str());
    }
  };
  require_positive(measurement.mass_kg, "mass_kg");
  require_positive(measurement.d_m, "d_m");
  require_positive(measurement.period_s, "period_s");
  require_positive(measurement.gravity_m_s2, "gravity_m_s2");
  const double m = measurement.mass_kg, d = measurement.d_m, T = measurement.period_s;
  const double J_o = m * measurement.gravity_m_s2 * d * T * T / (4.0 * std::numbers::pi * std::numbers::pi);
  if (!std::isfinite(J_o)) {
    std::ostringstream reason;
    reason << "a period of " << T << " s gives no finite J_o = m g d T^2 / (4 pi^2) with m = " << m << " kg, d = " << d
           << " m, g = " << measurement.gravity_m_s2 << " m/s^2";
    throw InputError("period_s", reason.str());
  }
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
