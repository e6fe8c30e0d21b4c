#pragma once
// 4. Start-up on a mode (physics.md 3.4, study 4.1.1 and Fig. 4.2): from rest at the equilibrium, ESP regulation moves
// the link to the start point q* on the generator along a C^4 ramp, then holds it. The closed loop's schedule switches
// to the energy controller, with the motors returning to theta_0 by the PD.
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/esp_law.hpp"

namespace nnm {

// q_d(t) = q_from + s(t / T) (q_to - q_from) for t in [0, T], q_to after, with the degree-9 smoothstep
// s = x^5 (126 - 420 x + 540 x^2 - 315 x^3 + 70 x^4): its 1st to 4th derivatives vanish at both ends.
struct SmoothRamp {
  Eigen::VectorXd q_from_rad;
  Eigen::VectorXd q_to_rad;
  double duration_s = 1.0;
  // Column m of out (n x 5) = d^m q_d / dt^m at t, m = 0..4.
  void evaluate(double t_s, Eigen::Ref<Eigen::MatrixXd> out) const;
};

class Startup : public ControllerDefaults {
 public:
  Startup(EspModel model, const EspGains& gains, SmoothRamp ramp)
      : law_(std::move(model), gains), ramp_(std::move(ramp)), desired_(ramp_.q_from_rad.size(), 5) {}

  bool needs_link_jerk() const { return true; }

  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) {
    ramp_.evaluate(c.t_s, desired_);
    return law_.input(c, desired_);
  }

 private:
  EspLaw law_;
  SmoothRamp ramp_;
  Eigen::MatrixXd desired_;
};

}  // namespace nnm
