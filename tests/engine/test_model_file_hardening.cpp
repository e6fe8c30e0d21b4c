// Model files that used to load wrong: a device or directory as the file, URDF numbers urdfdom read as 0, a locked
// joint beyond its limits, absurd spring magnitudes, an axis whose norm overflows, presets without sigma_deg or name.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "engine/model/robot.hpp"
#include "engine/model/text_file.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch() { return test::process_scratch_dir("model_hardening"); }

std::string read_text(const fs::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The David-like arm's model file, its URDF with `from` replaced by `to` (once, which must be found).
json david_model(const std::string& name, const std::string& from = "", const std::string& to = "") {
  json model = json::parse(read_text(test::david_dir() / "david_arm.json"));
  std::string urdf = read_text(test::david_dir() / "david_arm.urdf");
  if (!from.empty()) {
    const std::size_t at = urdf.find(from);
    if (at == std::string::npos) throw std::logic_error("'" + from + "' not in the URDF");
    urdf.replace(at, from.size(), to);
  }
  const fs::path urdf_path = scratch() / (name + ".urdf");
  std::ofstream(urdf_path) << urdf;
  model["urdf"] = urdf_path.string();
  return model;
}

fs::path scratch_model_file(const std::string& name, const json& model) {
  const fs::path path = scratch() / (name + ".json");
  std::ofstream(path) << model.dump(2);
  return path;
}

// The only error of checking `model`.
InputError only_error(const std::string& name, const json& model) {
  const ModelCheck check = check_model_file(scratch_model_file(name, model));
  if (check.errors.size() != 1) {
    std::string all;
    for (const InputError& e : check.errors) all += std::string(e.what()) + "; ";
    throw std::logic_error(name + ": expected one error, got " + std::to_string(check.errors.size()) + ": " + all);
  }
  return check.errors[0];
}

TEST(ModelFileHardening, ADeviceADirectoryOrAnOversizedFileIsRefusedNamingModel) {
  for (const fs::path& path : {fs::path("/dev/zero"), scratch()}) {
    const ModelCheck check = check_model_file(path);  // /dev/zero used to be read for ever
    ASSERT_EQ(check.errors.size(), 1u) << path;
    EXPECT_EQ(check.errors[0].field(), "model");
    EXPECT_NE(check.errors[0].reason().find("is not a regular file"), std::string::npos) << check.errors[0].reason();
  }
  const fs::path big = scratch() / "big.json";
  std::ofstream(big) << std::string(kMaxModelFileBytes + 1, ' ');
  const ModelCheck check = check_model_file(big);
  ASSERT_EQ(check.errors.size(), 1u);
  EXPECT_EQ(check.errors[0].field(), "model");
  EXPECT_NE(check.errors[0].reason().find("over the limit of 1 MiB"), std::string::npos) << check.errors[0].reason();
}

TEST(ModelFileHardening, AUrdfThatIsADirectoryIsRefusedNamingUrdf) {
  json model = david_model("dir_urdf");
  model["urdf"] = scratch().string();
  const InputError error = only_error("dir_urdf", model);
  EXPECT_EQ(error.field(), "urdf");
  EXPECT_NE(error.reason().find("is not a regular file"), std::string::npos) << error.reason();
}

TEST(ModelFileHardening, AnUnparsableUrdfMassIsRefusedNotReadAsZero) {
  for (const char* mass : {"nan", "inf", "1e999", "2.5abc", "", " 2.5 ", "0x2"}) {
    const json model = david_model("mass", "<mass value=\"2.5\"/>", std::string("<mass value=\"") + mass + "\"/>");
    const InputError error = only_error("mass", model);
    EXPECT_EQ(error.field(), "link 'upper_arm_link' inertial.mass") << mass;
    EXPECT_EQ(error.reason(), "'" + std::string(mass) + "' is not a finite number");
  }
}

TEST(ModelFileHardening, TheOtherNumericUrdfAttributesAreReadStrictlyToo) {
  const std::pair<const char*, const char*> cases[][2] = {
      {{"ixx=\"0.0203\"", "ixx=\"1e999\""}, {"link 'upper_arm_link' inertial.inertia.ixx", "'1e999' is not a finite number"}},
      {{"<origin xyz=\"0 0 -0.15\"", "<origin xyz=\"0 0 -0.15x\""},
       {"link 'upper_arm_link' inertial.origin.xyz", "'-0.15x' in '0 0 -0.15x' is not a finite number"}},
      {{"<origin xyz=\"0 0 -0.30\" rpy=\"0 0 0\"", "<origin xyz=\"0 0 -0.30\" rpy=\"0 0\""},
       {"joint 'elbow' origin.rpy", "'0 0' must be three numbers"}},
      {{"upper=\"2.46091424531\"", "upper=\"2.46 rad\""}, {"joint 'elbow' limit.upper", "'2.46 rad' is not a finite number"}},
  };
  for (const auto& [edit, expected] : cases) {
    const InputError error = only_error("attribute", david_model("attribute", edit.first, edit.second));
    EXPECT_EQ(error.field(), expected.first) << edit.second;
    EXPECT_EQ(error.reason(), expected.second) << edit.second;
  }
}

TEST(ModelFileHardening, AnAxisWhoseNormOverflowsIsNormalisedAndAZeroAxisRefused) {
  const std::string elbow_axis = "<axis xyz=\"0 -1 0\"/>\n    <limit lower=\"-0.541052068118\"";
  const Robot robot = load_robot(scratch_model_file(
      "huge_axis", david_model("huge_axis", elbow_axis, "<axis xyz=\"0 -1e300 0\"/>\n    <limit lower=\"-0.541052068118\"")));
  // Exact: stableNormalized divides by the largest entry first, so (0, -1e300, 0) becomes (0, -1, 0) with no rounding.
  EXPECT_EQ(robot.rigid.bodies[3].axis_J, Eigen::Vector3d(0.0, -1.0, 0.0));
  const InputError error = only_error(
      "zero_axis", david_model("zero_axis", elbow_axis, "<axis xyz=\"0 0 0\"/>\n    <limit lower=\"-0.541052068118\""));
  EXPECT_EQ(error.field(), "joint 'elbow' axis");
}

TEST(ModelFileHardening, ALockedJointOutsideItsLimitsIsRefusedWithTheLimits) {
  for (const double elbow_rad : {10.0, 1e300}) {
    json model = david_model("locked");
    model["joints"] = {"shoulder_1", "shoulder_2", "upper_arm"};
    model["locked"] = {{"elbow", elbow_rad}};
    model["motor_inertia"] = {0.3, 0.3, 0.2};
    model["friction"] = {{"motor", 1}, {"link", 0.1}};
    model["motor_pd"] = {{"kp", 8000}, {"kd", 100}};
    model["tcp"] = {{"link", "upper_arm_link"}};
    model["presets"] = {{{"name", "p"}, {"sigma_deg", 5}, {"q_eq_deg", {-26, 9, 7.5}}}};
    const InputError error = only_error("locked", model);
    EXPECT_EQ(error.field(), "locked.elbow");
    EXPECT_NE(error.reason().find(" rad is outside joint 'elbow''s limits -0.541052 .. 2.46091 rad"),
              std::string::npos) << error.reason();
  }
  json inside = david_model("locked_inside");
  inside["joints"] = {"shoulder_1", "shoulder_2", "upper_arm"};
  inside["locked"] = {{"elbow", 2.46091424531}};  // the upper limit itself is allowed
  inside["motor_inertia"] = {0.3, 0.3, 0.2};
  inside["friction"] = {{"motor", 1}, {"link", 0.1}};
  inside["tcp"] = {{"link", "upper_arm_link"}};
  inside["presets"] = {{{"name", "p"}, {"sigma_deg", 5}, {"q_eq_deg", {-26, 9, 7.5}}}};
  EXPECT_TRUE(check_model_file(scratch_model_file("locked_inside", inside)).errors.empty());
}

TEST(ModelFileHardening, SpringMagnitudesBeyondThePhysicalRangesAreRefusedNamingTheField) {
  const std::pair<json, const char*> cases[] = {
      {{{"type", "linear"}, {"k", 1e-300}}, "elastic.default.k"},
      {{{"type", "linear"}, {"k", 1e300}}, "elastic.default.k"},
      {{{"type", "linear"}, {"k", 1.0000001e8}}, "elastic.default.k"},
  };
  for (const auto& [element, field] : cases) {
    json model = david_model("spring");
    model["elastic"]["default"] = element;
    const InputError error = only_error("spring", model);
    EXPECT_EQ(error.field(), field) << element.dump();
    EXPECT_NE(error.reason().find("outside the physical range 0.001 .. 1e+08 N m/rad"), std::string::npos) << error.reason();
  }
  // Just past the bound, the value is printed as given, not rounded to the bound's 6 digits.
  json past = david_model("past");
  past["elastic"]["default"] = {{"type", "linear"}, {"k", 1.0000001e8}};
  EXPECT_NE(only_error("past", past).reason().find("stiffness 100000010 N m/rad"), std::string::npos);
  for (const char* key : {"R", "a", "x_max", "sigma_max_deg"}) {
    json model = david_model("fsj");
    model["elastic"]["default"][key] = 1e300;
    const InputError error = only_error("fsj", model);
    EXPECT_EQ(error.field(), std::string("elastic.default.") + key);
    EXPECT_NE(error.reason().find("outside the physical range"), std::string::npos) << error.reason();
  }
  json ends = david_model("ends");
  ends["elastic"]["default"] = {{"type", "linear"}, {"k", {1e-3, 1e8, 1e8, 1e-3}}};  // the range's ends are allowed
  EXPECT_TRUE(check_model_file(scratch_model_file("ends", ends)).errors.empty());
}

// Tables and polynomials are bounded by their own numbers, so each number is held to a range: deflections within a
// turn, torques within 1e8 N m, slopes (secants, a polynomial's derivative) within the linear spring's 1e8 N m/rad.
TEST(ModelFileHardening, TableAndPolynomialMagnitudesBeyondThePhysicalRangesAreRefusedNamingTheField) {
  const auto table = [](json points) {
    return json{{"type", "table"}, {"rows", {{{"sigma_deg", 0}, {"points", points}}}}};
  };
  const auto polynomial = [](json coefficients, json range) {
    return json{{"type", "polynomial"}, {"coefficients", coefficients}, {"range", range}};
  };
  const struct {
    json element;
    const char* field;
    const char* reason;
  } cases[] = {
      {table({{-7.0, -10}, {0, 0}, {0.1, 10}}), "elastic.default.rows[0].points[0]", "deflection -7 rad is outside"},
      {table({{-0.1, -10}, {0, 0}, {1e300, 1e3}}), "elastic.default.rows[0].points[2]", "deflection 1e+300 rad"},
      {table({{-0.1, -2e8}, {0, 0}, {0.1, 10}}), "elastic.default.rows[0].points[0]", "torque -2e+08 N m"},
      {table({{-0.1, -10}, {0, 0}, {1e-300, 10}}), "elastic.default.rows[0].points[2]", "secant stiffness"},
      {polynomial({0, 10}, {-7, 1}), "elastic.default.range", "phi_min -7 rad"},
      {polynomial({0, 10}, {-1, 1e300}), "elastic.default.range", "phi_max 1e+300 rad"},
      {polynomial({0, 1e300}, {-0.1, 0.1}), "elastic.default.coefficients", "largest stiffness on the range, 1e+300"},
      {polynomial({0, 10, 0, 1e8}, {-1, 1}), "elastic.default.coefficients", "largest stiffness on the range, 300000010 N m/rad"},
      {polynomial({1e9, 1}, {-0.1, 0.1}), "elastic.default.coefficients", "torque at phi_min 999999999.9 N m"},
  };
  for (const auto& c : cases) {
    json model = david_model("curve");
    model["elastic"]["default"] = c.element;
    const InputError error = only_error("curve", model);
    EXPECT_EQ(error.field(), c.field) << c.element.dump();
    EXPECT_NE(error.reason().find(c.reason), std::string::npos) << error.reason();
  }
  // The ranges' ends are allowed: a turn, 1e8 N m and a secant of 1e8 N m/rad.
  json ends = david_model("curve_ends");
  ends["elastic"]["default"] = table({{-2.0 * std::numbers::pi, -1e8}, {0, 0}, {1, 1e8}});
  EXPECT_TRUE(check_model_file(scratch_model_file("curve_ends", ends)).errors.empty());
}

TEST(ModelFileHardening, APresetWithoutSigmaTakesTheFilesAndOneWithoutNameIsNamed) {
  json model = david_model("preset");
  model["sigma_deg"] = 3;
  model["presets"][0].erase("sigma_deg");
  const Robot robot = load_robot(scratch_model_file("preset", model));
  EXPECT_EQ(robot.presets[0].sigma_rad, robot.sigma_default_rad);
  EXPECT_EQ(robot.presets[1].sigma_rad, Eigen::VectorXd::Constant(4, std::numbers::pi / 180.0 * 5.0));
  model["presets"][0].erase("name");
  const InputError error = only_error("preset", model);
  EXPECT_EQ(error.field(), "presets[0].name");
  EXPECT_EQ(error.reason(), "missing");
}

}  // namespace
}  // namespace nnm
