#pragma once
// 6. ESP tracking of a mode (physics.md 3.6, study 4.2): the ESP law on the mode's periodic reference (Fourier, or the
// study's seamed one), whose phase 0 is the rest point q+. Along an exact mode without friction it keeps theta = theta_0.
#include <limits>
#include <optional>
#include <variant>

#include "engine/control/control_context.hpp"
#include "engine/control/esp_law.hpp"
#include "engine/control/seamed_reference.hpp"
#include "engine/modes/fourier_reference.hpp"

namespace nnm {

using EspReference = std::variant<FourierReference, SeamedReference>;

class EspTracking : public ControllerDefaults {
 public:
  EspTracking(EspModel model, const EspGains& gains, EspReference reference)
      : law_(std::move(model), gains), reference_(std::move(reference)),
        desired_(std::visit([](const auto& r) { return r.dof(); }, reference_), 5) {}

  bool needs_link_jerk() const { return true; }

  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) {
    // The reference reads the clock only: a step's Newton iterations, its Jacobian and the frame evaluation at its end
    // share one time.
    if (c.t_s != desired_t_s_) std::visit([&](const auto& r) { r.evaluate(c.t_s, 4, desired_); }, reference_);
    desired_t_s_ = c.t_s;
    return law_.input(c, desired_);
  }

  const EspReference& reference() const { return reference_; }

 private:
  EspLaw law_;
  EspReference reference_;
  Eigen::MatrixXd desired_;
  double desired_t_s_ = std::numeric_limits<double>::quiet_NaN();  // the clock desired_ was evaluated at
};

}  // namespace nnm
