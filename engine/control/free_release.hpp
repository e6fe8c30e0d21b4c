#pragma once
// 1. Free release with link-side damping (physics.md 3.1, study 3.3): D_l = d I, motors held at theta_0.
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/motor_pd.hpp"

namespace nnm {

class FreeRelease : public ControllerDefaults {
 public:
  // d > 0 dissipates, d < 0 injects energy; hold = nullopt locks the motors at theta_0 exactly.
  FreeRelease(double link_damping_Nms_rad, std::optional<MotorHold> hold)
      : link_damping_Nms_rad_(link_damping_Nms_rad), hold_(std::move(hold)) {}

  bool motors_locked() const { return !hold_; }

  template <class S>
  std::optional<S> link_damping(const ControlContext<S>&) const {
    return S(link_damping_Nms_rad_);
  }
  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) const {
    return hold_ ? hold_->input<S>(c) : Eigen::VectorX<S>(c.psi_Nm);
  }

 private:
  double link_damping_Nms_rad_;
  std::optional<MotorHold> hold_;
};

}  // namespace nnm
