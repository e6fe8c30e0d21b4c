#pragma once
// The life of a job: queued -> running -> done | failed | cancelled; interrupted when the server stopped under it.
#include <optional>
#include <string>

namespace nnm::jobs {

enum class JobState { queued, running, done, failed, cancelled, interrupted };

const char* to_string(JobState state);
std::optional<JobState> job_state_from_string(const std::string& text);
inline bool is_final(JobState state) { return state != JobState::queued && state != JobState::running; }

}  // namespace nnm::jobs
