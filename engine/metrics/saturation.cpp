#include "engine/metrics/saturation.hpp"

namespace nnm {

void saturation_totals(const std::vector<SaturationInterval>& intervals, int n, Eigen::VectorXd& saturated_time_s,
                       Eigen::VectorXi& saturation_count) {
  saturated_time_s = Eigen::VectorXd::Zero(n);
  saturation_count = Eigen::VectorXi::Zero(n);
  for (const SaturationInterval& interval : intervals) {
    saturated_time_s(interval.joint) += interval.end_s - interval.begin_s;
    ++saturation_count(interval.joint);
  }
}

}  // namespace nnm
