// The one check of a setup (sigma and exactly one of q_eq and theta_0): each wrong field named as a request body names
// it, with its reason; and a good setup passes it and resolves to the same equilibrium from either side.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/model/setup_request.hpp"
#include "engine/modes/equilibrium.hpp"
#include "tests/support/david_arm.hpp"

namespace nnm {
namespace {

using test::david_arm;

struct Failure {
  std::string field;
  std::string reason;
};

Failure failure_of(const SetupRequest& setup) {
  try {
    validate_setup(david_arm(), setup);
  } catch (const InputError& e) {
    return {e.field(), e.reason()};
  }
  return {"(no error)", ""};
}

SetupRequest candidate_1() { return preset_setup(david_arm().preset("candidate 1")); }

void expect_failure(const SetupRequest& setup, const std::string& field, const std::string& reason_start) {
  const Failure f = failure_of(setup);
  EXPECT_EQ(f.field, field);
  EXPECT_EQ(f.reason.rfind(reason_start, 0), 0u) << f.reason;
}

TEST(SetupRequest, APresetPasses) { EXPECT_EQ(failure_of(candidate_1()).field, "(no error)"); }

TEST(SetupRequest, WrongSizesNameTheirField) {
  SetupRequest setup = candidate_1();
  setup.sigma_rad.resize(3);
  expect_failure(setup, "sigma_deg", "must have 4 entries");
  setup = candidate_1();
  setup.q_eq_rad->resize(5);
  expect_failure(setup, "q_eq_deg", "must have 4 entries");
  setup = candidate_1();
  setup.theta_rad = Eigen::VectorXd::Zero(2);
  setup.q_eq_rad.reset();
  expect_failure(setup, "theta_deg", "must have 4 entries");
}

TEST(SetupRequest, NonFiniteValuesNameTheirField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SetupRequest setup = candidate_1();
  setup.sigma_rad(1) = nan;
  expect_failure(setup, "sigma_deg", "sigma nan deg for joint");
  setup = candidate_1();
  (*setup.q_eq_rad)(2) = std::numeric_limits<double>::infinity();
  expect_failure(setup, "q_eq_deg", "must be finite");
  setup = candidate_1();
  setup.theta_rad = setup.q_eq_rad;
  setup.q_eq_rad.reset();
  (*setup.theta_rad)(0) = nan;
  expect_failure(setup, "theta_deg", "must be finite");
}

TEST(SetupRequest, ExactlyOneOfQeqAndTheta) {
  SetupRequest setup = candidate_1();
  setup.theta_rad = setup.q_eq_rad;
  expect_failure(setup, "q_eq_deg", "give exactly one of preset, q_eq_deg and theta_deg");
  setup.q_eq_rad.reset();
  setup.theta_rad.reset();
  expect_failure(setup, "q_eq_deg", "give exactly one of preset, q_eq_deg and theta_deg");
}

TEST(SetupRequest, SigmaOutsideTheElementsRange) {
  const Robot& robot = david_arm();
  const SigmaRange range = sigma_range(robot.elastic[3]);
  ASSERT_LT(range.lower_rad, range.upper_rad);  // the David-like arm's elements are adjustable
  SetupRequest setup = candidate_1();
  setup.sigma_rad(3) = range.upper_rad + 0.01;  // 0.57 deg beyond: far outside the check's 1e-12 rad slack
  expect_failure(setup, "sigma_deg", "sigma ");
  EXPECT_NE(failure_of(setup).reason.find("joint '" + robot.rigid.bodies[3].joint_name + "' is outside"),
            std::string::npos);
  setup.sigma_rad(3) = range.lower_rad - 0.01;
  expect_failure(setup, "sigma_deg", "sigma ");
}

TEST(SetupRequest, ResolvesToOneEquilibriumFromEitherSide) {
  const Robot& robot = david_arm();
  const SetupRequest link = candidate_1();
  const Equilibrium from_link = checked_equilibrium(robot, link);
  EXPECT_EQ(from_link.q_rad, *link.q_eq_rad);  // q_eq is taken as given
  SetupRequest motors{link.sigma_rad, std::nullopt, from_link.theta_rad};
  const Equilibrium from_motors = checked_equilibrium(robot, motors);
  // Newton from theta_0 stops at |dV/dq| < 1e-11 (N m) x scale, i.e. ~1e-12 rad (the bound of test_equilibrium).
  EXPECT_LT((from_motors.q_rad - from_link.q_rad).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(from_motors.theta_rad, from_link.theta_rad);
}

}  // namespace
}  // namespace nnm
