// The design spec of `nnm design` (issue 11): the documented shapes of sigma_deg, q_eq_deg / theta_deg and target map
// to DesignSpec, strict errors name the JSON path, and the result JSON has the documented keys; the CLI refuses a bad
// spec with one line and a non-zero exit; a grid is read, refuses the search's options, and its CSV has a row per
// point.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/common/errors.hpp"
#include "server/api/design_json.hpp"
#include "tests/support/david_arm.hpp"
#include "tests/support/test_constants.hpp"

namespace nnm::api {
namespace {

using test::david_arm;
using json = nlohmann::json;

using test::kRad;

json base_spec() {
  return json::parse(R"({"sigma_deg": [[0, 10], 5, [2, 8], 6], "q_eq_deg": [[-35, -20], 9, [-15, 15], 79],
                         "target": {"energy": 0.5, "frequency_hz": 2, "palm_direction": [0, 0, 1]}, "samples": 8})");
}

std::string field_of_error(const json& body) {
  try {
    design_spec_from_json(body, david_arm());
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(DesignJson, MapsTheDocumentedShapes) {
  const DesignSpec spec = design_spec_from_json(base_spec(), david_arm());
  EXPECT_FALSE(spec.space.sigma_shared);
  EXPECT_EQ(spec.space.equilibrium, DesignEquilibrium::link);
  EXPECT_NEAR(spec.space.sigma_rad[0].upper, 10 * kRad, 1e-15);
  EXPECT_TRUE(spec.space.sigma_rad[1].fixed());
  EXPECT_NEAR(spec.space.equilibrium_rad[0].lower, -35 * kRad, 1e-15);
  EXPECT_TRUE(spec.space.equilibrium_rad[3].fixed());
  EXPECT_EQ(*spec.target.frequency_hz, 2.0);
  EXPECT_EQ(*spec.target.palm_direction_W, Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(spec.target.stable.has_value());
  EXPECT_TRUE(spec.target.generators.empty());
  EXPECT_EQ(spec.samples, 8);

  json shared = base_spec();
  shared["sigma_deg"] = {2, 8};  // a shared range
  shared.erase("q_eq_deg");
  shared["theta_deg"] = {-27, 10, 7, [] { return json::array({70, 90}); }()};
  shared["target"]["generators"] = {3, 1};
  shared["target"]["weights"] = {{"straightness", 0.5}};
  const DesignSpec s = design_spec_from_json(shared, david_arm());
  EXPECT_TRUE(s.space.sigma_shared);
  EXPECT_NEAR(s.space.sigma_rad[3].upper, 8 * kRad, 1e-15);
  EXPECT_EQ(s.space.equilibrium, DesignEquilibrium::motors);
  EXPECT_EQ(s.target.generators, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.target.weights.straightness, 0.5);
}

TEST(DesignJson, RejectsBadSpecsNamingThePath) {
  auto with = [](const std::string& pointer, json value) {
    json body = base_spec();
    body[json::json_pointer(pointer)] = std::move(value);
    return field_of_error(body);
  };
  EXPECT_EQ(with("/colour", 1), "colour");
  EXPECT_EQ(with("/target/colour", 1), "target.colour");
  EXPECT_EQ(with("/target/weights", {{"speed", 1}}), "target.weights.speed");
  EXPECT_EQ(with("/sigma_deg/0", {8, 2}), "sigma_deg[0]");            // empty range
  EXPECT_EQ(with("/sigma_deg/2", {2, 11}), "sigma_deg[2]");           // beyond the FSJ's sigma_max
  EXPECT_EQ(with("/q_eq_deg/2", {-15, 500}), "q_eq_deg[2]");          // outside the joint limits
  EXPECT_EQ(with("/q_eq_deg/2", {-15, "a"}), "q_eq_deg[2][1]");
  EXPECT_EQ(with("/q_eq_deg", {1, 2}), "q_eq_deg");                   // not one per joint
  EXPECT_EQ(with("/target/palm_direction", {0, 0, 0}), "target.palm_direction");
  EXPECT_EQ(with("/target/palm_direction", {0, 1}), "target.palm_direction");
  EXPECT_EQ(with("/target/energy", -1), "target.energy");
  EXPECT_EQ(with("/target/generators", {7}), "target.generators[0]");
  EXPECT_EQ(with("/samples", 0), "samples");
  EXPECT_EQ(with("/continued", 0), "continued");  // not a silent "automatic": leave it out for that
  EXPECT_EQ(with("/target/palm_direction", {1e-200, 1e-200, 0}), "(no error)");  // its norm underflows, stableNorm's not
  EXPECT_EQ(with("/target/palm_direction", {1e308, 1e308, 0}), "(no error)");
  EXPECT_EQ(with("/seed", -1), "seed");
  json both = base_spec();
  both["theta_deg"] = {0, 0, 0, 0};
  EXPECT_EQ(field_of_error(both), "q_eq_deg");
  json no_target = base_spec();
  no_target.erase("target");
  EXPECT_EQ(field_of_error(no_target), "target");
}

TEST(DesignJson, CanonicalSpecHoldsTheContinuedCountThatRuns) {
  // 8 samples, the default refine 3: max(1, 3, 8 / 4) = 3, the same count and so the same cache key as "continued": 3
  EXPECT_EQ(canonical_design_json(design_spec_from_json(base_spec(), david_arm()), "m")["continued"], 3);
  json explicit_count = base_spec();
  explicit_count["continued"] = 3;
  EXPECT_EQ(canonical_design_json(design_spec_from_json(explicit_count, david_arm()), "m"),
            canonical_design_json(design_spec_from_json(base_spec(), david_arm()), "m"));
}

TEST(DesignJson, ReadsAGridAndRefusesTheSearchOptionsWithIt) {
  json body = base_spec();
  body.erase("samples");
  body["sigma_deg"][2] = 5;
  body["q_eq_deg"][0] = -26;  // two ranged variables left: sigma_deg[0] and q_eq_deg[2]
  body["grid"] = {4, 3};
  const DesignSpec spec = design_spec_from_json(body, david_arm());
  EXPECT_EQ(spec.grid, (std::vector<int>{4, 3}));
  EXPECT_EQ(canonical_design_json(spec, "m")["grid"], json::array({4, 3}));
  EXPECT_FALSE(canonical_design_json(design_spec_from_json(base_spec(), david_arm()), "m").contains("grid"));

  auto with = [&](const std::string& key, json value) {
    json bad = body;
    bad[key] = std::move(value);
    return field_of_error(bad);
  };
  EXPECT_EQ(with("grid", {4}), "grid");  // two ranged variables, one entry
  EXPECT_EQ(with("grid", {4, 65}), "grid[1]");
  EXPECT_EQ(with("grid", {4, 2.5}), "grid[1]");
  EXPECT_EQ(with("grid", "4"), "grid");
  EXPECT_EQ(with("grid", json::array()), "grid");
  for (const char* key : {"samples", "refine", "continued", "polish_evaluations"}) EXPECT_EQ(with(key, 2), key);
}

TEST(DesignJson, CsvOfAGridHasOneRowPerPointWithItsIndices) {
  DesignSample reached, failed;
  reached.index = 0;
  reached.grid_index = {0, 1};
  reached.continued = true;
  reached.setup.request.sigma_rad = Eigen::Vector4d::Constant(5 * kRad);
  reached.setup.request.q_eq_rad = Eigen::Vector4d(-26, 9, 7.5, 79) * kRad;
  reached.setup.equilibrium = Equilibrium{*reached.setup.request.q_eq_rad, *reached.setup.request.q_eq_rad};
  reached.mode = DesignEvaluation{};
  reached.mode->generator = 1;
  reached.mode->frequency_hz = 2.5;
  failed = reached;
  failed.index = 1;
  failed.grid_index = {1, 1};
  failed.mode.reset();
  failed.setup.equilibrium.reset();
  DesignResult result;
  result.samples = {reached, failed};
  result.candidates = {reached};
  const json out = design_result_to_json(result, david_arm());
  EXPECT_EQ(out["samples"][1]["grid_index"], json::array({1, 1}));
  EXPECT_EQ(out["samples"][1], design_sample_to_json(failed));
  std::istringstream csv(design_csv(out));
  std::string header, first, second;
  std::getline(csv, header), std::getline(csv, first), std::getline(csv, second);
  EXPECT_EQ(header.rfind("grid_i,grid_j,index,generator,energy,frequency_hz,", 0), 0u) << header;
  EXPECT_EQ(first.rfind("0,1,0,1,0,2.5,", 0), 0u) << first;
  EXPECT_EQ(second.rfind("1,1,1,,,,", 0), 0u) << second;  // no mode: empty cells
  const auto cells = [](const std::string& line) { return std::count(line.begin(), line.end(), ','); };
  EXPECT_EQ(cells(first), cells(header));
  EXPECT_EQ(cells(second), cells(header));
  EXPECT_FALSE(csv >> header);  // two points, two rows

  result.samples[0].grid_index.clear();  // a search: one row per candidate, rank first
  EXPECT_EQ(design_csv(design_result_to_json(result, david_arm())).rfind("rank,index,generator,", 0), 0u);
}

TEST(DesignJson, ResultHasTheDocumentedKeys) {
  DesignSample candidate;
  candidate.index = 3;
  candidate.continued = true;
  candidate.setup.request.sigma_rad = Eigen::Vector4d::Constant(5 * kRad);
  candidate.setup.request.q_eq_rad = Eigen::Vector4d(-26, 9, 7.5, 79) * kRad;
  candidate.setup.equilibrium = Equilibrium{*candidate.setup.request.q_eq_rad, Eigen::Vector4d(-27, 10, 7, 81) * kRad};
  candidate.mode = DesignEvaluation{};
  candidate.mode->generator = 2;
  candidate.mode->frequency_hz = 2.1;
  DesignSample failed;
  failed.index = 4;
  failed.setup.request = candidate.setup.request;
  failed.failure = "no equilibrium";
  DesignResult result;
  result.candidates = {candidate};
  result.samples = {candidate, failed};
  result.evaluations = 1;
  const json out = design_result_to_json(result, david_arm());
  EXPECT_TRUE(out["found"].get<bool>());
  const json& c = out["candidates"][0];
  for (const char* key : {"sigma_deg", "q_eq_deg", "theta_deg", "generator", "energy", "frequency_hz", "palm_direction",
                          "direction_error_deg", "stroke_m", "straightness", "stable", "score", "terms"})
    EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_NEAR(c["q_eq_deg"][3].get<double>(), 79.0, 1e-12);
  EXPECT_EQ(c["generator"], 2);
  EXPECT_TRUE(out["samples"][1]["theta_deg"].is_null());
  EXPECT_TRUE(out["samples"][1]["mode"].is_null());
  EXPECT_EQ(out["samples"][1]["failure"], "no equilibrium");
  EXPECT_EQ(out["timing"]["evaluations"], 1);
  EXPECT_EQ(out["timing"]["processes"], 1);
}

TEST(DesignJson, CliRefusesABadSpecWithOneLine) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("nnm_design_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  json spec = base_spec();
  spec["target"]["palm_direction"] = {0, 0, 0};
  std::ofstream(dir / "spec.json") << spec.dump();
  const std::string command = std::string(NNM_BINARY) + " design --model " + NNM_SOURCE_DIR +
                              "/meshes/david_arm/david_arm.json --spec " + (dir / "spec.json").string() + " --out " +
                              (dir / "out.json").string() + " 2> " + (dir / "err.txt").string();
  const int status = std::system(command.c_str());
  EXPECT_NE(status, 0);
  std::ifstream err(dir / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("target.palm_direction"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));  // refused before anything is written
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace nnm::api
