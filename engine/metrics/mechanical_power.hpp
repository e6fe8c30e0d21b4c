#pragma once
// Mechanical power W (study 4.19, physics.md 5): mean over a window of sum_i |u_i theta_i'|.
#include <Eigen/Core>

namespace nnm {

// (1 / (t1 - t0)) * integral over [t0, t1] of sum_i |u_i theta_i'| dt [W], by the trapezoidal rule over the samples
// (columns of u_Nm and thetad_rad_s, times t_s ascending) that lie in the window; NaN with fewer than two.
double mean_mechanical_power(const Eigen::Ref<const Eigen::VectorXd>& t_s, const Eigen::Ref<const Eigen::MatrixXd>& u_Nm,
                             const Eigen::Ref<const Eigen::MatrixXd>& thetad_rad_s, double t0_s, double t1_s);

}  // namespace nnm
