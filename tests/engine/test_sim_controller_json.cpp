// Every controller's parameters through the scenario API: read -> write -> read gives the same canonical request, and
// two requests differing in any one controller parameter have different canonical forms (different cache keys).
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <variant>

#include "engine/common/errors.hpp"
#include "engine/sim/simulate.hpp"
#include "server/api/simulation_json.hpp"
#include "support/david_arm.hpp"

namespace nnm {
namespace {

using test::david_arm;
using json = nlohmann::json;

// One controller object per ControllerParams alternative, in its order, every parameter away from its default.
constexpr const char* kControllerSamples[] = {
    R"({"type": "free", "d": 0.3, "motor_hold": "pd", "kp": 7000, "kd": [90, 90, 80, 80],
        "target": {"generator": 2, "energy": 0.5}})",
    R"({"type": "link_damping_regulation", "K_E": 0.5, "motor_hold": "pd", "kp": 7000, "kd": 90,
        "target": {"generator": 2, "energy": 0.5}})",
    R"({"type": "pd_hold", "theta_d_deg": [-20, 10, 5, 70], "kp": 7000, "kd": 90})",
    R"({"type": "energy_pumping", "eps": 0.3, "v_s": 2.5, "kp": 7000, "kd": 90, "target": {"generator": 1, "energy": 1.5}})",
    R"({"type": "esp_tracking", "D": 7, "K_theta": 300, "D_theta": 15, "compensate_friction": false,
        "target": {"generator": 3, "energy": 0.25}})",
    R"({"type": "non_modal", "kp": 7000, "kd": 90, "target": {"generator": 3, "energy": 0.25}})",
    R"({"type": "esp_damping_regulation", "K_E": 12, "K_theta": 300, "D_theta": 15, "compensate_friction": false,
        "target": {"generator": 1, "energy": 0.5}})",
};
static_assert(std::size(kControllerSamples) == std::variant_size_v<ControllerParams>,
              "a sample for every controller");

json canonical_with(const json& controller) {
  const json scenario = {{"preset", "candidate 1"}, {"controller", controller}};
  return api::canonical_simulation_json(api::simulation_request_from_json(scenario, david_arm()), "david_arm");
}

// The canonical controller written back as a scenario's controller: its SI set point in degrees, no empty fields.
json as_scenario_controller(json written) {
  const std::vector<double> theta_d_rad = written["theta_d_rad"];
  written.erase("theta_d_rad");
  if (!theta_d_rad.empty()) {
    json deg = json::array();
    for (double x : theta_d_rad) deg.push_back(x * 180.0 / std::numbers::pi);
    written["theta_d_deg"] = deg;
  }
  for (auto it = written.begin(); it != written.end();)
    it = it->is_null() || (it->is_array() && it->empty()) ? written.erase(it) : std::next(it);
  return written;
}

// The value changed: integers by one (mode numbers stay valid), other numbers by half, flags flipped, holds swapped.
json perturbed(const json& value) {
  if (value.is_boolean()) return !value.get<bool>();
  if (value.is_string()) return value == "pd" ? "locked" : "pd";
  if (value.is_number_integer()) return value.get<int>() + 1;
  if (value.is_number()) return 1.5 * value.get<double>();
  json out = value;
  for (auto& item : out.items()) item.value() = perturbed(item.value());
  return out;
}

TEST(ControllerJson, EveryControllerRoundTripsAndEveryParameterIsInTheCacheKey) {
  for (std::size_t i = 0; i < std::size(kControllerSamples); ++i) {
    const json sample = json::parse(kControllerSamples[i]);
    SCOPED_TRACE(sample.dump());
    const SimulationRequest request =
        api::simulation_request_from_json({{"preset", "candidate 1"}, {"controller", sample}}, david_arm());
    EXPECT_EQ(request.controller.params.index(), i);
    EXPECT_EQ(controller_type_name(request.controller.params), sample["type"].get<std::string>());
    const json canonical = canonical_with(sample);
    json again = canonical_with(as_scenario_controller(canonical["controller"]));
    // The set point went through degrees: equal to rounding; everything else exactly.
    const std::vector<double> theta_d = canonical["controller"]["theta_d_rad"], theta_d_again = again["controller"]["theta_d_rad"];
    ASSERT_EQ(theta_d_again.size(), theta_d.size());
    for (std::size_t j = 0; j < theta_d.size(); ++j) EXPECT_NEAR(theta_d_again[j], theta_d[j], 1e-15);
    again["controller"]["theta_d_rad"] = canonical["controller"]["theta_d_rad"];
    EXPECT_EQ(again, canonical);
    for (const auto& item : sample.items()) {
      if (item.key() == "type") continue;
      json changed = sample;
      changed[item.key()] = perturbed(item.value());
      EXPECT_NE(canonical_with(changed)["controller"], canonical["controller"]) << "parameter " << item.key();
    }
  }
}

TEST(ControllerJson, AnUnknownTypeNamesEveryKnownOne) {
  try {
    api::simulation_request_from_json({{"preset", "candidate 1"}, {"controller", {{"type", "bang_bang"}}}},
                                      david_arm());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "controller.type");
    for (const char* sample : kControllerSamples)
      EXPECT_NE(e.reason().find(json::parse(sample)["type"].get<std::string>()), std::string::npos) << e.reason();
  }
}

}  // namespace
}  // namespace nnm
