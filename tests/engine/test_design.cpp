// Mode design (issue 11) on the David-like arm: a planted target is found and re-checked the way `nnm modes` computes
// it (through the modes JSON reader), the result is the same on one thread and two, an unreachable energy gives a
// result that says so, and bad specs are refused naming their field; a grid sweep has its size, its ends and its
// indices, and continues every point.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/common/errors.hpp"
#include "engine/design/design.hpp"
#include "engine/design/design_evaluation.hpp"
#include "engine/design/design_polish.hpp"
#include "engine/design/design_space.hpp"
#include "server/api/design_json.hpp"
#include "server/api/modes_json.hpp"
#include "support/david_arm.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kRad;

// The palm stroke direction of a generator's last point (from q+ to q-) and its frequency.
struct PalmMode {
  double frequency_hz;
  Eigen::Vector3d direction_W;
};

PalmMode last_point(const ModesResult& modes) {
  const GeneratorPoint& p = modes.generators.front().points.back();
  const Eigen::MatrixXd& palm = p.orbit.p_WTcp_m;
  return {p.frequency_hz, (palm.col(palm.cols() - 1) - palm.col(0)).normalized()};
}

double angle_deg_sign_ignored(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) / kRad;
}

// A per-joint sigma in no preset and an equilibrium between the study's candidates.
DesignSetup planted_setup() {
  DesignSetup setup;
  setup.request.sigma_rad = kRad * Eigen::Vector4d(3.0, 7.0, 4.0, 6.0);
  setup.request.q_eq_rad = kRad * Eigen::Vector4d(-28.0, 8.0, 2.0, 90.0);
  return setup;
}

DesignInterval range_deg(double lower, double upper) { return {lower * kRad, upper * kRad}; }
DesignInterval fixed_rad(double x) { return {x, x}; }

// Around the planted setup, not centred on it: sigma of the shoulders and the two distal angles free.
DesignSpec planted_spec(const DesignSetup& planted, double energy_J, const PalmMode& mode) {
  DesignSpec spec;
  spec.space.sigma_rad = {range_deg(1.5, 5.5), range_deg(5.0, 10.0), fixed_rad(planted.request.sigma_rad(2)),
                          fixed_rad(planted.request.sigma_rad(3))};
  const Eigen::VectorXd& q_eq_rad = *planted.request.q_eq_rad;
  spec.space.equilibrium_rad = {fixed_rad(q_eq_rad(0)), fixed_rad(q_eq_rad(1)), range_deg(-3.0, 5.0),
                                range_deg(85.0, 100.0)};
  spec.target.energy_J = energy_J;
  spec.target.frequency_hz = mode.frequency_hz;
  spec.target.palm_direction_W = mode.direction_W;
  spec.samples = 16;
  spec.continued = 6;
  spec.refine = 1;
  spec.polish_evaluations = 40;
  return spec;
}

TEST(Design, FindsAPlantedTargetThatNnmModesConfirms) {
  const Robot& robot = test::david_arm();
  const DesignSetup planted = planted_setup();
  const double energy_J = 0.1;
  const int generator = 1;
  const PalmMode target = last_point(compute_modes(robot, design_modes_request(planted, generator, energy_J)));
  const DesignResult result = run_design(robot, planted_spec(planted, energy_J, target));
  ASSERT_FALSE(result.candidates.empty()) << result.failure;
  const DesignSample& best = result.candidates.front();
  const DesignEvaluation& mode = best.mode.value();
  EXPECT_NEAR(mode.frequency_hz / target.frequency_hz, 1.0, 0.01);
  EXPECT_LT(mode.direction_error_deg, 3.0);
  EXPECT_LT(std::abs(mode.energy_J / energy_J - 1.0), 1e-3);  // the generator's energy event lands within 1e-3

  // `nnm modes` at the candidate's setup, from the candidate's JSON (degrees) through the modes request reader.
  const nlohmann::json candidate = api::design_candidate_to_json(best);
  const nlohmann::json body = {{"sigma_deg", candidate["sigma_deg"]}, {"q_eq_deg", candidate["q_eq_deg"]},
                               {"generators", {candidate["generator"]}}, {"max_energy", energy_J}};
  const ModesResult recheck = compute_modes(robot, api::modes_request_from_json(body, robot));
  ASSERT_EQ(recheck.generators.front().stop_reason, StopReason::energy_limit);
  const PalmMode again = last_point(recheck);
  // The same code at the same setup up to a degree/radian round trip of the inputs: the same orbit to far below the
  // shooting tolerance's effect on the frequency.
  EXPECT_NEAR(again.frequency_hz, mode.frequency_hz, 1e-8 * mode.frequency_hz);
  EXPECT_LT(angle_deg_sign_ignored(again.direction_W, mode.palm_direction_W), 1e-6);
  EXPECT_NEAR(again.frequency_hz / target.frequency_hz, 1.0, 0.01);
  EXPECT_LT(angle_deg_sign_ignored(again.direction_W, target.direction_W), 3.0);
  EXPECT_EQ(recheck.equilibrium.theta_rad.size(), 4);
  EXPECT_LT((recheck.equilibrium.theta_rad - best.setup.equilibrium->theta_rad).cwiseAbs().maxCoeff(), 1e-9);
}

// A cheap design: few samples, a short polish, a small energy.
DesignSpec small_spec() {
  const DesignSetup planted = planted_setup();
  DesignSpec spec = planted_spec(planted, 0.02, {1.0, Eigen::Vector3d::UnitZ()});
  spec.samples = 6;
  spec.continued = 3;
  spec.polish_evaluations = 6;
  return spec;
}

TEST(Design, SameResultOnOneThreadAndTwo) {
  DesignSpec spec = small_spec();
  spec.threads = 1;
  const DesignResult one = run_design(test::david_arm(), spec);
  spec.threads = 2;
  const DesignResult two = run_design(test::david_arm(), spec);
  ASSERT_EQ(one.samples.size(), two.samples.size());
  ASSERT_EQ(one.candidates.size(), two.candidates.size());
  ASSERT_FALSE(one.candidates.empty());
  for (std::size_t i = 0; i < one.candidates.size(); ++i) {
    EXPECT_EQ(one.candidates[i].index, two.candidates[i].index);
    EXPECT_EQ(one.candidates[i].mode->score, two.candidates[i].mode->score);  // bitwise: the same computation
    EXPECT_EQ(one.candidates[i].setup.request.sigma_rad, two.candidates[i].setup.request.sigma_rad);
  }
  EXPECT_EQ(one.evaluations, two.evaluations);
  // Best first.
  for (std::size_t i = 1; i < one.candidates.size(); ++i)
    EXPECT_LE(one.candidates[i - 1].mode->score, one.candidates[i].mode->score);
}

// The probes (made ahead, at once) are the polish's own first evaluations whatever their scores: a dry run's points
// are the ones the real run asks for, so a run handed its probes gives bit for bit the evaluations it would make.
TEST(DesignPolish, ProbesAreTheRunsFirstEvaluations) {
  const Robot& robot = test::david_arm();
  DesignSpec spec = small_spec();
  spec.polish_evaluations = 12;  // beyond BOBYQA's 2 d + 1 = 9 initial points, so that the run goes on by itself
  const DesignVariables variables(spec.space);
  DesignSample start;
  start.setup = variables.setup_at(Eigen::VectorXd::Constant(variables.count(), 0.5));
  start.mode = DesignEvaluation{};
  start.mode->generator = 1;
  const std::vector<Eigen::VectorXd> points = polish_probe_points(spec, variables, start);
  ASSERT_EQ(points.size(), 9u);
  std::vector<DesignSample> probes;
  for (int k = 0; k < 9; ++k) probes.push_back(polish_probe(robot, spec, variables, start, 100, k, nullptr));
  const std::vector<DesignSample> alone = polish(robot, spec, variables, start, 100, {}, nullptr, nullptr);
  int reported = 0;
  const std::vector<DesignSample> probed =
      polish(robot, spec, variables, start, 100, probes, [&](const DesignSample&) { ++reported; }, nullptr);
  ASSERT_EQ(alone.size(), 12u);
  ASSERT_EQ(probed.size(), alone.size());
  EXPECT_EQ(reported, 3);  // only the evaluations after the probes are made (and reported) by the run itself
  for (std::size_t k = 0; k < alone.size(); ++k) {
    SCOPED_TRACE("evaluation " + std::to_string(k));
    EXPECT_EQ(probed[k].index, 100 + static_cast<int>(k));
    EXPECT_EQ(probed[k].index, alone[k].index);
    EXPECT_EQ(probed[k].setup.request.sigma_rad, alone[k].setup.request.sigma_rad);  // bitwise: the same points
    EXPECT_EQ(probed[k].setup.request.q_eq_rad, alone[k].setup.request.q_eq_rad);
    ASSERT_EQ(probed[k].mode.has_value(), alone[k].mode.has_value());
    if (alone[k].mode) {
      EXPECT_EQ(probed[k].mode->score, alone[k].mode->score);
    }
    if (k < probes.size()) {
      EXPECT_EQ(probes[k].setup.request.sigma_rad, alone[k].setup.request.sigma_rad);
    }
  }
}

TEST(Design, UnreachableEnergyGivesAResultThatSaysSo) {
  DesignSpec spec = small_spec();
  spec.target.energy_J = 500.0;  // far beyond the FSJ's deflection bounds and the joint limits
  spec.samples = 2;
  spec.continued = 2;
  const DesignResult result = run_design(test::david_arm(), spec);
  EXPECT_TRUE(result.candidates.empty());
  EXPECT_NE(result.failure.find("no evaluated setup reaches the target energy"), std::string::npos) << result.failure;
  EXPECT_EQ(result.evaluations, 2);
  for (const DesignSample& s : result.samples) EXPECT_FALSE(s.mode.has_value());
}

void expect_refused(const DesignSpec& spec, const std::string& field, const std::string& reason_part) {
  try {
    validate_design_spec(test::david_arm(), spec);
    ADD_FAILURE() << "accepted; expected an error on " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
  }
}

TEST(Design, BadSpecsAreRefusedNamingTheField) {
  DesignSpec spec = small_spec();
  spec.space.sigma_rad[0] = range_deg(5.0, 4.0);
  expect_refused(spec, "sigma_deg[0]", "empty range");
  spec = small_spec();
  spec.space.sigma_rad[1] = range_deg(5.0, 12.0);  // the FSJ's sigma_max is 10 deg
  expect_refused(spec, "sigma_deg[1]", "outside the sigma range");
  spec = small_spec();
  spec.space.equilibrium_rad[3] = range_deg(85.0, 400.0);
  expect_refused(spec, "q_eq_deg[3]", "outside the limits");
  spec = small_spec();
  spec.target.palm_direction_W = Eigen::Vector3d::Zero();
  expect_refused(spec, "target.palm_direction", "non-zero");
  spec = small_spec();
  spec.target.energy_J = 0.0;
  expect_refused(spec, "target.energy", "positive");
  spec.target.energy_J = 1e-9;  // below kMinModeEnergyJ
  expect_refused(spec, "target.energy", "at least 1e-08 J");
  spec = small_spec();
  spec.target.generators = {5};
  expect_refused(spec, "target.generators[0]", "does not exist");
}

TEST(Design, DirectionErrorOfAHugeOrTinyTargetDirectionIsItsAngle) {
  // A palm along x judged against target directions along (1, 1, 0): 45 deg exactly, whatever the target's scale
  // (a plain norm overflows at 1e200 and underflows at 1e-200; tolerance: a few ulps through acos).
  for (const double scale : {1e-200, 1.0, 1e200, 1e308}) {
    DesignTarget target;
    target.palm_direction_W = Eigen::Vector3d(scale, scale, 0.0);
    DesignEvaluation e;
    e.stroke_m = 0.1;
    e.palm_direction_W = Eigen::Vector3d::UnitX();
    judge(target, e);
    EXPECT_NEAR(e.direction_error_deg, 45.0, 1e-12) << "scale " << scale;
  }
}

TEST(DesignGrid, HasItsSizeItsEndsAndTheLastVariableRunningFastest) {
  std::vector<std::vector<int>> index;
  const std::vector<Eigen::VectorXd> points = grid_sample({3, 2}, index);
  ASSERT_EQ(points.size(), 6u);
  ASSERT_EQ(index.size(), 6u);
  const std::vector<std::vector<int>> expected_index = {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}, {2, 1}};
  EXPECT_EQ(index, expected_index);
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(points[k](0), index[k][0] / 2.0);  // exact: i / (n - 1) of small integers
    EXPECT_EQ(points[k](1), index[k][1] / 1.0);
  }
  // The unit ends map to the range's ends exactly (a sweep includes its bounds).
  DesignSpace space = small_spec().space;
  const DesignVariables variables(space);
  ASSERT_EQ(variables.count(), 4);
  const DesignSetup upper = variables.setup_at(Eigen::Vector4d::Ones());
  const DesignSetup lower = variables.setup_at(Eigen::Vector4d::Zero());
  EXPECT_EQ(upper.request.sigma_rad(0), space.sigma_rad[0].upper);
  EXPECT_EQ(lower.request.sigma_rad(0), space.sigma_rad[0].lower);
  EXPECT_EQ((*upper.request.q_eq_rad)(3), space.equilibrium_rad[3].upper);
  EXPECT_EQ((*lower.request.q_eq_rad)(2), space.equilibrium_rad[2].lower);
}

// A sweep over one variable: the elbow angle of the planted setup, every other variable fixed.
DesignSpec grid_spec(int points) {
  DesignSpec spec = small_spec();
  const DesignSetup planted = planted_setup();
  for (int i = 0; i < 4; ++i) spec.space.sigma_rad[i] = fixed_rad(planted.request.sigma_rad(i));
  spec.space.equilibrium_rad[2] = fixed_rad((*planted.request.q_eq_rad)(2));
  spec.target.generators = {1};
  spec.grid = {points};
  return spec;
}

TEST(DesignGrid, ContinuesEveryPointAndRanksThemByScore) {
  const DesignSpec spec = grid_spec(3);
  const DesignResult result = run_design(test::david_arm(), spec);
  ASSERT_EQ(result.samples.size(), 3u);
  EXPECT_EQ(result.evaluations, 3);
  for (int i = 0; i < 3; ++i) {
    const DesignSample& s = result.samples[i];
    EXPECT_EQ(s.index, i);
    EXPECT_EQ(s.grid_index, std::vector<int>{i});
    EXPECT_TRUE(s.continued);
    EXPECT_NEAR((*s.setup.request.q_eq_rad)(3), spec.space.equilibrium_rad[3].lower +
                                       0.5 * i * (spec.space.equilibrium_rad[3].upper - spec.space.equilibrium_rad[3].lower), 1e-15)
        << "i = " << i;
  }
  ASSERT_EQ(result.candidates.size(), 3u) << result.failure;
  for (std::size_t i = 1; i < result.candidates.size(); ++i)
    EXPECT_LE(result.candidates[i - 1].mode->score, result.candidates[i].mode->score);
}

TEST(DesignGrid, BadGridsAreRefusedNamingTheField) {
  expect_refused(grid_spec(1), "grid[0]", "2..64");
  expect_refused(grid_spec(65), "grid[0]", "2..64");
  DesignSpec spec = grid_spec(3);
  spec.grid = {3, 3};
  expect_refused(spec, "grid", "1 ranged variables");
  spec.grid = {3, 3, 3};
  expect_refused(spec, "grid", "one or two");
  spec = small_spec();  // four ranged variables
  spec.grid = {2};
  expect_refused(spec, "grid", "4 ranged variables");
}

}  // namespace
}  // namespace nnm
