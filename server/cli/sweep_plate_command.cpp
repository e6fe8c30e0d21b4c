#include "server/cli/sweep_plate_command.hpp"

#include <cmath>
#include <iostream>

#include "engine/common/errors.hpp"
#include "engine/sim/plate_sweep.hpp"
#include "server/api/simulation_json.hpp"
#include "server/cli/options.hpp"
#include "server/cli/output_file.hpp"
#include "server/cli/simulate_command.hpp"
#include "server/cli/warnings_output.hpp"

namespace nnm::cli {
namespace {

constexpr int kMaxHeights = 200;

const CommandSpec kSweepPlate{
    "sweep-plate",
    "Runs one scenario (as nnm simulate; it needs a controller target) with a horizontal plate at each height of "
    "--heights and prints, per height, the energy lost per hit [J], the peak contact force [N] and whether the "
    "controller keeps the mode (the study's open trade-off, 4.3). The scenario's impacts give the law and its "
    "parameters (default: the linear 6000 N/m, 2000 N s/m plate). Progress on stderr.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true},
     {"scenario", "FILE", "scenario JSON", true},
     {"heights", "LO:HI:N", "plate heights z* [m, base frame]: N evenly from LO to HI (N <= 200; N = 1 needs LO = HI)"},
     {"above-lowest", "LO:HI:N",
      "instead of --heights: the plate's heights [m] above the palm's lowest point on the "
      "target orbit (e.g. -0.005:0.01:4)"},
     {"across-swing", "N",
      "instead of --heights: N heights from 5 mm below the palm's lowest point on the target orbit "
      "to just below the palm's start"},
     {"out", "FILE", "result JSON", false, Writes::file}}};

// "lo:hi:n" of --name -> n heights from lo to hi; each part a number as Options::number reads one.
std::vector<double> heights(const Options& options, const std::string& name) {
  const std::string option = "--" + name;
  const std::vector<double> parts = options.numbers(name, ':');
  if (parts.size() != 3)
    throw InputError(option, "must be LO:HI:N, e.g. -0.52:-0.48:9, not '" + options.value(name) + "'");
  const double lo = parts[0], hi = parts[1];
  if (hi < lo) throw InputError(option, "needs LO <= HI");
  if (!(parts[2] >= 1 && parts[2] <= kMaxHeights && parts[2] == std::floor(parts[2])))
    throw InputError(option, "N must be a whole number within 1 .. " + std::to_string(kMaxHeights));
  const int n = static_cast<int>(parts[2]);
  if (n == 1 && hi != lo) throw InputError(option, "one height (N = 1) needs LO = HI, e.g. -0.5:-0.5:1");
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(n == 1 ? lo : lo + (hi - lo) * k / (n - 1));
  return out;
}

// An error of the k-th height ("heights[k]", "heights_above_lowest[k]") as the option's, naming the height by number.
InputError option_error(const InputError& e) {
  if (e.field() == "heights_across_swing") return InputError("--across-swing", e.reason());
  for (const auto& [field, option] :
       {std::pair{"heights_above_lowest[", "--above-lowest"}, std::pair{"heights[", "--heights"}}) {
    const std::string prefix = field;
    if (e.field().starts_with(prefix))
      return InputError(option,
                        "height " + std::to_string(std::stoi(e.field().substr(prefix.size())) + 1) + ": " + e.reason());
  }
  return e;
}

}  // namespace

int run_sweep_plate_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kSweepPlate, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  const Robot robot = load_robot(options->value("model"));
  print_warnings("sweep-plate", robot.warnings);
  PlateSweepRequest request;
  const int given = options->has("heights") + options->has("above-lowest") + options->has("across-swing");
  if (given != 1) throw InputError("--heights", "give one of --heights (base frame), --above-lowest or --across-swing");
  if (options->has("heights")) request.plate_heights_m = heights(*options, "heights");
  if (options->has("above-lowest")) {
    request.origin = PlateHeightOrigin::lowest_palm_point;
    request.plate_heights_m = heights(*options, "above-lowest");
  }
  if (options->has("across-swing")) {
    request.origin = PlateHeightOrigin::across_swing;
    const double count = options->number("across-swing");
    if (!(count >= 1 && count <= kMaxHeights && count == std::floor(count)))
      throw InputError("--across-swing", "must be a whole number of heights, 1 .. " + std::to_string(kMaxHeights));
    request.swing_height_count = static_cast<int>(count);
  }
  request.scenario = api::simulation_request_from_json(read_scenario(options->value("scenario")), robot);
  SimulationCallbacks callbacks;
  callbacks.on_progress = [](double fraction, const std::string& message) {
    std::cerr << "sweep-plate: " << static_cast<int>(100 * fraction) << " % " << message << "\n";
  };
  const nlohmann::json json = [&] {
    try {
      return api::plate_sweep_to_json(sweep_plate(robot, request, callbacks));
    } catch (const InputError& e) {
      throw option_error(e);
    }
  }();
  if (options->has("out")) write_text_file("--out", options->value("out"), json.dump(2) + "\n");
  std::cout << "| z* [m] | above lowest [m] | hits | energy lost per hit [J] | peak force [N] | keeps the mode |\n"
               "|---|---|---|---|---|---|\n";
  for (const nlohmann::json& p : json["points"])
    std::cout << "| " << p["plate_z"] << " | " << p["above_lowest"] << " | " << p["hits"] << " | "
              << p["energy_lost_per_hit"] << " | " << p["peak_force"] << " | " << (p["keeps_mode"].get<bool>() ? "yes" : "no")
              << " |\n";
  return 0;
}

}  // namespace nnm::cli
