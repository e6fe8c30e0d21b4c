// The pendulum-inertia tool (study eqs. 2.8-2.9) against the study's Table 2.1 and a uniform rod's exact inertia.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/common/errors.hpp"
#include "engine/model/pendulum_inertia.hpp"

namespace nnm {
namespace {

// Study Table 2.1: hammer m = 0.64 kg, g = 9.81 m/s^2, d = d1 + 0.268 m; three experiments about xx and zz.
TEST(PendulumInertia, ReproducesTable21) {
  const struct {
    double d1_m, period_s, J_o_kg_m2, J_cm_kg_m2;
  } columns[] = {{0.394, 1.655, 0.2884, 0.0079}, {0.360, 1.604, 0.2570, 0.0045}, {0.405, 1.651, 0.2917, 0.0019},
                 {0.484, 1.747, 0.3650, 0.0031}, {0.480, 1.742, 0.3610, 0.0029}, {0.473, 1.735, 0.3547, 0.0033}};
  for (const auto& column : columns) {
    const PendulumInertia inertia = pendulum_inertia({0.64, column.d1_m + 0.268, column.period_s, 9.81});
    // Printed to 4 decimals: the computed value must round to the printed one, i.e. lie within half a unit (5e-5).
    EXPECT_NEAR(inertia.J_o_kg_m2, column.J_o_kg_m2, 5e-5) << "d1 = " << column.d1_m;
    EXPECT_NEAR(inertia.J_cm_kg_m2, column.J_cm_kg_m2, 5e-5) << "d1 = " << column.d1_m;
  }
}

// A uniform rod of length L swinging about one end: J_o = m L^2 / 3, d = L / 2, T = 2 pi sqrt(J_o / (m g d)), and
// J_cm = m L^2 / 12. The tool inverts the period exactly up to a few ulps of rounding (1e-14 relative).
TEST(PendulumInertia, RecoversAUniformRod) {
  const double m = 1.3, L = 0.7, g = 9.80665;
  const double J_o = m * L * L / 3.0;
  const double period = 2.0 * std::numbers::pi * std::sqrt(J_o / (m * g * L / 2.0));
  const PendulumInertia inertia = pendulum_inertia({m, L / 2.0, period, g});
  EXPECT_NEAR(inertia.J_o_kg_m2, J_o, 1e-14 * J_o);
  // J_cm = J_o - m d^2 cancels 3/4 of J_o: its rounding is that of J_o, 4x larger relative to J_cm.
  EXPECT_NEAR(inertia.J_cm_kg_m2, m * L * L / 12.0, 4e-14 * m * L * L / 12.0);
}

TEST(PendulumInertia, RejectsNonPhysicalInputNamingTheField) {
  const PendulumMeasurement valid{0.64, 0.662, 1.655, 9.81};
  const auto expect_field = [](const PendulumMeasurement& measurement, const std::string& field) {
    try {
      pendulum_inertia(measurement);
      ADD_FAILURE() << "accepted, expected an error on " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf}) {
    PendulumMeasurement m = valid;
    m.mass_kg = bad;
    expect_field(m, "mass_kg");
    m = valid;
    m.d_m = bad;
    expect_field(m, "d_m");
    m = valid;
    m.period_s = bad;
    expect_field(m, "period_s");
    m = valid;
    m.gravity_m_s2 = bad;
    expect_field(m, "gravity_m_s2");
  }
  // A period at or below that of a point mass at d (2 pi sqrt(d / g)) would need J_cm <= 0.
  PendulumMeasurement too_fast = valid;
  too_fast.period_s = 2.0 * std::numbers::pi * std::sqrt(valid.d_m / valid.gravity_m_s2) * 0.999;
  expect_field(too_fast, "period_s");
  // Finite inputs beyond the physical ranges: a period of 1e300 s overflowed J_o (it printed as null), a subnormal mass
  // left J_o a few significant bits.
  PendulumMeasurement overflowing = valid;
  overflowing.period_s = 1e300;
  expect_field(overflowing, "period_s");
  PendulumMeasurement subnormal = valid;
  subnormal.mass_kg = 1e-320;
  expect_field(subnormal, "mass_kg");
  PendulumMeasurement huge_gravity = valid;
  huge_gravity.gravity_m_s2 = 1e299;
  expect_field(huge_gravity, "gravity_m_s2");
}

// The ranges' ends are accepted, and a value past one is printed as given.
TEST(PendulumInertia, TheRangesEndsAreAcceptedAndAValuePastOneIsPrintedAsGiven) {
  EXPECT_GT(pendulum_inertia({1e-6, 1e-4, 1.0, 9.81}).J_cm_kg_m2, 0.0);
  EXPECT_GT(pendulum_inertia({1e4, 1e2, 1e4, 1e3}).J_cm_kg_m2, 0.0);
  try {
    pendulum_inertia({10000.0001, 0.662, 1.655, 9.81});
    ADD_FAILURE() << "accepted a mass past 1e4 kg";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(), "must be within 1e-06 .. 10000 kg, not 10000.0001");
  }
}

}  // namespace
}  // namespace nnm
