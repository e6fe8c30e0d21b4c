#include "server/cli/sweep_plate_command.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/sim/plate_sweep.hpp"
#include "server/api/simulation_json.hpp"
#include "server/cli/options.hpp"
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
     {"heights", "LO:HI:N", "plate heights z* [m, base frame]: N evenly from LO to HI (N <= 200; N = 1 needs LO = HI)", true},
     {"out", "FILE", "result JSON"}}};

// "lo:hi:n" -> n heights from lo to hi.
std::vector<double> heights(const std::string& text) {
  std::istringstream in(text);
  double lo = 0.0, hi = 0.0;
  int n = 0;
  char colon1 = 0, colon2 = 0;
  if (!(in >> lo >> colon1 >> hi >> colon2 >> n) || colon1 != ':' || colon2 != ':' || !in.eof())
    throw InputError("--heights", "must be LO:HI:N, e.g. -0.52:-0.48:9, not '" + text + "'");
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo) throw InputError("--heights", "needs finite LO <= HI");
  if (n < 1 || n > kMaxHeights) throw InputError("--heights", "N must be within 1 .. " + std::to_string(kMaxHeights));
  if (n == 1 && hi != lo) throw InputError("--heights", "one height (N = 1) needs LO = HI, e.g. -0.5:-0.5:1");
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(n == 1 ? lo : lo + (hi - lo) * k / (n - 1));
  return out;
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
  request.plate_heights_m = heights(options->value("heights"));
  request.scenario = api::simulation_request_from_json(read_scenario(options->value("scenario")), robot);
  SimulationCallbacks callbacks;
  callbacks.on_progress = [](double fraction, const std::string& message) {
    std::cerr << "sweep-plate: " << static_cast<int>(100 * fraction) << " % " << message << "\n";
  };
  const nlohmann::json json = api::plate_sweep_to_json(sweep_plate(robot, request, callbacks));
  if (options->has("out")) {
    std::ofstream file(options->value("out"));
    if (!file) throw InputError("--out", "cannot write '" + options->value("out") + "'");
    file << json.dump(2) << "\n";
  }
  std::cout << "| z* [m] | above lowest [m] | hits | energy lost per hit [J] | peak force [N] | keeps the mode |\n"
               "|---|---|---|---|---|---|\n";
  for (const nlohmann::json& p : json["points"])
    std::cout << "| " << p["plate_z"] << " | " << p["above_lowest"] << " | " << p["hits"] << " | "
              << p["energy_lost_per_hit"] << " | " << p["peak_force"] << " | " << (p["keeps_mode"].get<bool>() ? "yes" : "no")
              << " |\n";
  return 0;
}

}  // namespace nnm::cli
