#pragma once
// One shooting evaluation (physics.md 2, "Shooting"): integrate (q, q')' = (q', q''(q, q')) from rest at q0 for tau with
// CVODES, and the 2n x 2n flow Jacobian from the variational equations (forward sensitivities whose right-hand side is
// the exact Jacobian of the dynamics, never differences of trajectories).
#include <Eigen/Core>
#include <atomic>
#include <memory>

#include "engine/modes/conservative_system.hpp"
#include "engine/sundials/context.hpp"
#include "engine/sundials/cvode.hpp"

namespace nnm {

struct BrakeOrbitShot {
  Eigen::VectorXd q_end_rad, v_end_rad_s, a_end_rad_s2;  // at t = tau; the residual is v_end
  Eigen::MatrixXd flow_jacobian;          // d(q, v)(tau) / d(q, v)(0), 2n x 2n (when asked for, else 0 x 0)
  Eigen::VectorXd t_s;                    // samples at t = j tau / N, j = 0..N (N = sample_intervals)
  Eigen::MatrixXd q_rad, v_rad_s;         // n x (N + 1)
};

class BrakeOrbitShooter {
 public:
  // q_ref (the equilibrium) is the origin of the integrated coordinates, so that the tolerances, relative to the
  // amplitude |q0 - q_ref|, hold at every energy. rtol is CVODES' relative tolerance. Once *cancel is set, a running
  // shot ends with CvodeInterrupted.
  BrakeOrbitShooter(ConservativeSystem& system, const Eigen::VectorXd& q_ref_rad, double rtol,
                    const std::atomic<bool>* cancel = nullptr);
  ~BrakeOrbitShooter();

  // From rest at q0 for tau [s], with N = sample_intervals >= 1 uniform samples, and the flow Jacobian when asked for
  // (sensitivities cost about ten plain integrations). Throws CvodeError on failure or cancellation.
  const BrakeOrbitShot& shoot(const Eigen::VectorXd& q0_rad, double tau_s, int sample_intervals, bool flow_jacobian);

 private:
  void update_jacobian(const Eigen::Ref<const Eigen::VectorXd>& y);

  ConservativeSystem& system_;
  Eigen::VectorXd q_ref_;
  double rtol_;
  int n_;
  SundialsContext context_;
  std::unique_ptr<Cvode> cvode_;
  CvodeSensitivityOptions sensitivity_options_;
  BrakeOrbitShot shot_;
  // The dynamics' Jacobian at the last state asked for: CVODES' staggered corrector asks at one state many times.
  Eigen::VectorXd jacobian_state_, q_work_, qdd_work_;
  Eigen::MatrixXd dqdd_dq_, dqdd_dv_;
  bool jacobian_valid_ = false;
};

}  // namespace nnm
