// The comparison's duration leaves a power window after the settle time, and the window the runs use (and the result
// names) ends at the duration when that comes first.
#include <gtest/gtest.h>

#include "engine/common/errors.hpp"
#include "engine/sim/compare.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

ComparisonRequest candidate_2_mode_1(double duration_s) {
  const Preset& preset = test::david_arm().preset("candidate 2");
  ComparisonRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.target = {1, 0.5};
  request.duration_s = duration_s;
  return request;
}

std::string refused_field(double duration_s) {
  try {
    check_comparison(test::david_arm(), candidate_2_mode_1(duration_s));
  } catch (const InputError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(CompareWindow, ADurationThatLeavesLessThanTheMinimumWindowIsRefusedNamingDuration) {
  EXPECT_EQ(refused_field(3.0), "duration");    // before the 5 s settle time: no steady state at all
  EXPECT_EQ(refused_field(5.001), "duration");  // 1 ms of power
  EXPECT_EQ(refused_field(5.0 + kMinComparisonWindowS), "(accepted)");
  EXPECT_EQ(refused_field(10.0), "(accepted)");
}

TEST(CompareWindow, ThePowerWindowEndsAtTheDurationWhenThatComesFirst) {
  const MetricWindows short_run = comparison_windows(candidate_2_mode_1(7.0));
  EXPECT_EQ(short_run.power_start_s, 5.0);
  EXPECT_EQ(short_run.power_end_s, 7.0);
  EXPECT_EQ(comparison_windows(candidate_2_mode_1(20.0)).power_end_s, 10.0);  // the default window, whole
}

}  // namespace
}  // namespace nnm
