// Simulation speed (issues 4 and 10): 10 s of the David-like arm's candidate 2, frames at 1 kHz, one thread, the modes
// computed once outside the timing. Energy Pumping with the study's friction from rest on its lowest mode at 2 J; the
// same with a plate 1 cm above the palm's natural low point; and ESP tracking of that mode from rest at the equilibrium
// (meshes/david_arm/scenarios/esp_tracking.json at 1 kHz). The real-time factor (simulated seconds per integration
// second) is the counter "RTF"; "rhs" and "jac" count the right-hand side and Jacobian evaluations of one run.
// "RTF_cpu" divides by the thread's CPU time of the whole run_scenario instead (the metrics included): on the shared,
// loaded machine wall time stretches with the other processes, CPU time much less.
// Goals (issue 10): RTF >= 1000, >= 400 with impacts, >= 300 for ESP tracking.
#include <benchmark/benchmark.h>

#include <ctime>
#include <memory>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "support/bench_plate.hpp"

namespace {

double thread_cpu_s() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

enum class Scenario { energy_pumping, energy_pumping_impacts, esp_tracking };

struct Case {
  nnm::Robot robot;
  nnm::SimulationRequest request;
  nnm::ModesResult modes;
};

nnm::SimulationRequest candidate2_request(const nnm::Robot& robot, Scenario scenario) {
  const nnm::Preset& preset = robot.preset("candidate 2");
  nnm::SimulationRequest r;
  r.setup.sigma_rad = preset.sigma_rad;
  r.setup.q_eq_rad = preset.q_eq_rad;
  r.controller.target = nnm::ModeTarget{1, 2.0};
  if (scenario == Scenario::esp_tracking) {
    r.initial.kind = nnm::InitialState::Kind::equilibrium;
    r.controller.params = nnm::EspTrackingParams{};
  } else {
    r.initial.kind = nnm::InitialState::Kind::on_generator;
    r.initial.mode = *r.controller.target;
    r.controller.params = nnm::EnergyPumpingParams{};
  }
  r.duration_s = 10.0;
  r.sample_rate_Hz = 1000.0;
  return r;
}

Case& candidate2(Scenario scenario) {
  static std::unique_ptr<Case> cases[3];
  std::unique_ptr<Case>& c = cases[static_cast<int>(scenario)];
  if (c) return *c;
  c = std::make_unique<Case>();
  c->robot = nnm::load_robot(std::string(NNM_SOURCE_DIR) + "/meshes/david_arm/david_arm.json");
  c->request = candidate2_request(c->robot, scenario);
  nnm::SimulationRequest& r = c->request;
  c->modes = nnm::compute_needed_modes(c->robot, r, nnm::modes_needed(c->robot, r));
  if (scenario == Scenario::energy_pumping_impacts) r.impacts = nnm::test::plate_under_palm(c->robot, r, c->modes);
  return *c;
}

void BM_Simulation10s(benchmark::State& state) {
  Case& c = candidate2(static_cast<Scenario>(state.range(0)));
  double simulated_s = 0.0, integration_s = 0.0, cpu_s = 0.0;
  nnm::SolverStatistics solver;
  long contacts = 0;
  for (auto _ : state) {
    state.PauseTiming();
    nnm::PreparedScenario scenario = nnm::prepare_scenario(c.robot, c.request, c.modes);
    state.ResumeTiming();
    const double cpu_before_s = thread_cpu_s();
    const nnm::SimulationResult result = nnm::run_scenario(scenario, c.request, {});
    cpu_s += thread_cpu_s() - cpu_before_s;
    benchmark::DoNotOptimize(result.metrics.final_energy_J);
    simulated_s += result.end_time_s;
    integration_s += result.integration_time_s;
    solver = result.solver;
    contacts = 0;
    for (const nnm::SimulationEvent& e : result.events) contacts += e.kind == nnm::SimulationEventKind::contact_begin;
  }
  state.counters["RTF"] = simulated_s / integration_s;
  state.counters["RTF_cpu"] = simulated_s / cpu_s;
  state.counters["steps"] = static_cast<double>(solver.steps);
  state.counters["rhs"] = static_cast<double>(solver.rhs_evaluations);
  state.counters["jac"] = static_cast<double>(solver.jacobian_evaluations);
  state.counters["contacts"] = static_cast<double>(contacts);
}
// 0: Energy Pumping, 1: with impacts, 2: ESP tracking.
BENCHMARK(BM_Simulation10s)->Arg(0)->Arg(1)->Arg(2)->ArgName("scenario")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
