// Step control by the predictor's error and continuation through branch points on the David-like arm: every generator
// of the study's presets and of the soft set-up reaches its physical end (a joint limit, a deflection bound, the energy
// limit or its closure) within 30 points, on the curve a run with short steps traces. A fixed growth of the step took
// 39 to 49 points on the presets; at sigma 0 75 and 81 for generators 3 and 4, the first step control 52, 46, 38, 32.
#include <gtest/gtest.h>

#include "engine/modes/modes.hpp"
#include "support/david_arm.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::david_arm;

using test::kRad;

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

// No branch jump: the long steps end where steps of at most 0.02 rad (15x shorter than the default cap, 1.6 to 5 times
// the points) end, for the same reason. A jump to another generator shows as another end: with the turn guard alone
// (90 deg, no arc test) generator 2 of the soft set-up ended on generator 3's bound at 6.13 J (steps up to 2.5x the
// amplitude) and generator 1 closed at 0.305 J instead of 0.328 J (steps aiming at 1e-2 rad). The end energies may
// differ by the landing window (the stop orbit is within 1e-4 rad past its bound, 1e-3 in relative energy below the
// limit): measured at most 8e-4 relative (generator 3 of the soft set-up, 6.134 against 6.139 J, whose deflection grows
// slowly there), so 2e-3 is asserted.
TEST_P(DavidStepControl, LongStepsEndWhereShortStepsEnd) {
  ModesRequest request = request_for(GetParam());
  request.max_points = 30;
  const ModesResult long_steps = compute_modes(david_arm(), request);
  request.max_points = 400;
  request.continuation.max_step_rad = 0.02;
  const ModesResult short_steps = compute_modes(david_arm(), request);
  ASSERT_EQ(long_steps.generators.size(), short_steps.generators.size());
  for (std::size_t k = 0; k < long_steps.generators.size(); ++k) {
    const GeneratorResult &a = long_steps.generators[k], &b = short_steps.generators[k];
    SCOPED_TRACE("generator " + std::to_string(a.index) + ": " + a.stop_detail + " / " + b.stop_detail);
    EXPECT_EQ(a.stop_reason, b.stop_reason);
    EXPECT_NEAR(a.points.back().energy_J / b.points.back().energy_J, 1.0, 2e-3);
  }
}

const auto kSetupName = [](const testing::TestParamInfo<DavidSetup>& info) { return std::string(info.param.name); };
INSTANTIATE_TEST_SUITE_P(David, DavidStepControl,
                         testing::Values(DavidSetup{"Candidate1", "candidate 1"}, DavidSetup{"Candidate2", "candidate 2"}),
                         kSetupName);
// Generator 1 folds at 1.54 J and closes at 0.328 J, 2 to 4 end on their deflection bounds at 8.88, 6.13 and 5.29 J.
INSTANTIATE_TEST_SUITE_P(DavidSoft, DavidStepControl, testing::Values(DavidSetup{"Sigma0Elbow60", nullptr}),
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
