#pragma once
// Motor saturation (issue 14): per joint, how long and how often the input sat at its torque limit.
#include <Eigen/Core>
#include <vector>

#include "engine/metrics/simulation_record.hpp"

namespace nnm {

// Per joint of n: the summed length [s] and the number of the intervals (each begin <= end).
void saturation_totals(const std::vector<SaturationInterval>& intervals, int n, Eigen::VectorXd& saturated_time_s,
                       Eigen::VectorXi& saturation_count);

}  // namespace nnm
