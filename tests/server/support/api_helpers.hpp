#pragma once
// Requests and waits shared by the server tests.
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/server/support/clients.hpp"

namespace nnm::test {

// A short simulation of the David-like arm: candidate 2 at rest at its equilibrium, motor PD hold.
inline nlohmann::json quick_simulation(double duration_s = 1.0, double sample_rate_Hz = 100.0) {
  return {{"model", "david_arm"}, {"preset", "candidate 2"}, {"initial", {{"at", "equilibrium"}}},
          {"controller", {{"type", "pd_hold"}}}, {"duration", duration_s}, {"sample_rate", sample_rate_Hz}};
}

// The arm released on mode 1 of candidate 2 at 0.5 J (period about 0.42 s): a moving stream.
inline nlohmann::json moving_simulation(double duration_s, double sample_rate_Hz) {
  return {{"model", "david_arm"}, {"preset", "candidate 2"}, {"initial", {{"on_generator", 1}, {"energy", 0.5}}},
          {"controller", {{"type", "free"}}}, {"duration", duration_s}, {"sample_rate", sample_rate_Hz}};
}

// A small modes job: candidate 1, every generator, a few points each.
inline nlohmann::json small_modes(int max_points = 6) {
  return {{"model", "david_arm"}, {"preset", "candidate 1"}, {"max_points", max_points}};
}

// A simulation long enough to be cancelled, killed or timed out mid-way on any machine (28 000 s of free swing once
// ended within a 10 s shutdown grace): steps bounded to 10 us, so 90 s or more are 9e6 steps, near the 1e7-step
// budget (duration / max_step), of ESP tracking, whose law in time jets makes a step cost 3.7 us (measured, idle VM:
// 0.42 s of CPU a simulated second, twice the free swing's): over 30 s of CPU. Frames every 20 s keep the result small.
inline nlohmann::json long_simulation(double duration_s = 95.0) {
  nlohmann::json request = moving_simulation(duration_s, 0.05);
  request["controller"] = {{"type", "esp_tracking"}, {"target", {{"generator", 1}, {"energy", 0.5}}}};
  request["integrator"] = {{"max_step", 1e-5}};
  return request;
}

inline bool is_final_state(const std::string& state) {
  return state == "done" || state == "failed" || state == "cancelled" || state == "interrupted";
}

// GET /api/jobs/{job} until its state is final (or `state` when given); the last answer.
inline nlohmann::json wait_for_job(HttpClient& http, std::int64_t job, const std::string& state = "",
                                   std::chrono::seconds timeout = std::chrono::seconds(120)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  nlohmann::json status;
  while (std::chrono::steady_clock::now() < deadline) {
    status = http.get("/api/jobs/" + std::to_string(job)).json();
    const std::string now = status.value("state", "");
    if (state.empty() ? is_final_state(now) : now == state) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status;
}

// A simulation posted and waited for: its job, its final state and, when done, the body of GET /api/results/{job}.
struct FinishedSimulation {
  std::int64_t job = 0;
  std::string state;
  std::string result_body;
};

inline FinishedSimulation run_simulation(HttpClient& http, const nlohmann::json& request) {
  FinishedSimulation finished;
  finished.job = http.post("/api/simulations", request).json()["job"];
  finished.state = wait_for_job(http, finished.job).value("state", "");
  if (finished.state == "done") finished.result_body = http.get("/api/results/" + std::to_string(finished.job)).body;
  return finished;
}

}  // namespace nnm::test
