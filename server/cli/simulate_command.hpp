#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm simulate: one scenario file run by the engine; a summary on stdout, the result JSON and frames CSV on request.
int run_simulate_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
