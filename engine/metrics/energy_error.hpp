#pragma once
// Energy error E - E_d over time and its steady-state band after a settling time (physics.md 5).
#include <Eigen/Core>

namespace nnm {

struct EnergyErrorBand {
  double mean_J = 0.0;
  double rms_J = 0.0;
  double min_J = 0.0;
  double max_J = 0.0;
  int samples = 0;                     // samples with t >= settle time; the other fields are NaN when 0
};

// Statistics of energy_J - target_J over the samples with t_s >= settle_time_s.
EnergyErrorBand energy_error_band(const Eigen::Ref<const Eigen::VectorXd>& t_s,
                                  const Eigen::Ref<const Eigen::VectorXd>& energy_J, double target_J,
                                  double settle_time_s);

}  // namespace nnm
