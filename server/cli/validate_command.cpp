#include "server/cli/validate_command.hpp"

#include <iostream>

#include "engine/model/robot.hpp"
#include "server/api/preset_checks.hpp"
#include "server/cli/options.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kValidate{
    "validate",
    "Reads a model file and its URDF as every command does, but lists every problem at once, one line each naming "
    "its field (e.g. presets[0].q_eq_deg[2], elastic.default.k), then the warnings (defaults taken, locked joints, "
    "missing meshes, soft motor gains, presets near a limit). Exit 0 when there is no error, 2 otherwise.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true}}};

}  // namespace

int run_validate_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kValidate, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  ModelCheck check = check_model_file(options->value("model"));
  if (check.robot) {  // the presets' equilibria need the whole robot
    api::PresetCheck presets = api::check_presets(*check.robot);
    check.errors.insert(check.errors.end(), presets.errors.begin(), presets.errors.end());
    check.warnings.insert(check.warnings.end(), presets.warnings.begin(), presets.warnings.end());
  }
  for (const InputError& error : check.errors) std::cout << "error: " << error.what() << "\n";
  for (const InputWarning& warning : check.warnings) std::cout << "warning: " << warning.field << ": " << warning.message << "\n";
  std::cout << options->value("model") << ": " << check.errors.size() << " error(s), " << check.warnings.size()
            << " warning(s)\n";
  return check.errors.empty() ? 0 : 2;
}

}  // namespace nnm::cli
