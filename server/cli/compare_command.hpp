#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm compare: EP, ESP tracking and the non-modal baseline on one target mode, as the study's table (4.2).
int run_compare_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
