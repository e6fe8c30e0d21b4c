#pragma once
#include <string>
#include <vector>

namespace nnm::cli {

// nnm design: the stiffness presets and equilibria whose mode meets a target (issue 11).
int run_design_command(const std::vector<std::string>& args);

}  // namespace nnm::cli
