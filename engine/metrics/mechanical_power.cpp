#include "engine/metrics/mechanical_power.hpp"

#include <limits>

namespace nnm {

double mean_mechanical_power(const Eigen::Ref<const Eigen::VectorXd>& t_s, const Eigen::Ref<const Eigen::MatrixXd>& u_Nm,
                             const Eigen::Ref<const Eigen::MatrixXd>& thetad_rad_s, double t0_s, double t1_s) {
  double integral = 0.0, first = 0.0, last = 0.0, previous_t = 0.0, previous_p = 0.0;
  int used = 0;
  for (Eigen::Index i = 0; i < t_s.size(); ++i) {
    if (t_s[i] < t0_s || t_s[i] > t1_s) continue;
    const double power = u_Nm.col(i).cwiseProduct(thetad_rad_s.col(i)).cwiseAbs().sum();
    if (used == 0) first = t_s[i];
    else integral += 0.5 * (power + previous_p) * (t_s[i] - previous_t);
    previous_t = last = t_s[i];
    previous_p = power;
    ++used;
  }
  if (used < 2) return std::numeric_limits<double>::quiet_NaN();
  return integral / (last - first);
}

}  // namespace nnm
