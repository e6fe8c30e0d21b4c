#pragma once
// 3. Motor PD hold (physics.md 3.3): u = Kp (theta_d - theta) - Kd theta' + psi(theta_d - q_s), the model's friction.
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/motor_pd.hpp"

namespace nnm {

class PdHold : public ControllerDefaults {
 public:
  explicit PdHold(MotorHold hold) : hold_(std::move(hold)) {}


  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) const {
    return hold_.input<S>(c);
  }

 private:
  MotorHold hold_;
};

}  // namespace nnm
