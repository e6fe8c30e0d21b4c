// The 7-DOF fixture (tests/fixtures/iiwa14_elastic.json: Drake's iiwa 14 with series-elastic linear springs): all seven
// generators to 2 J within 40 points each, to the spec's tolerances. Prints per generator its points, stop reason and
// the time per point (not asserted: the machine is shared).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

TEST(IiwaModes, SevenGeneratorsComputeToTheSpecsTolerances) {
  const Robot robot = load_robot(test::source_dir() / "tests" / "fixtures" / "iiwa14_elastic.json");
  ASSERT_EQ(robot.dof(), 7);
  const Preset& preset = robot.preset("bent");
  ModesRequest request;
  request.equilibrium.sigma_rad = preset.sigma_rad;
  request.equilibrium.q_eq_rad = preset.q_eq_rad;
  request.max_energy_J = 2.0;
  request.max_points = 40;
  request.threads = 1;  // the time per point of one core
  std::vector<double> seconds_per_generator;
  auto last = std::chrono::steady_clock::now();
  ModesCallbacks callbacks;
  callbacks.on_point = [&](int generator, const GeneratorPoint&) {
    seconds_per_generator.resize(std::max<std::size_t>(seconds_per_generator.size(), generator));
    const auto now = std::chrono::steady_clock::now();
    seconds_per_generator[generator - 1] += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  const ModesResult result = compute_modes(robot, request, callbacks);
  ASSERT_EQ(result.generators.size(), 7u);
  ASSERT_EQ(result.linear_modes.size(), 7u);
  for (const GeneratorResult& g : result.generators) {
    SCOPED_TRACE("generator " + std::to_string(g.index) + ": " + g.stop_detail);
    ASSERT_GE(g.points.size(), 2u);
    EXPECT_NE(g.stop_reason, StopReason::min_step);
    EXPECT_LE(g.points.back().energy_J, 2.0 * (1.0 + 1e-3));
    const LinearMode& mode = result.linear_modes[g.index - 1];
    EXPECT_NEAR(g.points.front().frequency_hz / mode.frequency_hz, 1.0, 1e-4);  // the seed is the linear mode
    for (const GeneratorPoint& p : g.points) {
      EXPECT_LT(p.residual_rad_s, 1e-9);
      EXPECT_LT(p.energy_drift, 1e-8);
      EXPECT_LT(p.fourier_fit_error_rad, 1e-9);
    }
    std::printf("[ iiwa ] generator %d (%.3f Hz): %zu points, %s at E = %.4g J, %.1f ms per point\n", g.index,
                mode.frequency_hz, g.points.size(), stop_reason_name(g.stop_reason), g.points.back().energy_J,
                1e3 * seconds_per_generator[g.index - 1] / static_cast<double>(g.points.size()));
  }
  std::printf("[ iiwa ] %d points in %.2f s\n", result.points, result.seconds);
}

}  // namespace
}  // namespace nnm
