#include "engine/metrics/metric_window_warnings.hpp"

#include <sstream>

namespace nnm {

std::vector<InputWarning> metric_window_warnings(const MetricWindows& windows, double end_time_s) {
  std::vector<InputWarning> warnings;
  const auto text = [](auto... parts) {
    std::ostringstream out;
    out.precision(4);
    (out << ... << parts);
    return out.str();
  };
  if (end_time_s < windows.settle_time_s)
    warnings.push_back({"metrics.settle_time",
                        text("the steady state starts at ", windows.settle_time_s, " s, after the ", end_time_s,
                             " s simulated: the energy error, the distance to the mode and the palm spread are null "
                             "(a longer duration or an earlier metrics.settle_time gives them)")});
  const std::string window = text(windows.power_start_s, " .. ", windows.power_end_s, " s");
  if (end_time_s <= windows.power_start_s)
    warnings.push_back({"metrics.power_window", text("the mechanical power's window ", window, " starts after the ",
                                                     end_time_s, " s simulated: the power is null")});
  else if (end_time_s < windows.power_end_s)
    warnings.push_back({"metrics.power_window", text("the mechanical power is the mean over ", windows.power_start_s,
                                                     " .. ", end_time_s, " s, the part of its window ", window,
                                                     " that was simulated")});
  return warnings;
}

}  // namespace nnm
