#pragma once
// 2. Link-side damping energy regulation (physics.md 3.2, study 4.1.1): D_l = d I with d = K_E tanh(2 (E - E_d)).
// A SIMULATION-ONLY device: no real actuator can set the link-side damping.
#include <cmath>
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/motor_pd.hpp"

namespace nnm {

class LinkDampingRegulation : public ControllerDefaults {
 public:
  // hold = nullopt locks the motors at theta_0 exactly.
  LinkDampingRegulation(double gain_K_E_Nms_rad, double target_energy_J, std::optional<MotorHold> hold)
      : gain_K_E_Nms_rad_(gain_K_E_Nms_rad), target_energy_J_(target_energy_J), hold_(std::move(hold)) {}

  bool motors_locked() const { return !hold_; }
  bool needs_energy() const { return true; }

  template <class S>
  std::optional<S> link_damping(const ControlContext<S>& c) const {
    using std::tanh;
    return S(gain_K_E_Nms_rad_ * tanh(2.0 * (c.energy_J - target_energy_J_)));
  }
  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) const {
    return hold_ ? hold_->input<S>(c) : Eigen::VectorX<S>(c.psi_Nm);
  }

 private:
  double gain_K_E_Nms_rad_;
  double target_energy_J_;
  std::optional<MotorHold> hold_;
};

}  // namespace nnm
