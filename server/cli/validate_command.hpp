#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm validate: every problem of a model file at once (exit 2 if any), and its warnings.
int run_validate_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
