#include "double_pendulum_dynamics.h"

#include <math.h>

static const double kMass_kg = 1.0;
static const double kLength_m = 0.5;
static const double kGravity_m_s2 = 9.81;

void dp_mass_matrix(const double q_rad[2], double M[4]) {
  const double ml2 = kMass_kg * kLength_m * kLength_m, c2 = cos(q_rad[1]);
  M[0] = ml2 * (3.0 + 2.0 * c2);
  M[1] = ml2 * (1.0 + c2);
  M[2] = M[1];
  M[3] = ml2;
}

void dp_gravity_torque(const double q_rad[2], double tau_Nm[2]) {
  const double mgl = kMass_kg * kGravity_m_s2 * kLength_m, s12 = sin(q_rad[0] + q_rad[1]);
  tau_Nm[0] = mgl * (2.0 * sin(q_rad[0]) + s12);
  tau_Nm[1] = mgl * s12;
}

void dp_bias_torque(const double q_rad[2], const double qd_rad_s[2], double tau_Nm[2]) {
  const double ml2 = kMass_kg * kLength_m * kLength_m, s2 = sin(q_rad[1]);
  dp_gravity_torque(q_rad, tau_Nm);
  tau_Nm[0] -= ml2 * s2 * (2.0 * qd_rad_s[0] * qd_rad_s[1] + qd_rad_s[1] * qd_rad_s[1]);
  tau_Nm[1] += ml2 * s2 * qd_rad_s[0] * qd_rad_s[0];
}

void dp_acceleration(const double q_rad[2], const double qd_rad_s[2], double damping, double qdd_rad_s2[2]) {
  double M[4], tau[2];
  dp_mass_matrix(q_rad, M);
  dp_bias_torque(q_rad, qd_rad_s, tau);
  const double r0 = -tau[0] - damping * qd_rad_s[0], r1 = -tau[1] - damping * qd_rad_s[1];
  const double det = M[0] * M[3] - M[1] * M[2];
  qdd_rad_s2[0] = (M[3] * r0 - M[1] * r1) / det;
  qdd_rad_s2[1] = (M[0] * r1 - M[2] * r0) / det;
}

double dp_energy(const double q_rad[2], const double qd_rad_s[2]) {
  double M[4];
  dp_mass_matrix(q_rad, M);
  const double kinetic = 0.5 * (M[0] * qd_rad_s[0] * qd_rad_s[0] + 2.0 * M[1] * qd_rad_s[0] * qd_rad_s[1] +
                                M[3] * qd_rad_s[1] * qd_rad_s[1]);
  const double potential =
      kMass_kg * kGravity_m_s2 * kLength_m * (3.0 - 2.0 * cos(q_rad[0]) - cos(q_rad[0] + q_rad[1]));
  return kinetic + potential;
}

double dp_linear_omega_rad_s(int mode) {
  return sqrt(kGravity_m_s2 / kLength_m * (2.0 + (mode == 1 ? -1.0 : 1.0) * sqrt(2.0)));
}

void dp_linear_shape(int mode, double shape[2]) {
  shape[0] = 1.0;
  shape[1] = (mode == 1 ? 1.0 : -1.0) * sqrt(2.0) - 1.0;
}
