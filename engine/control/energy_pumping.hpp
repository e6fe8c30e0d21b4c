#pragma once
// 5. Energy Pumping (physics.md 3.5, study 4.1.2): theta_d = theta_0 + Dtheta, tracked by the motor PD, with
// Dtheta = -eps tanh(2 (E - E_d)) s(t) Dq and s(t) = tanh(Dq^T q' / v_s), Dq = (q+ - q-)/2 of the target mode.
// By (1)-(3) dE/dt = psi^T theta' - q'^T D_l q': energy enters only when the motors move with the spring torque, and
// s(t) makes them step at each turn of the motion (the study's law without it is a constant offset that pumps nothing).
#include <cmath>
#include <memory>
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/motor_pd.hpp"
#include "engine/control/strike_learning.hpp"

namespace nnm {

class EnergyPumping : public ControllerDefaults {
 public:
  // theta_0 and its static torque model (exact at theta_0, first order in Dtheta) come with the pd.
  EnergyPumping(double eps, double velocity_scale_rad2_s, double target_energy_J, Eigen::VectorXd dq_rad,
                Eigen::VectorXd theta_0_rad, StaticTorque static_torque, MotorPd pd)
      : eps_(eps), velocity_scale_rad2_s_(velocity_scale_rad2_s), target_energy_J_(target_energy_J),
        dq_rad_(std::move(dq_rad)), theta_0_rad_(std::move(theta_0_rad)), static_torque_(std::move(static_torque)),
        pd_(std::move(pd)), tau_static_at_theta_0_Nm_(static_torque_.at<double>(theta_0_rad_)),
        tau_static_per_scale_Nm_(static_torque_.dtau_dtheta_Nm_rad * dq_rad_) {}

  bool needs_energy() const { return true; }

  // With strike learning theta_0 moves by the learned offset (changed only at hits, where the integrator restarts).
  void learn_strike_point(std::shared_ptr<const StrikeLearning> learning) { learning_ = std::move(learning); }

  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) const {
    using std::tanh;
    const S modal_velocity = dq_rad_.cast<S>().dot(c.qd);
    // With strike learning E is measured from the moved equilibrium (strike_learning.hpp).
    const double rest_J = learning_ ? learning_->rest_potential_shift_J() : 0.0;
    const S scale = -eps_ * tanh(2.0 * (c.energy_J - rest_J - target_energy_J_)) *
                    tanh(modal_velocity / velocity_scale_rad2_s_);
    // The motor PD at theta_d = theta_0 + Dq scale (+ the learned offset) with the static torque, which is linear in
    // theta_d, joint by joint: the input is the only vector made.
    Eigen::VectorX<S> u(dq_rad_.size());
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      S theta_d = theta_0_rad_(i) + dq_rad_(i) * scale;
      S tau_static = tau_static_at_theta_0_Nm_(i) + tau_static_per_scale_Nm_(i) * scale;
      if (learning_) {
        theta_d += learning_->offset_rad()(i);
        tau_static += static_torque_.dtau_dtheta_Nm_rad.row(i).dot(learning_->offset_rad());
      }
      u(i) = tau_static + (pd_.kp_Nm_rad(i) * (theta_d - c.theta(i)) - pd_.kd_Nms_rad(i) * c.thetad(i));
    }
    return u;
  }

 private:
  double eps_;
  double velocity_scale_rad2_s_;
  double target_energy_J_;
  Eigen::VectorXd dq_rad_;
  Eigen::VectorXd theta_0_rad_;
  StaticTorque static_torque_;
  MotorPd pd_;
  Eigen::VectorXd tau_static_at_theta_0_Nm_;   // static_torque_ at theta_0
  Eigen::VectorXd tau_static_per_scale_Nm_;    // its change per unit scale: dtau_dtheta Dq
  std::shared_ptr<const StrikeLearning> learning_;
};

}  // namespace nnm
