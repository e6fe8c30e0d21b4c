// Issue 11's benchmark: the study's question on the David-like arm (examples/design_david_arm.json): 2 Hz and a
// vertical palm stroke at 0.5 J, sigma per joint in 0..10 deg and q_eq in a box around candidates 1 and 2 (8 free
// variables), 256 samples, 3 polished. Goal: at most 60 s wall on a 2-core machine. Reports the continuations made
// and the best score.
#include <benchmark/benchmark.h>

#include <numbers>

#include "engine/design/design.hpp"
#include "support/fixtures.hpp"

namespace {

constexpr double kRad = std::numbers::pi / 180.0;

nnm::DesignSpec study_question(int threads) {
  nnm::DesignSpec spec;
  spec.space.sigma_rad.assign(4, {0.0, 10.0 * kRad});
  spec.space.equilibrium_rad = {{-35 * kRad, -20 * kRad}, {0.0, 15 * kRad}, {-15 * kRad, 15 * kRad}, {70 * kRad, 110 * kRad}};
  spec.target.energy_J = 0.5;
  spec.target.frequency_hz = 2.0;
  spec.target.palm_direction_W = Eigen::Vector3d::UnitZ();
  spec.samples = 256;
  spec.refine = 3;
  spec.threads = threads;
  return spec;
}

void BM_DesignStudyQuestion(benchmark::State& state) {
  const nnm::Robot robot = nnm::load_robot(nnm::test::david_dir() / "david_arm.json");
  const nnm::DesignSpec spec = study_question(static_cast<int>(state.range(0)));
  int evaluations = 0;
  double best_score = 0.0;
  for (auto _ : state) {
    const nnm::DesignResult result = nnm::run_design(robot, spec);
    evaluations = result.evaluations;
    best_score = result.candidates.empty() ? -1.0 : result.candidates.front().mode->score;
  }
  state.counters["continuations"] = evaluations;
  state.counters["best_score"] = best_score;
}
BENCHMARK(BM_DesignStudyQuestion)->Arg(0)->ArgName("threads")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
