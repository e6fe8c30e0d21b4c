#pragma once
// A body's moment of inertia from its measured swing as a physical pendulum (study eqs. 2.8-2.9, david_arm.md).
namespace nnm {

// One small-amplitude swing measurement about a horizontal pivot axis.
struct PendulumMeasurement {
  double mass_kg = 0.0;
  double d_m = 0.0;                  // pivot axis to centre of mass (the study's d = d1 + 0.268 m)
  double period_s = 0.0;             // full period T
  double gravity_m_s2 = 9.81;        // the study's g
};

// Inertia about the pivot axis (J_o) and about the parallel axis through the centre of mass (J_cm) [kg m^2].
struct PendulumInertia {
  double J_o_kg_m2 = 0.0;
  double J_cm_kg_m2 = 0.0;
};

// J_o = m g d T^2 / (4 pi^2) (from T = 2 pi sqrt(J_o / (m g d))), J_cm = J_o - m d^2. Throws InputError naming the
// member ("mass_kg", "d_m", "period_s", "gravity_m_s2") when an input is not finite and positive, or when the period
// is too short for the distance (J_cm <= 0: no body swings faster than a point mass at d).
PendulumInertia pendulum_inertia(const PendulumMeasurement& measurement);

}  // namespace nnm
