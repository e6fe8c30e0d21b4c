#include "server/cli/simulate_command.hpp"

#include <filesystem>
#include <iostream>

#include "engine/common/errors.hpp"
#include "engine/model/json_fields.hpp"
#include "engine/model/text_file.hpp"
#include "engine/sim/simulate.hpp"
#include "server/api/simulation_json.hpp"
#include "server/cli/options.hpp"
#include "server/cli/output_file.hpp"
#include "server/cli/warnings_output.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kSimulate{
    "simulate",
    "Runs one scenario (JSON: sigma_deg, q_eq_deg | theta_deg | preset, initial, controller, startup, friction, "
    "impacts, duration [s], sample_rate [Hz]; docs/api.md) with a BDF integrator. Prints the metrics, events and "
    "timing as JSON; --out writes the whole result (frames as columns), --csv one row per frame.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true},
     {"scenario", "FILE", "scenario JSON", true},
     {"out", "FILE", "result JSON (what GET /api/results/{id} answers)", false, Writes::file},
     {"csv", "FILE", "frames as CSV", false, Writes::file}}};

}  // namespace

nlohmann::json read_scenario(const std::string& path) {
  return json_fields::parse_document(read_text_file(path, "--scenario", kMaxScenarioFileBytes), "--scenario", "'" + path + "'");
}

int run_simulate_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kSimulate, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  const Robot robot = load_robot(options->value("model"));
  print_warnings("simulate", robot.warnings);
  print_warnings("simulate", robot.simulation_defaults);
  const SimulationRequest request = api::simulation_request_from_json(read_scenario(options->value("scenario")), robot);
  const SimulationResult result = simulate(robot, request, {});
  print_warnings("simulate", result.warnings);
  const nlohmann::json json = api::simulation_result_to_json(result, robot);
  if (options->has("out")) write_text_file("--out", options->value("out"), json.dump() + "\n");
  if (options->has("csv")) write_text_file("--csv", options->value("csv"), api::simulation_csv(json));
  nlohmann::json summary;
  for (const char* key : {"setup", "metrics", "events", "stop", "timing", "solver"}) summary[key] = json[key];
  summary["frames"] = result.frames.size();
  std::cout << summary.dump(2) << "\n";
  return result.stop_reason == SimulationStopReason::integrator_failure ? 1 : 0;
}

}  // namespace nnm::cli
