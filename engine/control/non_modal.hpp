#pragma once
// 7. Non-modal baseline (physics.md 3.7): the mode's turning points and period tracked as a sinusoid per joint,
// q_r(t) = (q+ + q-)/2 + (q+ - q-)/2 cos(2 pi t / T), ignoring the mode. Rigid inverse dynamics through psi^-1 gives the
// motor trajectory theta_d = q_r + psi^-1(M q_r'' + C q_r' + g + D_l q_r'), tracked by the motor PD with feed-forward
// u = psi(theta_d - q_r) + B theta_d'' + D_m theta_d' + Kp (theta_d - theta) + Kd (theta_d' - theta').
#include <optional>

#include "engine/control/control_context.hpp"
#include "engine/control/motor_pd.hpp"
#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/plant/elastic_arm.hpp"

namespace nnm {

// The baseline's motor trajectory and feed-forward at one time.
struct NonModalReference {
  Eigen::VectorXd q_r_rad, theta_d_rad, theta_d_d1_rad_s, feedforward_Nm;
};

class NonModal : public ControllerDefaults {
 public:
  NonModal(const ElasticArm* arm, Eigen::VectorXd q_plus_rad, Eigen::VectorXd q_minus_rad, double period_s, MotorPd pd,
           Eigen::VectorXd motor_inertia_kgm2, Eigen::VectorXd motor_friction_Nms_rad,
           Eigen::VectorXd link_friction_Nms_rad);


  template <class S>
  Eigen::VectorX<S> motor_input(const ControlContext<S>& c) {
    const NonModalReference& r = reference(c.t_s);
    Eigen::VectorX<S> u(r.feedforward_Nm.size());
    for (Eigen::Index i = 0; i < u.size(); ++i)
      u(i) = r.feedforward_Nm(i) + pd_.kp_Nm_rad(i) * (r.theta_d_rad(i) - c.theta(i)) +
             pd_.kd_Nms_rad(i) * (r.theta_d_d1_rad_s(i) - c.thetad(i));
    return u;
  }

  // The reference at t (valid until the next call).
  const NonModalReference& reference(double t_s);

 private:
  const ElasticArm* arm_;
  Eigen::VectorXd centre_rad_, amplitude_rad_;
  double omega_rad_s_;
  MotorPd pd_;
  Eigen::VectorXd motor_inertia_kgm2_, motor_friction_Nms_rad_, link_friction_Nms_rad_;
  DataTpl<TimeJet2> jet_data_;
  Eigen::VectorX<TimeJet2> q_jet_, v_jet_, a_jet_;
  NonModalReference reference_;
};

}  // namespace nnm
