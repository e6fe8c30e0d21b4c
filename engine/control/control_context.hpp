#pragma once
// What a controller sees at one instant; S = double, or AdScalar for the closed loop's exact Jacobian.
#include <Eigen/Core>

namespace nnm {

template <class S>
struct ControlContext {
  double t_s = 0.0;                      // the controller's clock: 0 when it takes over (after a start-up)
  Eigen::VectorX<S> q, qd, theta, thetad;
  S energy_J = S(0);                     // E of physics.md (3), set for controllers that need it
  Eigen::VectorX<S> psi_Nm;              // psi(theta - q)
  Eigen::VectorX<S> qdd;                 // link acceleration q'' (set before motor_input is called)
  Eigen::VectorXd qddd;                  // link jerk q''' (values; set for controllers that need it)

  explicit ControlContext(int n = 0)
      : q(n), qd(n), theta(n), thetad(n), psi_Nm(n), qdd(n), qddd(Eigen::VectorXd::Zero(n)) {}
};

}  // namespace nnm
