#pragma once
// What a controller sees at one instant; S = double, or AdScalar for the closed loop's exact Jacobian.
#include <Eigen/Core>
#include <optional>

namespace nnm {

class LinkJets;

template <class S>
struct ControlContext {
  double t_s = 0.0;                      // the controller's clock: 0 when it takes over (after a start-up)
  Eigen::VectorX<S> q, qd, theta, thetad;
  S energy_J = S(0);                     // E of physics.md (3), set for controllers that need it
  Eigen::VectorX<S> psi_Nm;              // psi(theta - q)
  Eigen::VectorX<S> qdd;                 // link acceleration q'' (set before motor_input is called)
  Eigen::VectorXd qddd;                  // link jerk q''' (values; set for controllers that need it)
  LinkJets* link_jets = nullptr;         // with the link jerk: the links' position stage in jets at (q, q', q'')

  explicit ControlContext(int n = 0)
      : q(n), qd(n), theta(n), thetad(n), psi_Nm(n), qdd(n), qddd(Eigen::VectorXd::Zero(n)) {}
};

// The controller interface's defaults, which a controller hides where it differs (resolved statically through
// std::visit, no virtual calls): motors driven by motor_input, no energy or link jerk needed, the plant's link damping.
struct ControllerDefaults {
  bool motors_locked() const { return false; }
  bool needs_energy() const { return false; }
  bool needs_link_jerk() const { return false; }
  template <class S>
  std::optional<S> link_damping(const ControlContext<S>&) const {
    return std::nullopt;
  }
  // A damping the controller sets inside its law (not the plant's), for the frames' d.
  std::optional<double> reported_link_damping_Nms_rad() const { return std::nullopt; }
};

}  // namespace nnm
