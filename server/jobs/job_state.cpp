#include "server/jobs/job_state.hpp"

namespace nnm::jobs {
namespace {
constexpr JobState kAll[] = {JobState::queued, JobState::running, JobState::done,
                             JobState::failed, JobState::cancelled, JobState::interrupted};
}  // namespace

const char* to_string(JobState state) {
  switch (state) {
    case JobState::queued: return "queued";
    case JobState::running: return "running";
    case JobState::done: return "done";
    case JobState::failed: return "failed";
    case JobState::cancelled: return "cancelled";
    case JobState::interrupted: return "interrupted";
  }
  return "failed";
}

std::optional<JobState> job_state_from_string(const std::string& text) {
  for (JobState state : kAll)
    if (text == to_string(state)) return state;
  return std::nullopt;
}

}  // namespace nnm::jobs
