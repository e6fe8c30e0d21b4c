#include "server/cli/warnings_output.hpp"

#include <iostream>

namespace nnm::cli {

void print_warnings(const std::string& command, const std::vector<InputWarning>& warnings) {
  for (const InputWarning& warning : warnings)
    std::cerr << "nnm " << command << ": warning: " << warning.field << ": " << warning.message << "\n";
}

}  // namespace nnm::cli
