#pragma once
// Warnings of a model (or a computation on it) as the CLI shows them: one stderr line each.
#include <string>
#include <vector>

#include "engine/common/warnings.hpp"

namespace nnm::cli {

// "nnm COMMAND: warning: FIELD: MESSAGE" on stderr for each.
void print_warnings(const std::string& command, const std::vector<InputWarning>& warnings);

}  // namespace nnm::cli
