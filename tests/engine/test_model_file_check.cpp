// The model file read as a new user meets it (issue 13): every problem at once, defaults where none is needed, per-joint
// values as arrays or joint-name maps, warnings for what used to happen silently, xacro and missing meshes.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/model/robot.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& path) {
  std::ifstream file(path);
  return json::parse(file);
}

// A model file written into this test's scratch directory (its "urdf" made absolute when it names a shipped one).
fs::path write_model(const std::string& name, const json& model) {
  const fs::path dir = test::process_scratch_dir("model_check");
  const fs::path path = dir / (name + ".json");
  std::ofstream(path) << model.dump(2);
  return path;
}

json david_model() {
  json model = read_json(test::david_dir() / "david_arm.json");
  model["urdf"] = (test::david_dir() / "david_arm.urdf").string();
  return model;
}

json iiwa_model() {
  json model = read_json(test::source_dir() / "tests/fixtures/iiwa14_elastic.json");
  model["urdf"] = (test::source_dir() / "tests/fixtures/iiwa14_no_collision.urdf").string();
  return model;
}

std::vector<std::string> error_fields(const ModelCheck& check) {
  std::vector<std::string> fields;
  for (const InputError& e : check.errors) fields.push_back(e.field());
  return fields;
}

const InputWarning* find_warning(const std::vector<InputWarning>& warnings, const std::string& field) {
  const auto found = std::find_if(warnings.begin(), warnings.end(), [&](const InputWarning& w) { return w.field == field; });
  return found == warnings.end() ? nullptr : &*found;
}

TEST(ModelFileCheck, ListsEveryProblemAtOnceEachNamingItsPath) {
  json model = david_model();
  model["colour"] = "red";
  model["elastic"]["default"]["R"] = -1;
  model["motor_pd"]["kp"] = {8000, -1, 8000, 8000};
  model["friction"]["link"] = {0.1, 0.1, -0.1, 0.1};
  model["presets"][0]["q_eq_deg"][3] = 150;  // the elbow's upper limit is 141 deg
  model["presets"][1]["name"] = "candidate 1";
  const ModelCheck check = check_model_file(write_model("many_faults", model));
  EXPECT_FALSE(check.robot.has_value());
  // The shared fsj default fails once, not once per joint; sigma is not checked against an element that failed.
  EXPECT_EQ(error_fields(check), (std::vector<std::string>{"colour", "elastic.default.R", "friction.link[2]",
                                                           "presets[0].q_eq_deg[3]", "presets[1].name"}));
  EXPECT_NE(std::string(check.errors[3].what()).find("outside joint 'elbow''s limits"), std::string::npos) << check.errors[3].what();
}

TEST(ModelFileCheck, EveryErrorOfTheSectionsThatDoNotDependOnTheFailedOnes) {
  json model = david_model();
  model["elastic"]["default"]["R"] = -1;
  model["motor_pd"]["kp"] = {8000, -1, 8000, 8000};
  const ModelCheck check = check_model_file(write_model("pd_fault", model));
  // motor_pd needs the elastic elements (its default comes from them): with them broken it is not read.
  EXPECT_EQ(error_fields(check), (std::vector<std::string>{"elastic.default.R"}));
  model["elastic"]["default"]["R"] = 2.52e6;
  EXPECT_EQ(error_fields(check_model_file(write_model("pd_fault", model))), (std::vector<std::string>{"motor_pd.kp[1]"}));
}

TEST(ModelFileCheck, LoadRobotThrowsTheFirstProblem) {
  json model = david_model();
  model["presets"][0]["q_eq_deg"][3] = 150;
  try {
    load_robot(write_model("preset_out", model));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "presets[0].q_eq_deg[3]");
  }
}

// A linear SEA arm needs only name, urdf, joints and elastic: the rest has documented defaults.
TEST(ModelFileCheck, AMinimalLinearModelTakesTheDocumentedDefaults) {
  const json full = iiwa_model();
  const json model = {{"name", "iiwa"}, {"urdf", full["urdf"]}, {"joints", full["joints"]},
                      {"elastic", {{"default", {{"type", "linear"}, {"k", {1000, 1000, 600, 600, 200, 150, 100}}}}}}};
  const ModelCheck check = check_model_file(write_model("minimal", model));
  ASSERT_TRUE(check.errors.empty()) << check.errors.front().what();
  const Robot& robot = *check.robot;
  const Eigen::VectorXd k = (Eigen::VectorXd(7) << 1000, 1000, 600, 600, 200, 150, 100).finished();
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(std::get<LinearSpring>(robot.elastic[i]).k, k[i]);
    EXPECT_EQ(robot.sigma_default_rad[i], 0.0);
    EXPECT_EQ(robot.motor_inertia_kgm2[i], 0.1);
    EXPECT_EQ(robot.motor_friction_Nms_rad[i], 0.0);
    EXPECT_EQ(robot.link_friction_Nms_rad[i], 0.0);
    EXPECT_DOUBLE_EQ(robot.motor_kp_Nm_rad[i], 10.0 * k[i]);
    EXPECT_DOUBLE_EQ(robot.motor_kd_Nms_rad[i], 2.0 * std::sqrt(10.0 * k[i] * 0.1));
  }
  // The TCP is the origin of the last elastic joint's link.
  const Frame& tcp = robot.rigid.frames[robot.tcp_frame];
  EXPECT_EQ(tcp.name, "tcp");
  EXPECT_EQ(robot.tcp_link, "iiwa_link_7");
  EXPECT_EQ(tcp.body, 6);
  EXPECT_TRUE(tcp.X_BF.isApprox(robot.rigid.frames[robot.rigid.frame_index("iiwa_link_7")].X_BF, 0.0));
  std::vector<std::string> defaults;
  for (const InputWarning& w : robot.simulation_defaults) defaults.push_back(w.field);
  EXPECT_EQ(defaults, (std::vector<std::string>{"motor_inertia", "friction", "motor_pd.kp", "motor_pd.kd", "tcp"}));
  ASSERT_NE(find_warning(robot.warnings, "gravity"), nullptr);
  EXPECT_EQ(find_warning(robot.warnings, "motor_pd.kp"), nullptr) << "the default gains are not soft";
}

TEST(ModelFileCheck, PerJointValuesAsArraysOrJointNameMaps) {
  json model = david_model();
  model["elastic"]["default"]["x00"] = {{"default", 0.317e-3}, {"elbow", 0.2e-3}};
  model["motor_inertia"] = {{"default", 0.2}, {"shoulder_1", 0.3}};
  model["friction"]["link"] = {{"shoulder_1", 0.1}, {"shoulder_2", 0.2}, {"upper_arm", 0.3}, {"elbow", 0.4}};
  const Robot robot = load_robot(write_model("maps", model));
  EXPECT_EQ(std::get<FloatingSpringJoint>(robot.elastic[0]).x00, 0.317e-3);
  EXPECT_EQ(std::get<FloatingSpringJoint>(robot.elastic[3]).x00, 0.2e-3);
  EXPECT_EQ(robot.motor_inertia_kgm2, (Eigen::VectorXd(4) << 0.3, 0.2, 0.2, 0.2).finished());
  EXPECT_EQ(robot.link_friction_Nms_rad, (Eigen::VectorXd(4) << 0.1, 0.2, 0.3, 0.4).finished());

  model["friction"]["link"] = {{"shoulder_1", 0.1}, {"wrist", 0.2}};
  model["elastic"]["default"]["x00"] = {0.317e-3, 0.317e-3};
  EXPECT_EQ(error_fields(check_model_file(write_model("maps", model))),
            (std::vector<std::string>{"elastic.default.x00", "friction.link.wrist"}));
}

TEST(ModelFileCheck, SigmaIsOptionalOnlyWhereNoElementDependsOnIt) {
  json linear = iiwa_model();
  linear.erase("sigma_deg");
  linear["presets"][0].erase("sigma_deg");
  EXPECT_TRUE(check_model_file(write_model("linear_no_sigma", linear)).errors.empty());
  json fsj = david_model();
  fsj.erase("sigma_deg");
  fsj["presets"][1].erase("sigma_deg");
  const ModelCheck check = check_model_file(write_model("fsj_no_sigma", fsj));
  // The preset without sigma_deg takes the file's, whose absence is the one error.
  EXPECT_EQ(error_fields(check), (std::vector<std::string>{"sigma_deg"}));
  EXPECT_EQ(check.errors[0].reason(), "missing: joint 'shoulder_1' has a fsj element whose stiffness depends on it");
}

TEST(ModelFileCheck, SoftMotorGainsAreWarnedWithTheRatioAndWhatToRaise) {
  const Robot robot = load_robot(write_model("iiwa", iiwa_model()));  // kp 8000 against k 1000 .. 100
  const InputWarning* soft = find_warning(robot.warnings, "motor_pd.kp");
  ASSERT_NE(soft, nullptr);
  EXPECT_NE(soft->message.find("iiwa_joint_1 8x"), std::string::npos) << soft->message;
  EXPECT_NE(soft->message.find("raise motor_pd.kp to at least iiwa_joint_1 10000, iiwa_joint_2 10000 N m/rad"),
            std::string::npos) << soft->message;
  EXPECT_EQ(soft->message.find("iiwa_joint_3"), std::string::npos) << "8000 / 600 > 10: " << soft->message;
  EXPECT_EQ(find_warning(load_robot(write_model("david", david_model())).warnings, "motor_pd.kp"), nullptr);
}

TEST(ModelFileCheck, LockedJointsAreWarnedWithTheLinkTheyMergedInto) {
  json model = iiwa_model();
  model["joints"] = {"iiwa_joint_1", "iiwa_joint_2", "iiwa_joint_3", "iiwa_joint_4", "iiwa_joint_5"};
  model["locked"] = {{"iiwa_joint_7", 0.5}};
  model["elastic"].erase("iiwa_joint_6");
  model["elastic"].erase("iiwa_joint_7");
  model["motor_inertia"] = 0.1;
  model["presets"] = json::array();
  model["tcp"]["link"] = "iiwa_link_5";
  const Robot robot = load_robot(write_model("locked", model));
  const InputWarning* unlisted = find_warning(robot.warnings, "joints");
  ASSERT_NE(unlisted, nullptr);
  EXPECT_EQ(unlisted->message, "joint 'iiwa_joint_6' is in neither joints nor locked: locked at 0, its link 'iiwa_link_6' "
                               "merged into 'iiwa_link_5'");
  const InputWarning* listed = find_warning(robot.warnings, "locked.iiwa_joint_7");
  ASSERT_NE(listed, nullptr);
  EXPECT_EQ(listed->message, "joint 'iiwa_joint_7' is locked at 0.5 rad, its link 'iiwa_link_7' merged into "
                             "'iiwa_link_5' (through 'iiwa_link_6')");
}

TEST(ModelFileCheck, XacroIsRefusedWithTheCommandThatExpandsIt) {
  const fs::path dir = test::process_scratch_dir("model_check");
  std::ofstream(dir / "arm.urdf.xacro") << "<robot name='a'/>";
  std::ofstream(dir / "arm.urdf") << "<robot xmlns:xacro='http://www.ros.org/wiki/xacro' name='a'>"
                                     "<joint name='j' type='revolute'><limit lower='-${pi2}' upper='1'/></joint></robot>";
  for (const char* urdf : {"arm.urdf.xacro", "arm.urdf"}) {
    const json model = {{"name", "a"}, {"urdf", (dir / urdf).string()}, {"joints", {"j"}}, {"elastic", {{"default", {{"type", "none"}}}}}};
    const ModelCheck check = check_model_file(write_model("xacro", model));
    ASSERT_EQ(check.errors.size(), 1u) << urdf;
    EXPECT_EQ(check.errors[0].field(), "urdf");
    EXPECT_NE(check.errors[0].reason().find("is xacro"), std::string::npos) << check.errors[0].reason();
    EXPECT_NE(check.errors[0].reason().find("`xacro " + (dir / urdf).string() + " > robot.urdf`"), std::string::npos)
        << check.errors[0].reason();
  }
}

// A 2 kg link whose inertia is that of a uniform 0.1 x 0.2 x 0.3 m box, turned 90 deg about z, COM off the origin.
TEST(ModelFileCheck, AMissingMeshIsWarnedOnceAndDrawnAsTheLinksInertiaBox) {
  const double m = 2.0, a = 0.1, b = 0.2, c = 0.3;
  const double Ia = m * (b * b + c * c) / 12, Ib = m * (a * a + c * c) / 12, Ic = m * (a * a + b * b) / 12;
  std::ostringstream urdf;  // after the 90 deg turn about z, the box's a side lies along y, its b side along x
  urdf << std::setprecision(17) << "<robot name='r'><link name='base'/><joint name='j' type='revolute'><parent link='base'/><child link='l'/>"
       << "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint><link name='l'>"
       << "<inertial><origin xyz='0.1 0.2 0.3'/><mass value='2'/><inertia ixx='" << Ib << "' iyy='" << Ia << "' izz='" << Ic
       << "' ixy='0' ixz='0' iyz='0'/></inertial>"
       << "<visual><geometry><mesh filename='package://nowhere/l.obj'/></geometry></visual>"
       << "<visual><origin xyz='0 0 1'/><geometry><mesh filename='package://nowhere/l.obj'/></geometry></visual></link></robot>";
  std::vector<InputWarning> warnings;
  UrdfOptions options;
  options.dynamic_joints = {"j"};
  const Model model = load_urdf_string(urdf.str(), test::process_scratch_dir("model_check"), options, warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].field, "link 'l' visual");
  EXPECT_NE(warnings[0].message.find("mesh 'package://nowhere/l.obj' not found"), std::string::npos) << warnings[0].message;
  ASSERT_EQ(model.visuals.size(), 2u);
  const Visual& box = model.visuals[0];
  ASSERT_TRUE(box.mesh_missing());
  EXPECT_TRUE(box.X_BPlaceholder.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-12));
  // The box's sides along the link's x, y, z, whatever order the principal axes came in.
  const Eigen::Vector3d sides_L = (box.X_BPlaceholder.linear() * box.placeholder_size_m.asDiagonal()).cwiseAbs().rowwise().sum();
  EXPECT_TRUE(sides_L.isApprox(Eigen::Vector3d(b, a, c), 1e-12)) << sides_L.transpose();
}

TEST(ModelFileCheck, PackageUrisResolveThroughRosPackagePathThenTheModelDirectory) {
  const fs::path dir = test::process_scratch_dir("model_check_ros");
  fs::create_directories(dir / "ws/src/iiwa_description/meshes");
  fs::create_directories(dir / "robot/urdf");
  std::ofstream(dir / "ws/src/iiwa_description/meshes/a.obj") << "v 0 0 0\n";
  fs::create_directories(dir / "robot/my_meshes/meshes");
  std::ofstream(dir / "robot/my_meshes/meshes/b.obj") << "v 0 0 0\n";
  std::ofstream(dir / "robot/urdf/r.urdf")
      << "<robot name='r'><link name='base'/><joint name='j' type='revolute'><parent link='base'/><child link='l'/>"
         "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint><link name='l'>"
         "<inertial><mass value='1'/><inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' iyz='0'/></inertial>"
         "<visual><geometry><mesh filename='package://iiwa_description/meshes/a.obj'/></geometry></visual>"
         "<visual><geometry><mesh filename='package://my_meshes/meshes/b.obj'/></geometry></visual></link></robot>";
  const json model = {{"name", "r"}, {"urdf", "urdf/r.urdf"}, {"joints", {"j"}}, {"elastic", {{"default", {{"type", "none"}}}}}};
  std::ofstream(dir / "robot/r.json") << model.dump();
  ::setenv("ROS_PACKAGE_PATH", (dir / "elsewhere:" ).string().append((dir / "ws/src").string()).c_str(), 1);
  const Robot robot = load_robot(dir / "robot/r.json");
  ::unsetenv("ROS_PACKAGE_PATH");
  ASSERT_EQ(robot.rigid.visuals.size(), 2u);
  EXPECT_EQ(robot.rigid.visuals[0].mesh_path, fs::canonical(dir / "ws/src/iiwa_description/meshes/a.obj").string());
  EXPECT_EQ(robot.rigid.visuals[1].mesh_path, fs::canonical(dir / "robot/my_meshes/meshes/b.obj").string());
  EXPECT_EQ(load_robot(dir / "robot/r.json").rigid.visuals[0].mesh_path, "") << "without ROS_PACKAGE_PATH";
}

}  // namespace
}  // namespace nnm
