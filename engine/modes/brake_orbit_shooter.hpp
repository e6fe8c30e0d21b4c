#pragma once
// One shooting evaluation (physics.md 2, "Shooting"): integrate (q, q')' = (q', q''(q, q')) from rest at q0 for tau
// with DOP853, and the flow Jacobian from the variational equations (their right-hand side the exact Jacobian of the
// dynamics, never differences of trajectories): Newton's columns integrated with the state, the monodromy by a Magnus
// integrator along the state's dense output.
#include <Eigen/Core>
#include <atomic>
#include <memory>

#include "engine/modes/chebyshev_series.hpp"
#include "engine/modes/conservative_system.hpp"
#include "engine/modes/dormand_prince_853.hpp"
#include "engine/modes/magnus_integrator.hpp"

namespace nnm {

// Which columns of the flow Jacobian a shot integrates.
enum class ShotSensitivities {
  none,
  // d(q, v)(tau) / dq0 (2n x n), outside the error test: what Newton needs. Starting from rest in the q directions only
  // and unchecked, the fast modes they excite do not set the step: a plain shot's steps at n more vectors.
  position,
  // d(q, v)(tau) / d(q0, v0) (2n x 2n), the monodromy, whose fast multipliers' phases (the Floquet branch test) are
  // wrong by O(1) unless the fastest mode is followed: S' = A(t) S by a Magnus integrator on the plain shot's dense
  // output, whose exponentials follow the fast modes exactly, so its steps follow the orbit (issue 10).
  full,
};

// How tightly a shot integrates: at the shooter's rtol, or at 1e3 rtol for a Newton iterate whose residual is far above
// the tolerance (inexact Newton: its integration error stays far below that residual; no point ends on such a shot, and
// a full shot is never coarse).
enum class ShotAccuracy { fine, coarse };

struct BrakeOrbitShot {
  Eigen::VectorXd q_end_rad, v_end_rad_s, a_end_rad_s2;  // at t = tau; the residual is v_end
  Eigen::MatrixXd flow_jacobian;          // 2n x n (position), 2n x 2n (full) or 0 x 0 (none)
  Eigen::VectorXd t_s;                    // samples at t = j tau / N, j = 0..N (N = sample_intervals)
  Eigen::MatrixXd q_rad, v_rad_s;         // n x (N + 1)
  long steps = 0;                         // the integrator's internal steps
  long monodromy_steps = 0;               // the Magnus integrator's steps (full shots)
};

class BrakeOrbitShooter {
 public:
  // q_ref (the equilibrium) is the origin of the integrated coordinates, so that the tolerances, relative to the
  // amplitude |q0 - q_ref|, hold at every energy. rtol is the integrator's relative tolerance. Once *cancel is set, a
  // running shot ends with IntegrationInterrupted.
  BrakeOrbitShooter(ConservativeSystem& system, const Eigen::VectorXd& q_ref_rad, double rtol,
                    const std::atomic<bool>* cancel = nullptr);
  ~BrakeOrbitShooter();

  // From rest at q0 for tau [s], with N = sample_intervals >= 1 uniform samples, and the flow Jacobian's columns asked
  // for (full ones cost several plain integrations on a stiff arm). Throws IntegrationError on failure or cancellation.
  const BrakeOrbitShot& shoot(const Eigen::VectorXd& q0_rad, double tau_s, int sample_intervals,
                              ShotSensitivities sensitivities, ShotAccuracy accuracy = ShotAccuracy::fine);

 private:
  void state_rhs(const Eigen::VectorXd& y, Eigen::VectorXd& ydot);
  void variational_rhs(const Eigen::MatrixXd& Y, Eigen::MatrixXd& Ydot);
  void acceleration_jacobian(double t_s, Eigen::MatrixXd& jacobian);  // [dq''/dq, dq''/dv] on the dense output
  DormandPrince853 make_integrator(int columns, const std::atomic<bool>* cancel);
  DormandPrince853& integrator(ShotSensitivities sensitivities);

  ConservativeSystem& system_;
  Eigen::VectorXd q_ref_;
  double rtol_;
  int n_;
  // One integrator per column count of Y = [y, S]: plain (1, also the full shot's orbit) and position (1 + n).
  DormandPrince853 plain_, position_;
  DenseTrajectory trajectory_;                  // the full shot's orbit
  ChebyshevMatrixSeries acceleration_jacobian_;  // [dq''/dq, dq''/dv] along it, for the Magnus integrator's nodes
  MagnusIntegrator magnus_;
  BrakeOrbitShot shot_;
  Eigen::VectorXd q_work_, qdd_work_, y_work_, output_times_s_;
  Eigen::MatrixXd dqdd_dq_, dqdd_dv_, Y0_, outputs_;
};

}  // namespace nnm
