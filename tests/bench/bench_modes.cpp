// Issue 3's and issue 10's benchmarks: candidate 1 of the study (sigma = 5 deg, q_eq = (-26, 9, 7.5, 79) deg), all four
// generators, 50 points each or to their deflection bound; and the 7-DOF fixture (tests/fixtures/iiwa14_elastic.json,
// its stiff, light wrist) with all seven generators to 2 J within 40 points each, and its slowest and fastest generator
// alone on one thread (issue 10: a slow generator at most 2x a fast one per point). Generators in parallel on the
// machine's cores (threads 0) or on one. Reports wall time, points and wall time per point.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/modes/modes.hpp"
#include "support/fixtures.hpp"

namespace {

void run_modes(benchmark::State& state, const std::filesystem::path& model, const std::string& preset_name,
               double max_energy_J, int max_points, int threads, std::vector<int> generators = {}) {
  const nnm::Robot robot = nnm::load_robot(model);
  const nnm::Preset& preset = robot.preset(preset_name);
  nnm::ModesRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.max_energy_J = max_energy_J;
  request.max_points = max_points;
  request.threads = threads;
  request.generators = std::move(generators);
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

std::filesystem::path iiwa_fixture() { return nnm::test::source_dir() / "tests" / "fixtures" / "iiwa14_elastic.json"; }

void BM_ModesCandidate1(benchmark::State& state) {
  run_modes(state, nnm::test::david_dir() / "david_arm.json", "candidate 1", 10.0, 50,
            static_cast<int>(state.range(0)));
}
BENCHMARK(BM_ModesCandidate1)->Arg(0)->Arg(1)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_ModesIiwa(benchmark::State& state) {
  run_modes(state, iiwa_fixture(), "bent", 2.0, 40, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_ModesIiwa)->Arg(0)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_ModesIiwaGenerator(benchmark::State& state) {
  run_modes(state, iiwa_fixture(), "bent", 2.0, 40, 1, {static_cast<int>(state.range(0))});
}
BENCHMARK(BM_ModesIiwaGenerator)->Arg(1)->Arg(7)->ArgName("generator")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
