// Issue 13 at the server and CLI: `nnm validate` lists every problem at once, and a model's warnings (missing meshes
// with their placeholder boxes, soft motor gains, defaults) reach GET /api/models/{id}.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/model/robot.hpp"
#include "server/api/comparison_json.hpp"
#include "server/api/modes_json.hpp"
#include "server/api/simulation_json.hpp"
#include "server/app/model_registry.hpp"
#include "server/app/model_warnings_output.hpp"
#include "tests/server/support/clients.hpp"
#include "tests/server/support/server_process.hpp"
#include "tests/server/support/shell_command.hpp"

namespace nnm::test {
namespace {

namespace fs = std::filesystem;

fs::path source(const std::string& relative) { return fs::path(NNM_SOURCE_DIR) / relative; }

fs::path write_david_variant(const fs::path& dir, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json model = read_json(source("meshes/david_arm/david_arm.json"));
  model["urdf"] = source("meshes/david_arm/david_arm.urdf").string();
  edit(model);
  const fs::path path = dir / "variant.json";
  std::ofstream(path) << model.dump(2);
  return path;
}

TEST(ValidateCommand, ListsEveryProblemNamingThePresetNotACliOption) {
  const fs::path dir = scratch_dir("validate_cli");
  const fs::path path = write_david_variant(dir, [](nlohmann::json& m) {
    m["elastic"]["default"]["R"] = -1;
    m["friction"]["link"] = {0.1, 0.1, -0.1, 0.1};
    m["presets"][0]["q_eq_deg"][3] = 150;  // the elbow's upper limit is 141 deg
  });
  const CommandOutput run = run_nnm("validate --model " + path.string());
  EXPECT_EQ(run.exit_code, 2) << run.text;
  EXPECT_NE(run.text.find("error: elastic.default.R: "), std::string::npos) << run.text;
  EXPECT_NE(run.text.find("error: friction.link[2]: must not be negative"), std::string::npos) << run.text;
  EXPECT_NE(run.text.find("error: presets[0].q_eq_deg[3]: "), std::string::npos) << run.text;
  EXPECT_EQ(run.text.find("--q-eq-deg"), std::string::npos) << run.text;
  EXPECT_NE(run.text.find(": 3 error(s)"), std::string::npos) << run.text;
}

TEST(ValidateCommand, AGoodFileExitsZeroAndListsItsWarnings) {
  const fs::path dir = scratch_dir("validate_cli_ok");
  // Candidate 2 moved to 4 deg from the elbow's upper limit (141 deg): valid, but near it.
  const fs::path path = write_david_variant(dir, [](nlohmann::json& m) {
    m.erase("gravity");
    m["presets"][1]["q_eq_deg"][3] = 137;
  });
  const CommandOutput run = run_nnm("validate --model " + path.string());
  EXPECT_EQ(run.exit_code, 0) << run.text;
  EXPECT_NE(run.text.find("warning: gravity: not given"), std::string::npos) << run.text;
  EXPECT_NE(run.text.find("warning: presets[1].q_eq_deg: joint 'elbow' rests at 137 deg"), std::string::npos) << run.text;
  EXPECT_NE(run.text.find(": 0 error(s), 2 warning(s)"), std::string::npos) << run.text;
}

TEST(ValidateCommand, APresetTheSpringsCannotHoldIsNamedByThePreset) {
  const fs::path dir = scratch_dir("validate_cli_bound");
  // A soft spring of at most 5 N m: the elbow of either candidate needs more than 5.6 N m.
  const fs::path path = write_david_variant(dir, [](nlohmann::json& m) {
    m["elastic"]["default"] = {{"type", "polynomial"}, {"coefficients", {0, 100}}, {"range", {-0.05, 0.05}}};
  });
  const CommandOutput run = run_nnm("validate --model " + path.string());
  EXPECT_EQ(run.exit_code, 2) << run.text;
  EXPECT_NE(run.text.find("error: presets[0].q_eq_deg: preset 'candidate 1': the spring of joint 'elbow' cannot hold"),
            std::string::npos) << run.text;
  EXPECT_NE(run.text.find("error: presets[1].q_eq_deg: preset 'candidate 2': "), std::string::npos) << run.text;
}

TEST(ValidateCommand, ADeviceOrADirectoryAsModelOrScenarioExitsTwoNamingIt) {
  const fs::path dir = scratch_dir("validate_cli_device");
  // /dev/zero used to be read until memory ran out; a directory gave rc 1 and a basic_filebuf error.
  for (const std::string& model : {std::string("/dev/zero"), dir.string()}) {
    const CommandOutput run = run_nnm("inspect --model " + model);
    EXPECT_EQ(run.exit_code, 2) << run.text;
    EXPECT_NE(run.text.find("model: '" + model + "' is not a regular file"), std::string::npos) << run.text;
  }
  const fs::path model = write_david_variant(dir, [](nlohmann::json&) {});
  const CommandOutput run = run_nnm("simulate --model " + model.string() + " --scenario " + dir.string());
  EXPECT_EQ(run.exit_code, 2) << run.text;
  EXPECT_NE(run.text.find("--scenario: '" + dir.string() + "' is not a regular file"), std::string::npos) << run.text;
}

TEST(ModelRegistryWarnings, MissingMeshesAreWarnedOncePerFileAndDrawnAsPlaceholders) {
  const fs::path models = scratch_dir("registry_warnings");
  nlohmann::json model = read_json(source("tests/fixtures/iiwa14_elastic.json"));
  model["urdf"] = source("tests/fixtures/iiwa14_no_collision.urdf").string();
  std::ofstream(models / "iiwa.json") << model.dump();
  std::vector<std::string> problems;
  const app::ModelRegistry registry = app::ModelRegistry::scan(models, problems);
  ASSERT_TRUE(problems.empty()) << problems.front();
  ASSERT_EQ(registry.entries().size(), 1u);
  const nlohmann::json& json = registry.entries()[0]->json;
  int mesh_warnings = 0, soft_pd = 0;
  for (const nlohmann::json& warning : json["warnings"]) {
    const std::string message = warning["message"];
    mesh_warnings += message.find("mesh 'package://drake_models/iiwa_description/meshes/iiwa14/visual/link_2_orange.obj' not found") != std::string::npos;
    soft_pd += warning["field"] == "motor_pd.kp";
  }
  EXPECT_EQ(mesh_warnings, 1) << json["warnings"].dump(1);
  EXPECT_EQ(soft_pd, 1) << json["warnings"].dump(1);
  int placeholders = 0;
  for (const nlohmann::json& visual : json["visuals"]) {
    if (visual["shape"] != "mesh") continue;
    ASSERT_TRUE(visual["mesh_url"].is_null());
    ASSERT_TRUE(visual.contains("placeholder")) << visual.dump();
    EXPECT_EQ(visual["placeholder"]["shape"], "box");
    for (const nlohmann::json& side : visual["placeholder"]["size"]) EXPECT_GT(side.get<double>(), 0.0) << visual.dump();
    ++placeholders;
  }
  EXPECT_GT(placeholders, 7);

  ServerProcess server(models / "data", {"--models", models.string()});
  HttpClient http(server.port());
  EXPECT_EQ(http.get("/api/models/iiwa").json()["warnings"], json["warnings"]);
}

// A modes result whose equilibrium rests 4 deg below the elbow's upper limit carries that as a warning.
TEST(ModesResultWarnings, AnEquilibriumNearAJointLimitIsInTheResult) {
  const Robot robot = load_robot(source("meshes/david_arm/david_arm.json"));
  ModesResult result;
  const double deg = std::acos(-1.0) / 180.0;
  result.equilibrium.q_rad = (Eigen::VectorXd(4) << -26, 9, 7.5, 137).finished() * deg;
  result.equilibrium.theta_rad = result.equilibrium.q_rad;
  result.deflection_bounds.assign(4, DeflectionBound{-0.2, 0.2});
  const nlohmann::json warnings = api::modes_result_to_json(result, robot)["warnings"];
  ASSERT_EQ(warnings.size(), 1u) << warnings.dump();
  EXPECT_EQ(warnings[0]["field"], "equilibrium");
  EXPECT_NE(warnings[0]["message"].get<std::string>().find("joint 'elbow' rests at 137 deg"), std::string::npos);
  result.equilibrium.q_rad[3] = 79 * deg;
  result.equilibrium.theta_rad[3] = 79 * deg + 0.19;  // 95 % of the 0.2 rad bound
  const nlohmann::json deflected = api::modes_result_to_json(result, robot)["warnings"];
  ASSERT_EQ(deflected.size(), 1u) << deflected.dump();
  EXPECT_NE(deflected[0]["message"].get<std::string>().find("beyond 90% of its bound"), std::string::npos);
}

// The least linear model (README, Model files): gravity and every simulation key defaulted.
fs::path least_model(const fs::path& dir) {
  const nlohmann::json model = {
      {"name", "iiwa, the least"},
      {"urdf", source("tests/fixtures/iiwa14_no_collision.urdf").string()},
      {"joints", {"iiwa_joint_1", "iiwa_joint_2", "iiwa_joint_3", "iiwa_joint_4", "iiwa_joint_5", "iiwa_joint_6", "iiwa_joint_7"}},
      {"elastic", {{"default", {{"type", "linear"}, {"k", {1000, 1000, 600, 600, 200, 150, 100}}}}}}};
  std::ofstream(dir / "least.json") << model.dump();
  return dir / "least.json";
}

TEST(ServeWarnings, EachModelsWarningsArePrintedOneLineEach) {
  const fs::path models = scratch_dir("serve_warnings");
  least_model(models);
  std::vector<std::string> problems;
  const app::ModelRegistry registry = app::ModelRegistry::scan(models, problems);
  ASSERT_EQ(registry.entries().size(), 1u);
  std::ostringstream out;
  app::print_model_warnings(registry, out);
  const std::vector<InputWarning>& warnings = registry.entries()[0]->warnings;
  ASSERT_FALSE(warnings.empty());
  const std::string text = out.str();
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), warnings.size()) << text;
  EXPECT_NE(text.find("nnm serve: warning: model 'least': gravity: "), std::string::npos) << text;
  EXPECT_NE(text.find("nnm serve: warning: model 'least': motor_pd"), std::string::npos) << text;
}

// Simulation and comparison results carry the robot's warnings and the simulation defaults, as `nnm simulate` prints.
TEST(SimulationResultWarnings, SimulationAndComparisonResultsListTheDefaultsTaken) {
  const Robot robot = load_robot(least_model(scratch_dir("sim_warnings")));
  ASSERT_FALSE(robot.simulation_defaults.empty());
  const nlohmann::json expected = api::simulation_warnings_json(robot);
  ASSERT_EQ(expected.size(), robot.warnings.size() + robot.simulation_defaults.size());
  bool motor_inertia = false;
  for (const nlohmann::json& warning : expected) motor_inertia |= warning["field"] == "motor_inertia";
  EXPECT_TRUE(motor_inertia) << expected.dump(1);
  EXPECT_EQ(api::simulation_result_to_json(SimulationResult{}, robot)["warnings"], expected);
  EXPECT_EQ(api::comparison_result_to_json(ComparisonResult{}, robot)["warnings"], expected);
}

// A run shorter than its metric windows says why its steady-state metrics and its power are null: in the result's
// warnings (which the page lists) and on nnm simulate's stderr, one line each.
TEST(SimulationResultWarnings, AShortRunNamesTheMetricWindowsItEndedBefore) {
  const fs::path dir = scratch_dir("short_run");
  nlohmann::json scenario = read_json(source("meshes/david_arm/scenarios/energy_pumping.json"));
  scenario["duration"] = 3.0;
  std::ofstream(dir / "short.json") << scenario.dump();
  const CommandOutput run = run_nnm("simulate --model " + source("meshes/david_arm/david_arm.json").string() +
                                    " --scenario " + (dir / "short.json").string() + " --out " +
                                    (dir / "short_result.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.text;
  EXPECT_NE(run.text.find("nnm simulate: warning: metrics.settle_time: the steady state starts at 5 s, after the 3 s"),
            std::string::npos)
      << run.text;
  EXPECT_NE(run.text.find("nnm simulate: warning: metrics.power_window: "), std::string::npos) << run.text;
  const nlohmann::json result = read_json(dir / "short_result.json");
  std::vector<std::string> fields;
  for (const nlohmann::json& warning : result["warnings"]) fields.push_back(warning["field"]);
  EXPECT_NE(std::find(fields.begin(), fields.end(), "metrics.settle_time"), fields.end()) << result["warnings"];
  EXPECT_NE(std::find(fields.begin(), fields.end(), "metrics.power_window"), fields.end()) << result["warnings"];
  EXPECT_TRUE(result["metrics"]["energy_error_ss"].is_null());
  EXPECT_TRUE(result["metrics"]["mechanical_power"].is_null());
}

}  // namespace
}  // namespace nnm::test
