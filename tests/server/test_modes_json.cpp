// The modes request mapping of `nnm modes` and POST /api/modes (docs/api.md): strict errors naming the field, the
// canonical form (identical requests hash alike), and the result JSON's shape (issue 3).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "engine/common/errors.hpp"
#include "server/api/modes_json.hpp"
#include "tests/support/david_arm.hpp"

namespace nnm::api {
namespace {

using test::david_arm;
using json = nlohmann::json;

std::string field_of_error(const json& body) {
  try {
    modes_request_from_json(body, david_arm());
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(ModesJson, MapsTheDocumentedRequests) {
  const ModesRequest preset = modes_request_from_json({{"model", "david_arm"}, {"preset", "candidate 1"}}, david_arm());
  EXPECT_TRUE(preset.setup.q_eq_rad.has_value());
  EXPECT_FALSE(preset.setup.theta_rad.has_value());
  EXPECT_NEAR((*preset.setup.q_eq_rad)(3), 79.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_TRUE(preset.generators.empty());  // all
  const ModesRequest values = modes_request_from_json(
      json::parse(R"({"model": "david_arm", "sigma_deg": 5, "q_eq_deg": [-26, 9, 7.5, 79], "generators": "all",
                      "max_energy": 5, "max_points": 50})"),
      david_arm());
  EXPECT_EQ(values.max_energy_J, 5.0);
  EXPECT_EQ(values.max_points, 50);
  const ModesRequest theta = modes_request_from_json(
      json::parse(R"({"model": "david_arm", "sigma_deg": [5, 5, 6, 6], "theta_deg": [-27, 10, 7, 81], "generators": [3, 1]})"),
      david_arm());
  EXPECT_TRUE(theta.setup.theta_rad.has_value());
  EXPECT_EQ(theta.generators, (std::vector<int>{1, 3}));
  EXPECT_NEAR(theta.setup.sigma_rad(2), 6.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(values.continuation.at_branch_point, BranchPointAction::continue_through);  // the default
  EXPECT_EQ(values.continuation.max_step_rad, ContinuationOptions{}.max_step_rad);
  EXPECT_EQ(modes_request_from_json({{"preset", "candidate 1"}, {"max_step", 0.05}}, david_arm()).continuation.max_step_rad,
            0.05);
  for (BranchPointAction action :
       {BranchPointAction::continue_through, BranchPointAction::stop, BranchPointAction::switch_branch}) {
    const json body = {{"preset", "candidate 1"}, {"at_branch_point", branch_point_action_name(action)}};
    EXPECT_EQ(modes_request_from_json(body, david_arm()).continuation.at_branch_point, action);
  }
}

TEST(ModesJson, RejectsBadFieldsNamingThem) {
  const json base = {{"preset", "candidate 1"}};
  auto with = [&](const char* key, json value) {
    json body = base;
    body[key] = std::move(value);
    return body;
  };
  EXPECT_EQ(field_of_error(with("colour", "red")), "colour");
  EXPECT_EQ(field_of_error(with("max_energy", "five")), "max_energy");
  EXPECT_EQ(field_of_error(with("max_energy", -1.0)), "max_energy");
  EXPECT_EQ(field_of_error(with("max_energy", 1e6)), "max_energy");
  EXPECT_EQ(field_of_error(with("max_energy", 1e-9)), "max_energy");  // below kMinModeEnergyJ
  EXPECT_EQ(field_of_error(with("max_energy", 1e-6)), "(no error)");
  EXPECT_EQ(field_of_error(with("max_energy", std::numeric_limits<double>::quiet_NaN())), "max_energy");
  EXPECT_EQ(field_of_error(with("max_points", 2.5)), "max_points");
  EXPECT_EQ(field_of_error(with("max_points", 0)), "max_points");
  EXPECT_EQ(field_of_error(with("generators", json::array({1, 5}))), "generators[1]");
  EXPECT_EQ(field_of_error(with("generators", json::array({2, 2}))), "generators[1]");
  EXPECT_EQ(field_of_error(with("generators", "some")), "generators");
  EXPECT_EQ(field_of_error(with("max_step", 0.0)), "max_step");
  EXPECT_EQ(field_of_error(with("max_step", 1e-5)), "max_step");
  EXPECT_EQ(field_of_error(with("max_step", 0.5)), "max_step");
  EXPECT_EQ(field_of_error(with("max_step", "small")), "max_step");
  EXPECT_EQ(field_of_error(with("at_branch_point", "jump")), "at_branch_point");
  EXPECT_EQ(field_of_error(with("at_branch_point", true)), "at_branch_point");
  EXPECT_EQ(field_of_error(with("sigma_deg", 5)), "sigma_deg");  // a preset brings its sigma
  EXPECT_EQ(field_of_error({{"preset", "candidate 9"}}), "preset");
  EXPECT_EQ(field_of_error({{"sigma_deg", 50}, {"q_eq_deg", {-26, 9, 7.5, 79}}}), "sigma_deg");
  EXPECT_EQ(field_of_error({{"sigma_deg", 5}, {"q_eq_deg", {-26, 9, 7.5}}}), "q_eq_deg");
  EXPECT_EQ(field_of_error({{"sigma_deg", 5}, {"q_eq_deg", {-26, 9, "x", 79}}}), "q_eq_deg[2]");
  EXPECT_EQ(field_of_error({{"sigma_deg", 5}}), "q_eq_deg");
}

TEST(ModesJson, CanonicalFormIsTheSameForTheSameComputation) {
  const json by_preset = {{"preset", "candidate 1"}};
  const json by_values = json::parse(R"({"sigma_deg": [5, 5, 5, 5], "q_eq_deg": [-26, 9, 7.5, 79],
                                         "generators": [4, 3, 2, 1], "max_energy": 10, "max_points": 50})");
  const json a = canonical_modes_json(modes_request_from_json(by_preset, david_arm()), "david_arm");
  const json b = canonical_modes_json(modes_request_from_json(by_values, david_arm()), "david_arm");
  EXPECT_EQ(a.dump(), b.dump());
  const json c = canonical_modes_json(
      modes_request_from_json({{"preset", "candidate 1"}, {"max_points", 20}}, david_arm()), "david_arm");
  EXPECT_NE(a.dump(), c.dump());
  const json switched = canonical_modes_json(
      modes_request_from_json({{"preset", "candidate 1"}, {"at_branch_point", "switch"}}, david_arm()), "david_arm");
  EXPECT_NE(a.dump(), switched.dump());
  const json denser = canonical_modes_json(
      modes_request_from_json({{"preset", "candidate 1"}, {"max_step", 0.1}}, david_arm()), "david_arm");
  EXPECT_NE(a.dump(), denser.dump());
  EXPECT_NE(a.dump(), canonical_modes_json(modes_request_from_json(by_preset, david_arm()), "other_model").dump());
}

TEST(ModesJson, ResultHasTheFieldsOfIssue3) {
  ModesRequest request =
      modes_request_from_json({{"preset", "candidate 1"}, {"generators", {3}}, {"max_points", 3}}, david_arm());
  const ModesResult result = compute_modes(david_arm(), request);
  const json out = modes_result_to_json(result, david_arm());
  for (const char* key : {"q", "theta", "V"}) EXPECT_TRUE(out["equilibrium"].contains(key)) << key;
  // The FSJ at sigma = 5 deg saturates at +-11.8 deg of deflection (david_arm.md, given to 0.1 deg).
  ASSERT_EQ(out["equilibrium"]["deflection_bound"].size(), 4u);
  for (const json& bound : out["equilibrium"]["deflection_bound"]) {
    EXPECT_NEAR(bound[0].get<double>() * 180.0 / std::numbers::pi, -11.8, 0.05);
    EXPECT_NEAR(bound[1].get<double>() * 180.0 / std::numbers::pi, 11.8, 0.05);
  }
  ASSERT_EQ(out["linear_modes"].size(), 4u);
  for (const char* key : {"index", "omega", "frequency_hz", "shape", "dominant_joint"})
    EXPECT_TRUE(out["linear_modes"][0].contains(key)) << key;
  ASSERT_EQ(out["generators"].size(), 1u);
  const json& g = out["generators"][0];
  EXPECT_EQ(g["index"], 3);
  EXPECT_EQ(g["stop_reason"], "point_budget");
  ASSERT_EQ(g["points"].size(), 3u);
  ASSERT_EQ(g["orbits"].size(), 3u);
  ASSERT_EQ(g["fourier"]["references"].size(), 3u);
  const json& p = g["points"][0];
  for (const char* key : {"energy", "q_plus", "q_minus", "period", "frequency_hz", "floquet", "stable", "max_deflection",
                          "within_limits", "within_deflection_bounds"})
    EXPECT_TRUE(p.contains(key)) << key;
  EXPECT_EQ(p, generator_point_to_json(result.generators[0].points[0]));
  EXPECT_EQ(p["floquet"].size(), 8u);
  EXPECT_EQ(p["floquet"][0].size(), 2u);  // [re, im]
  EXPECT_EQ(g["orbits"][0]["q"].size(), g["orbits"][0]["t"].size());
  EXPECT_EQ(g["orbits"][0]["palm"][0].size(), 3u);
  EXPECT_EQ(out["timing"]["points"], 3);
  // One CSV row per point plus the header; the orbit CSV one row per sample.
  const std::string csv = modes_csv(out);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string orbits = modes_orbits_csv(out, 3);
  EXPECT_EQ(std::count(orbits.begin(), orbits.end(), '\n'), 1 + 3 * static_cast<long>(g["orbits"][0]["t"].size()));
}

}  // namespace
}  // namespace nnm::api
