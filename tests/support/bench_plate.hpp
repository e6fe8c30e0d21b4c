#pragma once
// bench_sim's plate (issue 10), shared by the benchmark and the tests that run its scenarios: 1 cm above the palm's
// lowest point on the target mode's orbit, physics.md 4's default stiffness and damping. Header-only.
#include "engine/sim/scenario_setup.hpp"

namespace nnm::test {

inline ImpactParams plate_under_palm(const Robot& robot, const SimulationRequest& request, const ModesResult& modes) {
  const PreparedScenario probe = prepare_scenario(robot, request, modes);
  ImpactParams plate;  // the default stiffness and damping
  plate.plate_height_m = probe.target->orbit.p_WTcp_m.row(2).minCoeff() + 0.01;
  return plate;
}

}  // namespace nnm::test
