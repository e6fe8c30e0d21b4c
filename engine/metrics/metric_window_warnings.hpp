#pragma once
// What a simulation that ended before its metric windows cannot report: the metrics left null (or averaged over part
// of their window), as warnings on the fields that set the windows.
#include <vector>

#include "engine/common/warnings.hpp"
#include "engine/metrics/simulation_record.hpp"

namespace nnm {

// For a simulation whose last frame is at end_time_s: the steady state starting after it ("metrics.settle_time"),
// the power window starting after it or cut by it ("metrics.power_window"). Empty when every window was simulated.
std::vector<InputWarning> metric_window_warnings(const MetricWindows& windows, double end_time_s);

}  // namespace nnm
