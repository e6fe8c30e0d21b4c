// The simulation's integrator against its peer (issue 10): 10 s of the David-like arm's Energy Pumping loop (candidate
// 2, from its lowest mode at 2 J) at the simulation's default tolerances (rtol 1e-6, atol 1e-7, steps <= 10 ms), by
// this project's BDF (engine/ode, what run_scenario uses) and by CVODE's BDF (Debian's libsundials, built at -O0), on
// the same right-hand side and Jacobian, without frames or roots. Counters: steps, rhs (right-hand sides), and the
// end state's distance from CVODE at 1e-11 / 1e-13 ("error", rad and rad/s).
#include <benchmark/benchmark.h>

#include "support/closed_loop_runs.hpp"

namespace {

constexpr double kDuration_s = 10.0;

const nnm::test::EnergyPumpingLoopRuns& runs() {
  static const nnm::test::EnergyPumpingLoopRuns instance;
  return instance;
}

const Eigen::VectorXd& reference_end() {
  static const Eigen::VectorXd x = runs().cvode(kDuration_s, 1e-11, 1e-13).x_end;
  return x;
}

template <class Run>
void integrate(benchmark::State& state, Run run) {
  const Eigen::VectorXd& reference = reference_end();
  nnm::test::LoopRun last;
  for (auto _ : state) {
    last = run();
    benchmark::DoNotOptimize(last.x_end.data());
  }
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rhs"] = static_cast<double>(last.rhs);
  state.counters["error"] = (last.x_end - reference).lpNorm<Eigen::Infinity>();
}

void BM_EnergyPumpingLoop_Bdf(benchmark::State& state) {
  integrate(state, [] { return runs().bdf(kDuration_s, 1e-6, 1e-7); });
}
void BM_EnergyPumpingLoop_Cvode(benchmark::State& state) {
  integrate(state, [] { return runs().cvode(kDuration_s, 1e-6, 1e-7); });
}
BENCHMARK(BM_EnergyPumpingLoop_Bdf)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnergyPumpingLoop_Cvode)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
