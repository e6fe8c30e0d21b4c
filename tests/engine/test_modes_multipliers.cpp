// Every point's Floquet multipliers, from the Magnus monodromy at the shooter's tolerances, against DOP853's
// variational columns at 1e-12 on the same converged orbit: candidate 1 of the study (four generators, 42 points) and
// the iiwa fixture (seven generators to 2 J, its stiff, light wrist). Within 1e-9, a tenth of what the stability
// threshold (1e-6) and the branch test's phases need.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "engine/modes/brake_orbit_shooter.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/locked_motor_arm.hpp"
#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"
#include "support/reference_monodromy.hpp"

namespace nnm {
namespace {

struct MultiplierCase {
  std::string label;
  std::filesystem::path model;
  std::string preset;
  double max_energy_J;
  int max_points;
};

void PrintTo(const MultiplierCase& c, std::ostream* os) { *os << c.label; }

class ModesMultipliers : public ::testing::TestWithParam<MultiplierCase> {};

TEST_P(ModesMultipliers, AgreeWithDop853sColumnsAtEveryPoint) {
  const MultiplierCase& c = GetParam();
  const Robot robot = load_robot(c.model);
  const Preset& preset = robot.preset(c.preset);
  ModesRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.max_energy_J = c.max_energy_J;
  request.max_points = c.max_points;
  const ModesResult result = compute_modes(robot, request);
  // The locked-motor system the generators were traced on, with the motors where the result's equilibrium put them.
  const Equilibrium& eq = result.equilibrium;
  LockedMotorArm system{std::make_shared<const ElasticArm>(make_elastic_arm(robot, preset.sigma_rad)), eq.theta_rad};
  BrakeOrbitShooter shooter(system, eq.q_rad, ContinuationOptions().rtol);
  double worst = 0.0;
  int points = 0;
  for (const GeneratorResult& g : result.generators) {
    for (const GeneratorPoint& p : g.points) {
      SCOPED_TRACE("generator " + std::to_string(g.index) + " at E = " + std::to_string(p.energy_J) + " J");
      const double tau_s = 0.5 * p.period_s;
      long steps = 0;
      const Eigen::MatrixXd reference = test::dop853_monodromy(system, eq.q_rad, p.q_plus_rad, tau_s, 1e-12, steps);
      const BrakeOrbitShot& shot = shooter.shoot(p.q_plus_rad, tau_s, 1, ShotSensitivities::full);
      const double deviation = test::multiplier_deviation(test::nontrivial_multipliers(shot.flow_jacobian),
                                                          test::nontrivial_multipliers(reference));
      EXPECT_LT(deviation, 1e-9);
      worst = std::max(worst, deviation);
      ++points;
    }
  }
  std::printf("[ multipliers ] %s: %d points, within %.1e of DOP853's columns at 1e-12\n", c.label.c_str(), points,
              worst);
}

INSTANTIATE_TEST_SUITE_P(
    Arms, ModesMultipliers,
    ::testing::Values(MultiplierCase{"candidate_1", test::david_dir() / "david_arm.json", "candidate 1", 10.0, 50},
                      MultiplierCase{"iiwa", test::source_dir() / "tests" / "fixtures" / "iiwa14_elastic.json", "bent",
                                     2.0, 40}),
    [](const ::testing::TestParamInfo<MultiplierCase>& info) { return info.param.label; });

}  // namespace
}  // namespace nnm
