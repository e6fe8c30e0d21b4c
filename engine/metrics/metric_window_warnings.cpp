#include "engine/metrics/metric_window_warnings.hpp"

#include <string>

#include "engine/common/number_text.hpp"

namespace nnm {

std::vector<InputWarning> metric_window_warnings(const MetricWindows& windows, double end_time_s) {
  std::vector<InputWarning> warnings;
  const std::string simulated = number_text(end_time_s) + " s simulated";
  if (end_time_s < windows.settle_time_s)
    warnings.push_back({"metrics.settle_time",
                        "the steady state starts at " + number_text(windows.settle_time_s) + " s, after the " +
                            simulated + ": the energy error, the distance to the mode and the palm spread are null " +
                            "(a longer duration or an earlier metrics.settle_time gives them)"});
  const std::string start = number_text(windows.power_start_s);
  const std::string window = start + " .. " + number_text(windows.power_end_s) + " s";
  if (end_time_s <= windows.power_start_s)
    warnings.push_back({"metrics.power_window",
                        "the mechanical power's window " + window + " starts after the " + simulated +
                            ": the power is null"});
  else if (end_time_s < windows.power_end_s)
    warnings.push_back({"metrics.power_window", "the mechanical power is the mean over " + start + " .. " +
                                                    number_text(end_time_s) + " s, the part of its window " + window +
                                                    " that was simulated"});
  return warnings;
}

}  // namespace nnm
