#include "server/cli/compare_command.hpp"

#include <algorithm>
#include <iostream>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"
#include "engine/sim/compare.hpp"
#include "engine/sim/request_checks.hpp"
#include "server/api/comparison_json.hpp"
#include "server/cli/options.hpp"
#include "server/cli/output_file.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kCompare{
    "compare",
    "Runs Energy Pumping, ESP tracking, the non-modal baseline and ESP with energy-regulating damping (the study's "
    "5.2) on one target mode from rest at its q+ and prints "
    "the study's comparison (4.2) as a Markdown table: distance to the mode, palm variance at the rest points, "
    "mechanical power (t = 5..10 s, or 5 s to the end of a shorter run) and the energy error.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true},
     {"preset", "NAME", "stiffness preset and equilibrium (e.g. \"candidate 2\")", true},
     {"generator", "K", "mode number (1-based, ascending linear frequency)", true},
     {"energy", "J", "energy of the target orbit [J]", true},
     {"friction", "LEVEL", "baseline (the model's D_m, D_l) or doubled (default baseline)"},
     {"esp-reference", "KIND", "ESP tracking's reference: fourier (seamless, default) or seamed (the study's: one "
                               "simulated period, finite-difference derivatives, repeated)"},
     {"esp-reference-step", "S", "sample step h of the seamed reference [s] (default 0.001)"},
     {"duration", "S", "simulated time [s] (default 10; at least 6: the metrics start at 5 s and need 1 s)"},
     {"out", "FILE", "result JSON", false, Writes::file},
     {"csv", "FILE", "the table as CSV", false, Writes::file}}};

// An error of the comparison request named by the option a user gives: the body's keys are the options' names with _
// for -, and the frame count the CLI's fixed sample rate makes is --duration's.
InputError option_error(const InputError& e, double sample_rate_Hz) {
  if (e.field() == "sample_rate")
    return InputError("--duration", "at most " + number_text(ScenarioBounds::max_frames / sample_rate_Hz) +
                                        " s (compare samples at " + number_text(sample_rate_Hz) + " Hz, at most " +
                                        number_text(ScenarioBounds::max_frames) + " frames)");
  std::string option = e.field();
  std::replace(option.begin(), option.end(), '_', '-');
  return InputError("--" + option, e.reason());
}

}  // namespace

int run_compare_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kCompare, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  const Robot robot = load_robot(options->value("model"));
  nlohmann::json body = {{"preset", options->value("preset")},
                         {"generator", options->number("generator")},
                         {"energy", options->number("energy")}};
  if (options->has("friction")) body["friction"] = options->value("friction");
  if (options->has("esp-reference")) body["esp_reference"] = options->value("esp-reference");
  if (options->has("esp-reference-step")) body["esp_reference_step"] = options->number("esp-reference-step");
  if (options->has("duration")) body["duration"] = options->number("duration");
  const ComparisonRequest defaults;
  const nlohmann::json json = [&] {
    try {
      const ComparisonRequest request = api::comparison_request_from_json(body, robot);
      check_comparison(robot, request);
      return api::comparison_result_to_json(compare(robot, request, {}), robot);
    } catch (const InputError& e) {
      throw option_error(e, defaults.sample_rate_Hz);  // also an energy beyond the generator's reach, found running
    }
  }();
  if (options->has("out")) write_text_file("--out", options->value("out"), json.dump(2) + "\n");
  if (options->has("csv")) write_text_file("--csv", options->value("csv"), api::comparison_csv(json));
  std::cout << api::comparison_markdown(json);
  return 0;
}

}  // namespace nnm::cli
