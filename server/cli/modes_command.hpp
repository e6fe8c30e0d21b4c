#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm modes: equilibrium, linear modes and generators of a model at a stiffness preset (issue 3).
int run_modes_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
