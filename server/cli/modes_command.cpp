#include "server/cli/modes_command.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/model/equilibrium_margins.hpp"
#include "engine/modes/modes.hpp"
#include "server/api/modes_json.hpp"
#include "server/cli/options.hpp"
#include "server/cli/output_file.hpp"
#include "server/cli/warnings_output.hpp"

namespace nnm::cli {
namespace {

const CommandSpec kModes{
    "modes",
    "Computes the equilibrium with motors locked, the linear modes and the generators (brake orbits continued from "
    "each linear mode up to an energy limit, joint limit, deflection bound or point budget). Prints a summary as JSON "
    "and a progress line on stderr; --out writes the whole result (points, orbits, Fourier references), --csv tables.",
    {{"model", "FILE", "model file (JSON next to its URDF)", true},
     {"preset", "NAME", "stiffness preset and equilibrium of the model file (e.g. \"candidate 1\")"},
     {"sigma-deg", "s|s1,s2,..", "stiffness preset [deg], one for all joints or one per joint (default: the model's)"},
     {"q-eq-deg", "a,b,..", "desired link equilibrium [deg] (the motors follow)"},
     {"theta-deg", "a,b,..", "locked motor positions [deg] (the links settle)"},
     {"generators", "all|k,..", "which modes, 1-based by ascending frequency (default: all)"},
     {"max-energy", "J", "energy limit of every generator [J] (default: 10)"},
     {"max-points", "N", "point budget of every generator (default: 50)"},
     {"max-step", "RAD",
      "largest continuation step in (q, omega tau) [rad], 1e-4 .. 0.3 (default: 0.3); smaller: denser generators"},
     {"at-branch-point", "continue|stop|switch",
      "at a branch point: flag it and continue (default), end the generator, or follow the bifurcating branch"},
     {"out", "FILE", "result JSON (what GET /api/results/{id} answers)", false, Writes::file},
     {"csv", "DIR", "generators.csv (one row per point) and orbits_<k>.csv (eigenmanifold samples) in DIR", false,
      Writes::directory}}};

// The request body of POST /api/modes from the options, so that the CLI and the server validate alike.
nlohmann::json request_body(const Options& options) {
  nlohmann::json body = nlohmann::json::object();
  auto list = [&](const std::string& name) { return nlohmann::json(options.numbers(name)); };
  if (options.has("preset")) body["preset"] = options.value("preset");
  if (options.has("sigma-deg")) {
    const std::vector<double> sigma = options.numbers("sigma-deg");
    body["sigma_deg"] = sigma.size() == 1 ? nlohmann::json(sigma[0]) : nlohmann::json(sigma);
  }
  if (options.has("q-eq-deg")) body["q_eq_deg"] = list("q-eq-deg");
  if (options.has("theta-deg")) body["theta_deg"] = list("theta-deg");
  if (options.has("generators"))
    body["generators"] = options.value("generators") == "all" ? nlohmann::json("all") : list("generators");
  if (options.has("max-energy")) body["max_energy"] = options.number("max-energy");
  if (options.has("max-points")) body["max_points"] = options.number("max-points");
  if (options.has("max-step")) body["max_step"] = options.number("max-step");
  if (options.has("at-branch-point")) body["at_branch_point"] = options.value("at-branch-point");
  return body;
}

// A request field ("q_eq_deg[2]") as its option ("--q-eq-deg").
std::string option_of(const std::string& field) {
  std::string name = field.substr(0, field.find('['));
  std::replace(name.begin(), name.end(), '_', '-');
  if (name == "max-energy" || name == "max-points" || name == "generators" || name == "preset" || name == "sigma-deg" ||
      name == "q-eq-deg" || name == "theta-deg" || name == "max-step" || name == "at-branch-point")
    return "--" + name;
  return field;
}

nlohmann::json summary(const nlohmann::json& result) {
  nlohmann::json out;
  for (const char* key : {"joints", "equilibrium", "linear_modes", "timing", "cancelled"}) out[key] = result[key];
  out["generators"] = nlohmann::json::array();
  for (const nlohmann::json& g : result["generators"]) {
    const nlohmann::json& points = g["points"];
    nlohmann::json s = {{"index", g["index"]}, {"stop_reason", g["stop_reason"]}, {"stop_detail", g["stop_detail"]},
                        {"points", points.size()}};
    if (!points.empty()) {
      s["energy"] = {points.front()["energy"], points.back()["energy"]};
      s["frequency_hz"] = {points.front()["frequency_hz"], points.back()["frequency_hz"]};
    }
    out["generators"].push_back(s);
  }
  return out;
}

}  // namespace

int run_modes_command(const std::vector<std::string>& args) {
  std::string help;
  const std::optional<Options> options = parse_options(kModes, args, help);
  if (!options) {
    std::cout << help;
    return 0;
  }
  const Robot robot = load_robot(options->value("model"));
  print_warnings("modes", robot.warnings);
  ModesCallbacks callbacks;
  callbacks.on_progress = [](const ModesProgress& p) {
    std::ostringstream line;
    line << "\rgenerator " << p.generator << ": " << p.points_done << "/" << p.points_budget << " points, E = "
         << std::setprecision(4) << p.energy_J << " J   ";
    std::cerr << line.str() << std::flush;
  };
  ModesResult result;
  try {
    result = compute_modes(robot, api::modes_request_from_json(request_body(*options), robot), callbacks);
  } catch (const InputError& e) {
    throw InputError(option_of(e.field()), e.reason());
  }
  std::cerr << "\r" << result.points << " points in " << std::setprecision(3) << result.seconds << " s" << std::string(30, ' ')
            << "\n";
  print_warnings("modes", equilibrium_margin_warnings(robot, result.deflection_bounds, result.equilibrium.q_rad,
                                                      result.equilibrium.theta_rad, "equilibrium"));
  const nlohmann::json json = api::modes_result_to_json(result, robot);
  if (options->has("out")) write_text_file("--out", options->value("out"), json.dump() + "\n");
  if (options->has("csv")) {
    const std::filesystem::path dir = options->value("csv");
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw InputError("--csv", "cannot create directory '" + dir.string() + "': " + error.message());
    write_text_file("--csv", dir / "generators.csv", api::modes_csv(json));
    for (const GeneratorResult& g : result.generators)
      write_text_file("--csv", dir / ("orbits_" + std::to_string(g.index) + ".csv"),
                      api::modes_orbits_csv(json, g.index));
  }
  std::cout << summary(json).dump(2) << "\n";
  return 0;
}

}  // namespace nnm::cli
