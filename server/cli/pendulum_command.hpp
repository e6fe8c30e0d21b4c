#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm pendulum-inertia: J_o and J_cm of a body from its measured pendulum period.
int run_pendulum_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
