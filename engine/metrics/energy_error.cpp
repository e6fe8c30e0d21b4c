#include "engine/metrics/energy_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nnm {

EnergyErrorBand energy_error_band(const Eigen::Ref<const Eigen::VectorXd>& t_s,
                                  const Eigen::Ref<const Eigen::VectorXd>& energy_J, double target_J,
                                  double settle_time_s) {
  EnergyErrorBand band;
  double sum = 0.0, sum_sq = 0.0;
  band.min_J = std::numeric_limits<double>::infinity();
  band.max_J = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < t_s.size(); ++i) {
    if (t_s[i] < settle_time_s) continue;
    const double error = energy_J[i] - target_J;
    sum += error;
    sum_sq += error * error;
    band.min_J = std::min(band.min_J, error);
    band.max_J = std::max(band.max_J, error);
    ++band.samples;
  }
  if (band.samples == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan, 0};
  }
  band.mean_J = sum / band.samples;
  band.rms_J = std::sqrt(sum_sq / band.samples);
  return band;
}

}  // namespace nnm
