#pragma once
// The David-like arm of meshes/david_arm, loaded once per test process, and its plainest simulation request.
// Header-only: server_tests uses it too and does not link nnm_test_support.
#include <filesystem>

#include "engine/model/robot.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm::test {

inline const Robot& david_arm() {
  static const Robot robot = load_robot(std::filesystem::path(NNM_SOURCE_DIR) / "meshes/david_arm/david_arm.json");
  return robot;
}

// Candidate 1 at rest at its equilibrium, motors held by the PD at theta_0, frames at 100 Hz: no modes needed.
inline SimulationRequest candidate_1_pd_hold(double duration_s) {
  const Preset& preset = david_arm().preset("candidate 1");
  SimulationRequest request;
  request.setup.sigma_rad = preset.sigma_rad;
  request.setup.q_eq_rad = preset.q_eq_rad;
  request.controller.params = PdHoldParams{};
  request.duration_s = duration_s;
  request.sample_rate_Hz = 100.0;
  return request;
}

}  // namespace nnm::test
