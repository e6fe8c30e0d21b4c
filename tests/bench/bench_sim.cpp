// Simulation speed (issue 4): 10 s of the David-like arm's candidate 2 under Energy Pumping with the study's friction,
// frames at 1 kHz, from rest on its lowest mode at 2 J; and the same with a plate 1 cm above the palm's natural low
// point. The real-time factor (simulated seconds per wall second) is the counter "RTF"; modes are computed once,
// outside the timing. Goals: RTF > 200, and > 100 with impacts, on one core.
#include <benchmark/benchmark.h>

#include <memory>

#include "engine/sim/run_scenario.hpp"
#include "engine/sim/scenario_setup.hpp"

namespace {

struct Case {
  nnm::Robot robot;
  nnm::SimulationRequest request;
  nnm::ModesResult modes;
};

Case& candidate2(bool impacts) {
  static std::unique_ptr<Case> cases[2];
  std::unique_ptr<Case>& c = cases[impacts ? 1 : 0];
  if (c) return *c;
  c = std::make_unique<Case>();
  c->robot = nnm::load_robot(std::string(NNM_SOURCE_DIR) + "/meshes/david_arm/david_arm.json");
  const nnm::Preset& preset = c->robot.preset("candidate 2");
  nnm::SimulationRequest& r = c->request;
  r.sigma_rad = preset.sigma_rad;
  r.q_eq_rad = preset.q_eq_rad;
  r.initial.kind = nnm::InitialState::Kind::on_generator;
  r.initial.mode = {1, 2.0};
  r.controller.params = nnm::EnergyPumpingParams{};
  r.controller.target = r.initial.mode;
  r.duration_s = 10.0;
  r.sample_rate_Hz = 1000.0;
  c->modes = nnm::compute_needed_modes(c->robot, r, nnm::modes_needed(c->robot, r));
  if (impacts) {
    nnm::PreparedScenario probe = nnm::prepare_scenario(c->robot, r, c->modes);
    r.impacts = nnm::ImpactParams{probe.target->orbit.p_WTcp_m.row(2).minCoeff() + 0.01, 6000.0, 2000.0};
  }
  return *c;
}

void BM_EnergyPumping10s(benchmark::State& state) {
  Case& c = candidate2(state.range(0) != 0);
  double simulated_s = 0.0, integration_s = 0.0;
  long steps = 0, contacts = 0;
  for (auto _ : state) {
    state.PauseTiming();
    nnm::PreparedScenario scenario = nnm::prepare_scenario(c.robot, c.request, c.modes);
    state.ResumeTiming();
    const nnm::SimulationResult result = nnm::run_scenario(scenario, c.request, {});
    benchmark::DoNotOptimize(result.metrics.final_energy_J);
    simulated_s += result.end_time_s;
    integration_s += result.integration_time_s;
    steps = result.solver.steps;
    contacts = 0;
    for (const nnm::SimulationEvent& e : result.events) contacts += e.kind == nnm::SimulationEventKind::contact_begin;
  }
  state.counters["RTF"] = simulated_s / integration_s;
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["contacts"] = static_cast<double>(contacts);
}
BENCHMARK(BM_EnergyPumping10s)->Arg(0)->Arg(1)->ArgName("impacts")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
