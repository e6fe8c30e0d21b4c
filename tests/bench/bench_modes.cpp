// Issue 3's benchmark: candidate 1 of the study (sigma = 5 deg, q_eq = (-26, 9, 7.5, 79) deg), all four generators,
// 50 points each or to their deflection bound, generators in parallel on the machine's cores. Goal: under 1.5 s wall
// on a 2-core machine. Reports wall time, points and wall time per point.
#include <benchmark/benchmark.h>

#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"

namespace {

void BM_ModesCandidate1(benchmark::State& state) {
  const nnm::Robot robot = nnm::load_robot(nnm::test::david_dir() / "david_arm.json");
  const nnm::Preset& preset = robot.preset("candidate 1");
  nnm::ModesRequest request;
  request.equilibrium.sigma_rad = preset.sigma_rad;
  request.equilibrium.q_eq_rad = preset.q_eq_rad;
  request.max_points = 50;
  request.threads = static_cast<int>(state.range(0));
  int points = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const nnm::ModesResult result = nnm::compute_modes(robot, request);
    points = result.points;
    seconds += result.seconds;
  }
  state.counters["points"] = points;
  state.counters["ms_per_point"] = 1e3 * seconds / static_cast<double>(state.iterations()) / points;
}
BENCHMARK(BM_ModesCandidate1)->Arg(0)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
