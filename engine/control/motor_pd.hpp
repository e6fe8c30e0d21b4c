#pragma once
// The motor PD (physics.md 3.3): u = Kp (theta_d - theta) - Kd theta' + psi(theta_d - q_s), q_s the static link position
// for theta_d. Shared by the hold, Energy Pumping and the hold after a start-up.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/control/control_context.hpp"
#include "engine/plant/elastic_arm.hpp"

namespace nnm {

// psi(theta_d - q_s(theta_d)) = g(q_s): exact at theta_ref (where q_s = q_ref is known) and to first order around it,
// tau = tau_ref + dtau_dtheta (theta_d - theta_ref) with dtau_dtheta = Psi' (I - H^-1 Psi'), H = dg/dq + Psi' at q_ref
// (linearise psi(theta_d - q_s) = g(q_s)). Energy Pumping moves theta_d by small offsets, where this is what it needs.
struct StaticTorque {
  Eigen::VectorXd theta_ref_rad;
  Eigen::VectorXd tau_ref_Nm;
  Eigen::MatrixXd dtau_dtheta_Nm_rad;

  template <class S>
  Eigen::VectorX<S> at(const Eigen::VectorX<S>& theta_d) const {
    return tau_ref_Nm.cast<S>() + dtau_dtheta_Nm_rad.cast<S>() * (theta_d - theta_ref_rad.cast<S>());
  }
};

// The static torque about a static configuration (q_ref, theta_ref) of the arm (psi(theta_ref - q_ref) = g(q_ref)).
StaticTorque static_torque_about(const ElasticArm& arm, const Eigen::VectorXd& q_ref_rad,
                                 const Eigen::VectorXd& theta_ref_rad);

struct MotorPd {
  Eigen::VectorXd kp_Nm_rad;
  Eigen::VectorXd kd_Nms_rad;

  // u for the set point theta_d with static feed-forward tau_static.
  template <class S>
  Eigen::VectorX<S> input(const ControlContext<S>& c, const Eigen::VectorX<S>& theta_d,
                          const Eigen::VectorX<S>& tau_static) const {
    Eigen::VectorX<S> u = tau_static;
    for (Eigen::Index i = 0; i < u.size(); ++i)
      u(i) += kp_Nm_rad(i) * (theta_d(i) - c.theta(i)) - kd_Nms_rad(i) * c.thetad(i);
    return u;
  }
};

// The PD holding the motors at a fixed theta_d, with the exact static torque psi(theta_d - q_s) of that set point.
struct MotorHold {
  MotorPd pd;
  Eigen::VectorXd theta_d_rad;
  Eigen::VectorXd tau_static_Nm;

  template <class S>
  Eigen::VectorX<S> input(const ControlContext<S>& c) const {
    return pd.input<S>(c, theta_d_rad.cast<S>(), tau_static_Nm.cast<S>());
  }
};

// The gains given, or the model file's motor_pd where a vector is empty; InputError(field) for a wrong size or a
// negative gain.
MotorPd motor_pd_with_gains(const Robot& robot, const std::vector<double>& kp_Nm_rad,
                            const std::vector<double>& kd_Nms_rad, const std::string& field);

}  // namespace nnm
