/* The point-mass double pendulum of tests/fixtures/double_pendulum.urdf in closed form (relative angles q1, q2 about
   y, rods l = 0.5 m, point masses m = 1 kg, g = 9.81 m/s^2): M(q) q'' + h(q, q') + g(q) = -damping q'. Shared by the
   AUTO-07p equation file and bench_auto07p, which checks it against the engine's CRBA and RNEA. */
#ifndef NNM_BENCH_DOUBLE_PENDULUM_DYNAMICS_H
#define NNM_BENCH_DOUBLE_PENDULUM_DYNAMICS_H

#ifdef __cplusplus
extern "C" {
#endif

/* M(q), row-major 2 x 2 [kg m^2]. */
void dp_mass_matrix(const double q_rad[2], double M[4]);
/* h(q, q') + g(q) [N m]: Coriolis/centrifugal and gravity torques. */
void dp_bias_torque(const double q_rad[2], const double qd_rad_s[2], double tau_Nm[2]);
/* g(q) = dV/dq [N m]. */
void dp_gravity_torque(const double q_rad[2], double tau_Nm[2]);
/* q'' of M q'' + h + g = -damping q' [rad/s^2]; damping [N m s/rad] is AUTO's unfolding parameter (0 on the family). */
void dp_acceleration(const double q_rad[2], const double qd_rad_s[2], double damping, double qdd_rad_s2[2]);
/* Kinetic plus gravity potential energy, zero at rest at q = 0 [J]. */
double dp_energy(const double q_rad[2], const double qd_rad_s[2]);
/* Linear mode k (1: in-phase, 2: anti-phase): omega^2 = (g / l)(2 -+ sqrt 2), shape (1, +-sqrt 2 - 1). */
double dp_linear_omega_rad_s(int mode);
void dp_linear_shape(int mode, double shape[2]);

#ifdef __cplusplus
}
#endif

#endif
