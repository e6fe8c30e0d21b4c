// URDF + model file loading: fixed-link merging against the study's numbers, payloads, mesh paths, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "engine/common/errors.hpp"
#include "engine/model/inertia_merge.hpp"
#include "engine/model/robot.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/fixtures.hpp"

namespace nnm {
namespace {

namespace fs = std::filesystem;

// A scratch directory removed after the test.
class ScratchDir {
 public:
  ScratchDir() : path_(fs::temp_directory_path() / ("nnm_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string one_link_urdf(const std::string& inertial) {
  return R"(<robot name="one"><link name="base"/><joint name="j" type="revolute"><parent link="base"/><child link="l"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="l">)" +
         inertial + "</link></robot>";
}

std::string InputErrorField(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field() + " | " + e.reason();
  }
  return "no error";
}

TEST(ModelLoading, HammerMergeGivesTheStudysMassAndCentreOfMass) {
  const Robot arm = load_robot(test::david_dir() / "david_arm_hammer.json");
  const Body& forearm = arm.rigid.bodies[arm.rigid.body_index_of_joint("elbow")];
  // Study C.1 gives the merged mass to 8 decimals.
  EXPECT_NEAR(forearm.inertia.mass_kg, 6.08842504, 1e-8);
  // Study C.2, in the R5 frame = forearm_link translated by (0, 0, -0.28). david_arm.md rounds the forearm COM's y to
  // -0.000507 m (C.2 implies -0.000506624), which moves the merged y by 3.4e-7 m: hence 5e-7 there, 1e-7 elsewhere.
  const Eigen::Vector3d p_R5Cm = forearm.inertia.p_BoBcm_B - Eigen::Vector3d(0, 0, -0.28);
  EXPECT_NEAR(p_R5Cm.x(), 0.008176050263536, 1e-7);
  EXPECT_NEAR(p_R5Cm.y(), 0.022672480514215, 5e-7);
  EXPECT_NEAR(p_R5Cm.z(), 0.130512560415649, 1e-7);
  // Study C.3's moments of inertia to 2e-6 (the same rounding, times lever arms); its products of inertia follow another
  // sign convention (meshes/david_arm/README.md).
  EXPECT_NEAR(forearm.inertia.I_Bcm_B(0, 0), 0.097411995143679, 2e-6);
  EXPECT_NEAR(forearm.inertia.I_Bcm_B(1, 1), 0.072566937765396, 2e-6);
  EXPECT_NEAR(forearm.inertia.I_Bcm_B(2, 2), 0.044749243594730, 2e-6);
}

TEST(ModelLoading, AttachPayloadEqualsTheUrdfFixedLinkMerge) {
  Robot arm = load_robot(test::david_dir() / "david_arm.json");
  const Robot with_hammer = load_robot(test::david_dir() / "david_arm_hammer.json");
  Eigen::Matrix3d I_hammer;
  I_hammer << 0.0040, 6.64e-5, 0, 6.64e-5, 0.00043, 0, 0, 0, 0.0039;
  attach_payload(arm.rigid, "forearm_link", 0.64, Eigen::Vector3d(0.08, 0.22, -0.28), I_hammer);
  const int elbow = arm.rigid.body_index_of_joint("elbow");
  const BodyInertia& a = arm.rigid.bodies[elbow].inertia;
  const BodyInertia& b = with_hammer.rigid.bodies[elbow].inertia;
  // Same formula through two paths (URDF fixed joint vs API): equal to rounding.
  EXPECT_NEAR(a.mass_kg, b.mass_kg, 1e-12);
  EXPECT_LT((a.p_BoBcm_B - b.p_BoBcm_B).norm(), 1e-12);
  EXPECT_LT((a.I_Bcm_B - b.I_Bcm_B).norm(), 1e-12);
}

TEST(ModelLoading, MergedInertiaAboutACommonPointIsAdditive) {
  // Independent check of Huygens-Steiner: the inertia about the origin of a sum is the sum of inertias about the origin.
  const BodyInertia a{2.0, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.01, 0.02, 0.025).asDiagonal()};
  const BodyInertia b{0.5, Eigen::Vector3d(-0.4, 0.0, 0.1), Eigen::Vector3d(0.003, 0.002, 0.004).asDiagonal()};
  const auto about_origin = [](const BodyInertia& x) {
    const Eigen::Vector3d& c = x.p_BoBcm_B;
    return Eigen::Matrix3d(x.I_Bcm_B + x.mass_kg * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose()));
  };
  const BodyInertia sum = combine_inertia(a, b);
  EXPECT_LT((about_origin(sum) - about_origin(a) - about_origin(b)).norm(), 1e-14);
}

TEST(ModelLoading, DavidArmHasFourBodiesInModelFileOrderAndATcp) {
  const Robot arm = load_robot(test::david_dir() / "david_arm.json");
  ASSERT_EQ(arm.dof(), 4);
  const char* expected[] = {"shoulder_1", "shoulder_2", "upper_arm", "elbow"};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(arm.rigid.bodies[i].joint_name, expected[i]);
  EXPECT_EQ(arm.rigid.frames[arm.tcp_frame].name, "palm");
  EXPECT_EQ(arm.presets.size(), 2u);
  EXPECT_NEAR(arm.rigid.bodies[0].lower, -86.0 * M_PI / 180.0, 1e-9);  // study Table 1.1
}

TEST(ModelLoading, IiwaFixedJointsMergeIntoSevenBodies) {
  const fs::path iiwa = test::shared_fixture("urdf/iiwa14_no_collision.urdf");
  if (iiwa.empty()) GTEST_SKIP() << "../shared/fixtures is absent: iiwa fixture not checked";
  const Model model = load_urdf_file(iiwa);
  ASSERT_EQ(model.dof(), 7);
  double mass_kg = 0.0;
  for (const Body& body : model.bodies) mass_kg += body.inertia.mass_kg;
  // The seven moving links' masses in the file (link_0 on the fixed base does not move).
  EXPECT_NEAR(mass_kg, 5.76 + 6.35 + 3.5 + 3.5 + 3.5 + 1.8 + 1.2, 1e-12);
  EXPECT_EQ(model.frames[model.frame_index("iiwa_link_ee")].body, 6);
}

TEST(ModelLoading, LockedJointsFoldIntoTheirParent) {
  const fs::path iiwa = test::shared_fixture("urdf/iiwa14_no_collision.urdf");
  if (iiwa.empty()) GTEST_SKIP() << "../shared/fixtures is absent: iiwa fixture not checked";
  UrdfOptions options;
  options.dynamic_joints = {"iiwa_joint_1", "iiwa_joint_2"};
  options.locked = {{"iiwa_joint_4", 0.5}};
  const Model model = load_urdf_file(iiwa, options);
  ASSERT_EQ(model.dof(), 2);
  EXPECT_NEAR(model.bodies[1].inertia.mass_kg, 6.35 + 3.5 + 3.5 + 3.5 + 1.8 + 1.2, 1e-12);
}

TEST(ModelLoading, MeshReferencesResolvePackageRelativeAndFileUris) {
  ScratchDir dir;
  dir.write("pkgs/my_robot/meshes/a.obj", "v 0 0 0\n");
  dir.write("robot/meshes/b.obj", "v 0 0 0\n");
  const fs::path abs = dir.write("elsewhere/c.obj", "v 0 0 0\n");
  const std::string urdf = R"(<robot name="r"><link name="base">
      <visual><geometry><mesh filename="package://my_robot/meshes/a.obj"/></geometry></visual>
      <visual><geometry><mesh filename="meshes/b.obj"/></geometry></visual>
      <visual><geometry><mesh filename="file://)" + abs.string() + R"("/></geometry></visual>
      <visual><geometry><mesh filename="package://absent/x.obj"/></geometry></visual></link></robot>)";
  UrdfOptions options;
  options.package_paths = {dir.path() / "pkgs"};
  const Model model = load_urdf_string(urdf, dir.path() / "robot", options);
  ASSERT_EQ(model.visuals.size(), 4u);
  EXPECT_EQ(model.visuals[0].mesh_path, fs::canonical(dir.path() / "pkgs/my_robot/meshes/a.obj").string());
  EXPECT_EQ(model.visuals[1].mesh_path, fs::canonical(dir.path() / "robot/meshes/b.obj").string());
  EXPECT_EQ(model.visuals[2].mesh_path, fs::canonical(abs).string());
  EXPECT_EQ(model.visuals[3].mesh_path, "");
  EXPECT_EQ(model.visuals[3].mesh_uri, "package://absent/x.obj");
}

TEST(ModelLoading, BadUrdfsAreRejectedNamingTheElement) {
  const auto load = [](const std::string& xml) { return InputErrorField([&] { load_urdf_string(xml, "."); }); };
  EXPECT_EQ(load("<robot name='x'><link name='a'>").substr(0, 7), "urdf | ");
  EXPECT_EQ(load(one_link_urdf(R"(<inertial><mass value="0"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)")),
            "link 'l' inertial.mass | mass must be positive and finite, got 0.000000");
  EXPECT_EQ(load(one_link_urdf(R"(<inertial><mass value="1"/><inertia ixx="1" iyy="-1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>)")),
            "link 'l' inertial.inertia | inertia matrix is not positive definite");
  EXPECT_EQ(load(one_link_urdf(R"(<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="3" ixy="0" ixz="0" iyz="0"/></inertial>)")),
            "link 'l' inertial.inertia | principal moments break the triangle inequality");
}

TEST(ModelLoading, BadModelFilesAreRejectedNamingTheKey) {
  ScratchDir dir;
  const std::ifstream source(test::david_dir() / "david_arm.json");
  std::stringstream text;
  text << source.rdbuf();
  const nlohmann::json good = nlohmann::json::parse(text.str());
  const auto load_variant = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json file = good;
    file["urdf"] = (test::david_dir() / "david_arm.urdf").string();
    edit(file);
    const fs::path path = dir.write("model.json", file.dump());
    return InputErrorField([&] { load_robot(path); });
  };
  EXPECT_EQ(load_variant([](nlohmann::json&) {}), "no error");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["colour"] = "red"; }).substr(0, 16), "colour | unknown");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["joints"][3] = "wrist"; }), "joints[3] | no joint named 'wrist' in the URDF");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["joints"] = {"elbow", "shoulder_1", "shoulder_2", "upper_arm"}; }),
            "joints[0] | joint 'elbow' is listed before its parent joint 'upper_arm'");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["motor_inertia"] = {0.3, 0.3, 0.2}; }),
            "motor_inertia | must have 4 entries (one per joint), has 3");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["friction"]["link"] = -0.1; }), "friction.link | must not be negative");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["tcp"]["link"] = "hand"; }), "tcp.link | no link named 'hand' in the URDF");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["sigma_deg"] = 12; }).substr(0, 18), "sigma_deg | sigma ");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f.erase("elastic"); }), "elastic | missing");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["presets"][0]["q_eq_deg"] = {1, 2}; }),
            "presets[0].q_eq_deg | must have 4 entries, has 2");
  EXPECT_EQ(load_variant([](nlohmann::json& f) { f["locked"] = {{"elbow", 0.1}}; }),
            "locked.elbow | joint 'elbow' is also an elastic joint");
}

// A number beyond double's range is valid JSON syntax; nlohmann throws out_of_range for it, which must become an InputError.
TEST(ModelLoading, ANumberBeyondDoubleRangeIsAnInputErrorNamingTheModel) {
  ScratchDir dir;
  const fs::path path = dir.write("model.json", R"({"urdf": "x.urdf", "sigma_deg": 1e400})");
  EXPECT_EQ(InputErrorField([&] { load_robot(path); }).substr(0, 8), "model | ");
}

// A key given twice is refused by its path, not read as its last value (nlohmann's default).
TEST(ModelLoading, AKeyGivenTwiceIsAnInputErrorNamingIt) {
  ScratchDir dir;
  const fs::path path = dir.write("model.json", R"({"urdf": "x.urdf", "sigma_deg": 5, "sigma_deg": 12})");
  EXPECT_EQ(InputErrorField([&] { load_robot(path); }), "sigma_deg | appears twice in one object: each key may be given once");
}

// The David-like arm's model file over an edited copy of its URDF: the InputError, or "no error".
std::string load_david_with_urdf(const ScratchDir& dir, const std::function<std::string(std::string)>& edit) {
  std::ifstream model_source(test::david_dir() / "david_arm.json"), urdf_source(test::david_dir() / "david_arm.urdf");
  std::stringstream model_text, urdf_text;
  model_text << model_source.rdbuf();
  urdf_text << urdf_source.rdbuf();
  nlohmann::json model = nlohmann::json::parse(model_text.str());
  model["urdf"] = dir.write("edited.urdf", edit(urdf_text.str())).string();
  const fs::path path = dir.write("model.json", model.dump());
  return InputErrorField([&] { load_robot(path); });
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(ModelLoading, AJointOffTheTreeIsAnInputErrorNotAHeapCorruption) {
  ScratchDir dir;
  // upper_arm hung below the forearm: upper_arm -> elbow -> upper_arm is a cycle urdfdom leaves unconnected to the root.
  EXPECT_EQ(load_david_with_urdf(dir, [](std::string urdf) {
              return replaced(urdf, "<parent link=\"shoulder_2_link\"/>\n    <child link=\"upper_arm_link\"/>",
                              "<parent link=\"forearm_link\"/>\n    <child link=\"upper_arm_link\"/>");
            }),
            "joints[2] | joint 'upper_arm' is not reachable from the root link 'base_link' (a cycle or a part of the "
            "URDF not connected to the root)");
}

TEST(ModelLoading, BadUrdfValuesNameTheirJointOrLink) {
  ScratchDir dir;
  const auto with = [&](const std::string& from, const std::string& to) {
    return load_david_with_urdf(dir, [&](std::string urdf) { return replaced(urdf, from, to); });
  };
  EXPECT_EQ(with("<joint name=\"elbow\" type=\"revolute\">", "<joint name=\"elbow\" type=\"continuous\">"),
            "no error");
  EXPECT_EQ(InputErrorField([] { load_urdf_string(one_link_urdf(""), "."); }),
            "joint 'j' | moves no mass (its link and every link after it have no inertial): a singular mass matrix");
  // Non-finite numbers in the text are refused naming the attribute (test_model_file_hardening has the other cases).
  EXPECT_EQ(with("<limit lower=\"-1.50098315672\"", "<limit lower=\"-inf\""),
            "joint 'shoulder_1' limit.lower | '-inf' is not a finite number");
  EXPECT_EQ(with("<limit lower=\"-1.50098315672\"", "<limit lower=\"3\""),
            "joint 'shoulder_1' limit | lower limit must be below the upper limit");
  EXPECT_EQ(with("<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 0 0\"/>"),
            "joint 'shoulder_1' axis | axis must be a non-zero finite vector");
  EXPECT_EQ(with("<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"nan 0 0\" rpy=\"0 0 0\"/>"),
            "joint 'shoulder_1' origin.xyz | 'nan' in 'nan 0 0' is not a finite number");
}

// Byte-wise mutations of the URDF and the model file (seeded, so every run tries the same inputs): each loads or throws
// InputError; under ASan a memory error fails the test.
TEST(ModelLoading, MutatedUrdfAndModelFilesLoadOrThrowInputError) {
  ScratchDir dir;
  std::ifstream model_source(test::david_dir() / "david_arm.json"), urdf_source(test::david_dir() / "david_arm.urdf");
  std::stringstream model_text, urdf_text;
  model_text << model_source.rdbuf();
  urdf_text << urdf_source.rdbuf();
  std::mt19937 random(9);
  const auto mutate = [&](std::string text) {
    const char bytes[] = "<>/\"= 0123456789.-e_ab{}[],:";
    for (int k = 0, count = 1 + static_cast<int>(random() % 4); k < count; ++k) {
      const std::size_t at = random() % text.size();
      switch (random() % 3) {
        case 0: text[at] = bytes[random() % (sizeof(bytes) - 1)]; break;
        case 1: text.erase(at, 1 + random() % 16); break;
        case 2: text.insert(at, text.substr(random() % text.size(), 1 + random() % 32)); break;
      }
    }
    return text;
  };
  int loaded = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const bool urdf = trial % 2 == 0;
    nlohmann::json model = nlohmann::json::parse(model_text.str());
    model["urdf"] = dir.write("mutated.urdf", urdf ? mutate(urdf_text.str()) : urdf_text.str()).string();
    const fs::path path = dir.write("model.json", urdf ? model.dump(1) : mutate(model.dump(1)));
    try {
      load_robot(path);
      ++loaded;
    } catch (const InputError&) {
    }
  }
  EXPECT_LT(loaded, 60);  // the mutations do break files
}

}  // namespace
}  // namespace nnm
