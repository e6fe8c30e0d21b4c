// The David-like arm at the study's two presets (david_arm.md): all four generators to a stated stop reason, the
// within-limits flags against the orbits, the spec's tolerances, and the study's qualitative result (the elbow-dominant
// mode several times faster than the shoulder-dominant ones, frequencies rising with sigma and with energy).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "engine/modes/equilibrium.hpp"
#include "engine/modes/linear_modes.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"
#include "support/test_constants.hpp"

namespace nnm {
namespace {

using test::kRad;

ModesRequest preset_request(const Robot& robot, const std::string& name) {
  const Preset& preset = robot.preset(name);
  ModesRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  return request;
}

class DavidArmPresets : public testing::TestWithParam<const char*> {};

TEST_P(DavidArmPresets, AllFourGeneratorsReachAStatedStop) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const ModesResult result = compute_modes(robot, preset_request(robot, GetParam()));
  ASSERT_EQ(result.generators.size(), 4u);
  ASSERT_EQ(result.linear_modes.size(), 4u);
  const ElasticArm arm = make_elastic_arm(robot, robot.preset(GetParam()).sigma_rad);
  for (const GeneratorResult& g : result.generators) {
    SCOPED_TRACE("generator " + std::to_string(g.index) + ": " + g.stop_detail);
    ASSERT_GE(g.points.size(), 10u);
    // The FSJ's deflection bound (11.8 deg at sigma = 5) or a joint limit ends every generator below 10 J, inside the
    // 50-point budget: the study's generators leave the deflection bounds too (its Fig. 3.1).
    EXPECT_TRUE(g.stop_reason == StopReason::deflection_bound || g.stop_reason == StopReason::joint_limit);
    // The first orbit is the linear mode (E = 1e-4 J): frequency within 1e-4 (hardening is ~1e-6 there).
    const LinearMode& mode = result.linear_modes[g.index - 1];
    EXPECT_NEAR(g.points.front().frequency_hz / mode.frequency_hz, 1.0, 1e-4);
    for (std::size_t i = 0; i < g.points.size(); ++i) {
      const GeneratorPoint& p = g.points[i];
      EXPECT_LT(p.residual_rad_s, 1e-9);
      EXPECT_LT(p.energy_drift, 1e-8);
      EXPECT_LT(p.fourier_fit_error_rad, 1e-9);
      // Flags against the kept orbit samples: a sample outside means the flag is false (the flag uses twice as many).
      bool inside_limits = true, inside_bounds = true;
      for (int j = 0; j < p.orbit.q_rad.cols(); ++j)
        for (int k = 0; k < 4; ++k) {
          const double q = p.orbit.q_rad(k, j), phi = result.equilibrium.theta_rad(k) - q;
          inside_limits &= q >= arm.model().bodies[k].lower && q <= arm.model().bodies[k].upper;
          inside_bounds &= phi >= arm.deflection_bounds[k].lower_rad && phi <= arm.deflection_bounds[k].upper_rad;
        }
      if (!inside_limits) {
        EXPECT_FALSE(p.within_limits);
      }
      if (!inside_bounds) {
        EXPECT_FALSE(p.within_deflection_bounds);
      }
      EXPECT_EQ(p.orbit.p_WTcp_m.cols(), p.orbit.q_rad.cols());
      // Only the last point lies beyond: it is the first one past the bound, landed within 1e-4 rad of it.
      const bool last = i + 1 == g.points.size();
      const bool crossed = g.stop_reason == StopReason::deflection_bound ? !p.within_deflection_bounds : !p.within_limits;
      EXPECT_EQ(crossed, last) << "point " << i;
      if (last && g.stop_reason == StopReason::deflection_bound) {
        EXPECT_NEAR(p.max_deflection_rad.maxCoeff(), arm.deflection_bounds[0].upper_rad, 1e-4);
      }
      if (i > 0) {
        EXPECT_GT(p.energy_J, g.points[i - 1].energy_J);
      }
    }
  }
}

TEST_P(DavidArmPresets, ElbowModeIsSeveralTimesFasterAndFrequenciesRiseWithSigma) {
  const Robot robot = load_robot(test::david_dir() / "david_arm.json");
  const Preset& preset = robot.preset(GetParam());
  std::vector<double> previous;
  for (double sigma_deg : {2.5, 5.0, 7.5}) {
    const ElasticArm arm = make_elastic_arm(robot, Eigen::VectorXd::Constant(4, sigma_deg * kRad));
    const Equilibrium eq = equilibrium_from_link(arm, preset.q_eq_rad);
    LockedMotorArm system(std::make_shared<const ElasticArm>(arm), eq.theta_rad);
    const std::vector<LinearMode> modes = linear_modes(system, eq.q_rad);
    // Independently of the solver's normalization: K v = w^2 M0 v and v^T M0 v = 1 to rounding.
    const Eigen::MatrixXd K = system.potential_hessian(eq.q_rad), M0 = system.mass_matrix(eq.q_rad);
    double elbow = 0.0, shoulder = INFINITY;
    for (const LinearMode& m : modes) {
      EXPECT_LT((K * m.shape - m.omega_rad_s * m.omega_rad_s * M0 * m.shape).norm(), 1e-9 * K.norm());
      EXPECT_NEAR(m.shape.dot(M0 * m.shape), 1.0, 1e-12);
      if (m.dominant_joint == 3) elbow = m.frequency_hz;
      if (m.dominant_joint <= 1) shoulder = std::min(shoulder, m.frequency_hz);
    }
    ASSERT_GT(elbow, 0.0);
    EXPECT_GT(elbow, 2.0 * shoulder) << "sigma " << sigma_deg;
    if (sigma_deg == 5.0) {
      // The study: about 5 Hz for candidate 1's elbow mode, about 2 Hz for candidate 2's shoulder mode (its Ch. 3;
      // the David-like arm's inertias are estimates, so "about" is +-30 %).
      if (std::string(GetParam()) == "candidate 1") {
        EXPECT_NEAR(elbow, 5.0, 1.5);
      } else {
        EXPECT_NEAR(shoulder, 2.0, 0.6);
      }
    }
    for (std::size_t k = 0; k < previous.size(); ++k) EXPECT_GT(modes[k].frequency_hz, previous[k]) << "mode " << k + 1;
    previous.clear();
    for (const LinearMode& m : modes) previous.push_back(m.frequency_hz);
  }
}

INSTANTIATE_TEST_SUITE_P(Study, DavidArmPresets, testing::Values("candidate 1", "candidate 2"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param).back() == '1' ? "Candidate1" : "Candidate2";
                         });

}  // namespace
}  // namespace nnm
