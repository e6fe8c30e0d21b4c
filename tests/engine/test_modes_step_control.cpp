// Step control by the predictor's error and continuation through branch points on the David-like arm: every generator
// of the study's presets reaches its physical end (a joint limit, a deflection bound or the energy limit) within 30
// points (a fixed growth of the step took 39 to 49).
#include <gtest/gtest.h>

#include <numbers>

#include "engine/modes/modes.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

using test::david_arm;

constexpr double kRad = std::numbers::pi / 180.0;

struct DavidSetup {
  const char* name;
  const char* preset;                    // or nullptr: sigma 0 and q_eq (-26, 9, 7.5, 60) deg
};

ModesRequest request_for(const DavidSetup& setup) {
  ModesRequest request;
  if (setup.preset) {
    request.setup.sigma_rad = david_arm().preset(setup.preset).sigma_rad;
    request.setup.q_eq_rad = david_arm().preset(setup.preset).q_eq_rad;
  } else {
    request.setup.sigma_rad = Eigen::VectorXd::Zero(4);
    request.setup.q_eq_rad = Eigen::Vector4d(-26.0, 9.0, 7.5, 60.0) * kRad;
  }
  return request;
}

bool physical_stop(StopReason reason) {
  return reason == StopReason::joint_limit || reason == StopReason::deflection_bound ||
         reason == StopReason::energy_limit || reason == StopReason::closed_curve;
}

class DavidStepControl : public testing::TestWithParam<DavidSetup> {};

TEST_P(DavidStepControl, EveryGeneratorReachesItsPhysicalEndWithin30Points) {
  ModesRequest request = request_for(GetParam());
  request.max_points = 30;
  const ModesResult result = compute_modes(david_arm(), request);
  ASSERT_EQ(result.generators.size(), 4u);
  for (const GeneratorResult& g : result.generators) {
    SCOPED_TRACE("generator " + std::to_string(g.index) + ": " + g.stop_detail);
    EXPECT_TRUE(physical_stop(g.stop_reason)) << stop_reason_name(g.stop_reason);
    for (const GeneratorPoint& p : g.points) {
      EXPECT_LT(p.residual_rad_s, 1e-9);
      EXPECT_LT(p.energy_drift, 1e-8);
    }
    std::printf("[ %s ] generator %d: %zu points, %s, E max %.4g J\n", GetParam().name, g.index, g.points.size(),
                stop_reason_name(g.stop_reason), g.points.back().energy_J);
  }
}

const auto kSetupName = [](const testing::TestParamInfo<DavidSetup>& info) { return std::string(info.param.name); };
INSTANTIATE_TEST_SUITE_P(David, DavidStepControl,
                         testing::Values(DavidSetup{"Candidate1", "candidate 1"}, DavidSetup{"Candidate2", "candidate 2"}),
                         kSetupName);
// Not met yet: at sigma 0 the 30 points reach 1.20, 1.67, 4.54 and 3.98 J (generators 3 and 4 end at 6.13 and 5.29 J).
// Longer steps (0.1 rad cap, 5 mrad target now) would need the presets' own test (at least 10 points) rechecked.
INSTANTIATE_TEST_SUITE_P(DISABLED_DavidSoft, DavidStepControl, testing::Values(DavidSetup{"Sigma0Elbow60", nullptr}),
                         kSetupName);

// Generator 2 of the soft set-up meets a branch point near 0.012 J: flagged and passed by default, the end on request.
TEST(DavidBranchPoints, FlaggedAndContinuedThroughUnlessAskedToStop) {
  ModesRequest request = request_for({"Sigma0Elbow60", nullptr});
  request.generators = {2};
  request.max_points = 30;
  const GeneratorResult through = compute_modes(david_arm(), request).generators.at(0);
  EXPECT_NE(through.stop_reason, StopReason::branch_point) << through.stop_detail;
  std::size_t first_branch = through.points.size();
  for (std::size_t i = 0; i < through.points.size() && first_branch == through.points.size(); ++i)
    if (through.points[i].branch_point) first_branch = i;
  ASSERT_LT(first_branch + 1, through.points.size()) << "a flagged branch point, and points beyond it";
  EXPECT_GT(through.points.back().energy_J, 10.0 * through.points[first_branch].energy_J);

  request.continuation.at_branch_point = BranchPointAction::stop;
  const GeneratorResult stopped = compute_modes(david_arm(), request).generators.at(0);
  EXPECT_EQ(stopped.stop_reason, StopReason::branch_point) << stopped.stop_detail;
  ASSERT_EQ(stopped.points.size(), first_branch + 1);
  EXPECT_TRUE(stopped.points.back().branch_point);
  EXPECT_EQ(stopped.points.back().energy_J, through.points[first_branch].energy_J);  // the same path up to there
}

}  // namespace
}  // namespace nnm
