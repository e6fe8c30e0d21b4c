#include "server/jobs/job_messages.hpp"

namespace nnm::jobs {

std::string result_url(std::int64_t job) { return "/api/results/" + std::to_string(job); }

nlohmann::json job_status_json(const JobView& job) {
  return {{"job", job.id},
          {"kind", job.kind},
          {"state", to_string(job.state)},
          {"progress", job.progress},
          {"message", job.message},
          {"error", job.error},
          {"result", job.has_result ? nlohmann::json(result_url(job.id)) : nlohmann::json(nullptr)}};
}

nlohmann::json state_message(const JobView& job) {
  return {{"type", "state"}, {"job", job.id}, {"kind", job.kind}, {"state", to_string(job.state)},
          {"progress", job.progress}, {"message", job.message}};
}

nlohmann::json progress_message(std::int64_t job, double progress, const std::string& message) {
  return {{"type", "progress"}, {"job", job}, {"progress", progress}, {"message", message}};
}

nlohmann::json point_message(std::int64_t job, int generator, const nlohmann::json& point) {
  return {{"type", "generator_point"}, {"job", job}, {"generator", generator}, {"point", point}};
}

nlohmann::json design_sample_message(std::int64_t job, const nlohmann::json& sample, bool new_best) {
  return {{"type", "design_sample"}, {"job", job}, {"sample", sample}, {"new_best", new_best}};
}

nlohmann::json end_message(const JobView& job, const nlohmann::json& metrics) {
  return {{"type", "end"},
          {"job", job.id},
          {"state", to_string(job.state)},
          {"error", job.error},
          {"metrics", metrics},
          {"result", job.has_result ? nlohmann::json(result_url(job.id)) : nlohmann::json(nullptr)}};
}

nlohmann::json error_message(const api::ApiError& error) { return {{"type", "error"}, {"error", api::error_json(error)}}; }

}  // namespace nnm::jobs
