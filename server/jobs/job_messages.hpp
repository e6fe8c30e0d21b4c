#pragma once
// The JSON a job shows: its REST status and its WebSocket messages (docs/api.md).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "server/api/errors_json.hpp"
#include "server/jobs/job_state.hpp"

namespace nnm::jobs {

// A job as clients see it.
struct JobView {
  std::int64_t id = 0;
  std::string kind;
  JobState state = JobState::queued;
  double progress = 0.0;
  std::string message;
  nlohmann::json error;  // {"code", "message", "field"} or null
  bool has_result = false;  // done, or interrupted by a shutdown with what it computed until then
};

// GET /api/jobs/{id}.
nlohmann::json job_status_json(const JobView& job);
// {"type": "state", ...}.
nlohmann::json state_message(const JobView& job);
// {"type": "progress", ...}.
nlohmann::json progress_message(std::int64_t job, double progress, const std::string& message);
// {"type": "generator_point", ...}.
nlohmann::json point_message(std::int64_t job, int generator, const nlohmann::json& point);
// {"type": "design_sample", ...}: a design job's evaluated setup (the object of the result's samples).
nlohmann::json design_sample_message(std::int64_t job, const nlohmann::json& sample, bool new_best);
// {"type": "end", ...}; metrics null when the job has none.
nlohmann::json end_message(const JobView& job, const nlohmann::json& metrics);
// {"type": "error", "error": {...}}: a WebSocket client's message refused.
nlohmann::json error_message(const api::ApiError& error);
// "/api/results/{id}".
std::string result_url(std::int64_t job);

}  // namespace nnm::jobs
