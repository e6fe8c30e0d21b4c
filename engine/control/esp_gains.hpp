#pragma once
// The gains of Elastic Structure Preserving control, shared by ESP tracking and the start-up (and their requests).

namespace nnm {

// Gains of Elastic Structure Preserving control (Keppler et al. 2018), diagonal, one value for every joint.
struct EspGains {
  double link_damping_Nms_rad = 5.0;                  // D: damping of the link error q~
  double motor_stiffness_Nm_rad = 400.0;              // K_theta
  double motor_damping_Nms_rad = 20.0;                // D_theta
  bool compensate_friction = true;                    // known D_l, D_m are part of the model (physics.md 3.6 a)
};

}  // namespace nnm
