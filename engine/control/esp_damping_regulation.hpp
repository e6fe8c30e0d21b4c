#pragma once
// 8. ESP with energy-regulating damping (the study's hybrid of 5.2): ESP regulation with q_d fixed at the equilibrium
// q_eq, whose link damping D follows the link-damping law of controller 2, D = K_E tanh(2 (E - E_d)): the motors, not
// a link-side device, then remove (D > 0) or inject (D < 0) energy along the motion. D counts as constant over the
// instant in ESP's derivatives (tau_c'' leaves out D' and D''; E changes slowly against the motion).
#include <cmath>
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/esp_law.hpp"

namespace nnm {

class EspDampingRegulation : public ControllerDefaults {
 public:
  EspDampingRegulation(EspModel model, const EspGains& gains, double gain_K_E_Nms_rad, double target_energy_J,
                       const Eigen::VectorXd& q_eq_rad)
      : law_(std::move(model), gains),
        gain_K_E_Nms_rad_(gain_K_E_Nms_rad),
        target_energy_J_(target_energy_J),
        desired_(Eigen::MatrixXd::Zero(q_eq_rad.size(), 5)) {
    desired_.col(0) = q_eq_rad;
  }

  bool needs_energy() const { return true; }
  bool needs_link_jerk() const { return true; }
  std::optional<double> reported_link_damping_Nms_rad() const { return damping_Nms_rad_; }

  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) {
    damping_Nms_rad_ = gain_K_E_Nms_rad_ * std::tanh(2.0 * (energy_value(c.energy_J) - target_energy_J_));
    law_.set_link_damping(damping_Nms_rad_);
    return law_.input(c, desired_);
  }

 private:
  static double energy_value(double energy_J) { return energy_J; }
  static double energy_value(const AdScalar& energy_J) { return energy_J.value(); }

  EspLaw law_;
  double gain_K_E_Nms_rad_;
  double target_energy_J_;
  Eigen::MatrixXd desired_;          // q_d = q_eq and its vanishing derivatives
  double damping_Nms_rad_ = 0.0;     // D at the last input
};

}  // namespace nnm
