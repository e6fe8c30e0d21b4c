#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm inspect: one JSON object describing the model at a configuration.
int run_inspect_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
