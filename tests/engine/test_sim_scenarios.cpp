// Scenario files (issue 4) through server/api/simulation_json and simulate(): a good scenario maps to the request it
// names (and a preset to the same canonical request as its values), bad ones fail with an InputError naming the field:
// unknown controller, unknown key, negative duration, NaN, wrong type, an energy above the generator's reach.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/sim/request_checks.hpp"
#include "engine/sim/simulate.hpp"
#include "server/api/simulation_json.hpp"
#include "support/david_arm.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

using test::david_arm;
using json = nlohmann::json;

json good_scenario() {
  return json::parse(R"({"model": "david_arm", "preset": "candidate 2",
    "initial": {"on_generator": 1, "energy": 2.0},
    "controller": {"type": "energy_pumping", "eps": 0.1, "target": {"generator": 1, "energy": 2.0}},
    "friction": "doubled", "duration": 3, "sample_rate": 250})");
}

// The InputError's field, or "" when none was thrown.
std::string failing_field(const json& scenario) {
  try {
    api::simulation_request_from_json(scenario, david_arm());
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(Scenario, MapsToTheRequestItNames) {
  const SimulationRequest r = api::simulation_request_from_json(good_scenario(), david_arm());
  const Preset& preset = david_arm().preset("candidate 2");
  EXPECT_EQ(r.setup.sigma_rad, preset.sigma_rad);
  EXPECT_EQ(r.setup.q_eq_rad, preset.q_eq_rad);
  EXPECT_EQ(r.initial.kind, InitialState::Kind::on_generator);
  EXPECT_EQ(r.initial.mode.generator, 1);
  ASSERT_TRUE(std::holds_alternative<EnergyPumpingParams>(r.controller.params));
  EXPECT_EQ(std::get<EnergyPumpingParams>(r.controller.params).eps, 0.1);
  EXPECT_FALSE(std::get<EnergyPumpingParams>(r.controller.params).velocity_scale_rad2_s.has_value());
  ASSERT_TRUE(r.controller.target.has_value());
  EXPECT_EQ(r.controller.target->energy_J, 2.0);
  EXPECT_EQ(r.friction.motor_Nms_rad, 2.0 * david_arm().motor_friction_Nms_rad);  // "doubled" (study 4.21)
  EXPECT_EQ(r.friction.link_Nms_rad, 2.0 * david_arm().link_friction_Nms_rad);
  EXPECT_EQ(r.duration_s, 3.0);
  EXPECT_EQ(r.sample_rate_Hz, 250.0);
  // The preset and its values (in degrees) are one computation: the same canonical request.
  json explicit_values = good_scenario();
  explicit_values.erase("preset");
  explicit_values["sigma_deg"] = 5;
  explicit_values["q_eq_deg"] = {-30, 10, -10, 100};
  const SimulationRequest same = api::simulation_request_from_json(explicit_values, david_arm());
  const json canonical = api::canonical_simulation_json(r, "david_arm");
  const json canonical_same = api::canonical_simulation_json(same, "david_arm");
  // Degrees to radians rounds the same way in the model file and here: equal to the last bit.
  EXPECT_EQ(canonical.dump(), canonical_same.dump());
  json other = explicit_values;
  other["duration"] = 4;
  EXPECT_NE(api::canonical_simulation_json(api::simulation_request_from_json(other, david_arm()), "david_arm").dump(),
            canonical.dump());
}

TEST(Scenario, BadScenariosNameTheirField) {
  json s = good_scenario();
  s["controller"]["type"] = "pid";
  EXPECT_EQ(failing_field(s), "controller.type");

  s = good_scenario();
  s["duration"] = -1;
  EXPECT_EQ(failing_field(s), "duration");

  s = good_scenario();
  s["sample_rate"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(failing_field(s), "sample_rate");

  s = good_scenario();
  s["controller"]["eps"] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(failing_field(s), "controller.eps");

  s = good_scenario();
  s["duration"] = "10";
  EXPECT_EQ(failing_field(s), "duration");

  s = good_scenario();
  s["impacts"] = {{"z", -0.4}, {"stiffness", 100}};
  EXPECT_EQ(failing_field(s), "impacts.stiffness");

  s = good_scenario();
  s["controller"]["target"] = {{"generator", 1.5}, {"energy", 2.0}};
  EXPECT_EQ(failing_field(s), "controller.target.generator");

  s = good_scenario();
  s["q_eq_deg"] = {1, 2, 3, 4};  // with the preset
  EXPECT_EQ(failing_field(s), "preset");

  s = good_scenario();
  s["friction"] = "tripled";
  EXPECT_EQ(failing_field(s), "friction");

  s = good_scenario();
  s["initial"] = {{"at", "home"}};
  EXPECT_EQ(failing_field(s), "initial.at");

  // Issue f-sim 5 and 8: a plate needs its height (no default one the palm may already be inside), and a scenario
  // that is not an object names the scenario.
  s = good_scenario();
  s["impacts"] = json::object();
  try {
    check_simulation_request(david_arm(), api::simulation_request_from_json(s, david_arm()));
    ADD_FAILURE() << "a plate without its height was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "impacts.z");
  }
  EXPECT_EQ(failing_field(json::array()), "scenario");
  EXPECT_EQ(failing_field(json("candidate 1")), "scenario");
}

// Issue f-sim 6: a normal's length is no part of the canonical request (the cache key), however large or small.
TEST(Scenario, PlateNormalsOfAnyLengthShareTheirCanonicalPlate) {
  const auto canonical_plate = [](const json& normal) {
    json s = good_scenario();
    s["impacts"] = {{"point", {0.0, 0.0, -0.6}}, {"normal", normal}};
    return api::canonical_simulation_json(api::simulation_request_from_json(s, david_arm()), "david_arm")["impacts"];
  };
  const json unit = canonical_plate({0.0, 0.0, 1.0});
  EXPECT_EQ(canonical_plate({0.0, 0.0, 1e160}), unit);
  EXPECT_EQ(canonical_plate({0.0, 0.0, 1e-300}), unit);
  EXPECT_NE(canonical_plate({-1e308, -1e308, 0.0}), canonical_plate({0.0, 0.0, 1e160}));
}

TEST(Scenario, EnergyBelowTheModesLowestLimitIsAnInputError) {
  json s = good_scenario();
  s["controller"]["target"] = {{"generator", 1}, {"energy", 1e-9}};  // below kMinModeEnergyJ
  try {
    check_simulation_request(david_arm(), api::simulation_request_from_json(s, david_arm()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "controller.target.energy");
    EXPECT_NE(e.reason().find("1e-08 .. 10000 J"), std::string::npos) << e.reason();
  }
}

TEST(Scenario, EnergyAboveTheGeneratorsReachIsAnInputError) {
  // Candidate 2's mode 3 ends at a deflection bound near 3 J (joint 'elbow'): 20 J cannot be served.
  json s = good_scenario();
  s["initial"] = {{"at", "equilibrium"}};
  s["controller"]["target"] = {{"generator", 3}, {"energy", 20.0}};
  const SimulationRequest request = api::simulation_request_from_json(s, david_arm());
  try {
    simulate(david_arm(), request, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "controller.target.energy");
    EXPECT_NE(e.reason().find("above the reach of generator 3"), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find("deflection"), std::string::npos) << e.reason();
  }
}

TEST(Scenario, ExampleScenarioFilesAreValid) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::david_dir() / "scenarios")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream file(entry.path());
    EXPECT_NO_THROW(api::simulation_request_from_json(json::parse(file), david_arm())) << entry.path();
    ++files;
  }
  EXPECT_GE(files, 8);
}

TEST(Scenario, ResultJsonAndCsv) {
  json s = good_scenario();
  s["controller"] = {{"type", "pd_hold"}};
  s["initial"] = {{"at", "equilibrium"}};
  s["duration"] = 0.5;
  s["sample_rate"] = 20;
  const SimulationResult result = simulate(david_arm(), api::simulation_request_from_json(s, david_arm()), {});
  const json out = api::simulation_result_to_json(result, david_arm());
  ASSERT_EQ(out["frames"]["t"].size(), 11u);  // t = 0, 0.05, .., 0.5
  EXPECT_EQ(out["frames"]["q"][0].size(), 4u);
  EXPECT_TRUE(out["frames"]["E_d"][0].is_null());  // no target
  EXPECT_EQ(out["stop"]["reason"], "completed");
  EXPECT_TRUE(out["metrics"]["energy_error_ss"].is_null());
  const std::string csv = api::simulation_csv(out);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 12);  // header + 11 frames
  EXPECT_EQ(csv.rfind("t,q_shoulder_1,q_shoulder_2,q_upper_arm,q_elbow,qd_shoulder_1", 0), 0u);
}

}  // namespace
}  // namespace nnm
