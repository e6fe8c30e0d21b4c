/* AUTO-07p equation file: the double pendulum's backbone NNM_AUTO07P_MODE (1: in-phase, 2: anti-phase) as a family of
   periodic orbits (IPS = 2). U = (q1, q2, q1', q2'); PAR(1) = damping, the unfolding parameter a conservative family
   needs (it stays 0 along it); PAR(2) = energy, monitored through PVLS; PAR(11) = period. AUTO calls these through the
   table auto_f2c.h defines, hence its signatures and 0-based arrays. */
#include <auto_f2c.h>

#include "double_pendulum_dynamics.h"

/* The linear mode's orbit at this energy [J], where AUTO starts. */
static const double kStartEnergy_J = 1e-4;

int func(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac, doublereal *f,
         doublereal *dfdu, doublereal *dfdp) {
  (void)ndim, (void)icp, (void)ijac, (void)dfdu, (void)dfdp;
  f[0] = u[2];
  f[1] = u[3];
  dp_acceleration(u, u + 2, par[0], f + 2);
  return 0;
}

/* The small orbit a phi cos(2 pi t), t in [0, 1] the time over the period, with E = omega^2 a^2 phi'M phi / 2. */
int stpnt(integer ndim, doublereal t, doublereal *u, doublereal *par) {
  (void)ndim;
  const double omega_rad_s = dp_linear_omega_rad_s(NNM_AUTO07P_MODE);
  double shape[2], M[4];
  const double rest[2] = {0.0, 0.0};
  dp_linear_shape(NNM_AUTO07P_MODE, shape);
  dp_mass_matrix(rest, M);
  const double modal_mass = M[0] * shape[0] * shape[0] + 2.0 * M[1] * shape[0] * shape[1] + M[3] * shape[1] * shape[1];
  const double amplitude_rad = sqrt(2.0 * kStartEnergy_J / modal_mass) / omega_rad_s;
  const double phase = 2.0 * M_PI * t;
  for (int i = 0; i < 2; ++i) {
    u[i] = amplitude_rad * shape[i] * cos(phase);
    u[2 + i] = -omega_rad_s * amplitude_rad * shape[i] * sin(phase);
  }
  par[0] = 0.0;
  par[1] = kStartEnergy_J;
  par[10] = 2.0 * M_PI / omega_rad_s;
  return 0;
}

int bcnd(integer ndim, const doublereal *par, const integer *icp, integer nbc, const doublereal *u0,
         const doublereal *u1, integer ijac, doublereal *fb, doublereal *dbc) {
  (void)ndim, (void)par, (void)icp, (void)nbc, (void)u0, (void)u1, (void)ijac, (void)fb, (void)dbc;
  return 0;
}

int icnd(integer ndim, const doublereal *par, const integer *icp, integer nint, const doublereal *u,
         const doublereal *uold, const doublereal *udot, const doublereal *upold, integer ijac, doublereal *fi,
         doublereal *dint) {
  (void)ndim, (void)par, (void)icp, (void)nint, (void)u, (void)uold, (void)udot, (void)upold, (void)ijac, (void)fi,
      (void)dint;
  return 0;
}

int fopt(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac, doublereal *fs,
         doublereal *dfdu, doublereal *dfdp) {
  (void)ndim, (void)u, (void)icp, (void)par, (void)ijac, (void)fs, (void)dfdu, (void)dfdp;
  return 0;
}

/* The orbit's energy at t = 0 (constant along it while the damping is 0). */
int pvls(integer ndim, const doublereal *u, doublereal *par) {
  (void)ndim;
  double q_rad[2], qd_rad_s[2];
  for (int i = 0; i < 2; ++i) {
    q_rad[i] = getp("BV0", i + 1, u);
    qd_rad_s[i] = getp("BV0", i + 3, u);
  }
  par[1] = dp_energy(q_rad, qd_rad_s);
  return 0;
}
