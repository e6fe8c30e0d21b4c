#pragma once
// Robots and random states shared by the dynamics tests and benchmarks.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <string>

#include <Eigen/Core>

#include "engine/model/model.hpp"
#include "engine/model/urdf_loader.hpp"
#include "support/fixtures.hpp"

namespace nnm::test {

// The URDF of "iiwa14" (tests/fixtures), "david_arm" or "david_arm_hammer", or empty when it is absent.
inline std::filesystem::path robot_urdf(const std::string& name) {
  if (name == "iiwa14") return source_dir() / "tests" / "fixtures" / "iiwa14_no_collision.urdf";
  const std::filesystem::path path = david_dir() / (name + ".urdf");
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

// A tree with rotated joint and inertial frames, a prismatic joint and a massive fixed link on one branch.
inline constexpr const char* kTreeUrdf = R"(<?xml version="1.0"?>
<robot name="tree">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0.1 -0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l1"><inertial><origin xyz="0.02 0.01 0.1" rpy="0.3 0.2 0.1"/><mass value="2.0"/>
    <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.025" iyz="0.0015" izz="0.015"/></inertial></link>
  <joint name="j2a" type="revolute"><parent link="l1"/><child link="l2a"/>
    <origin xyz="0.1 0 0.2" rpy="1.5707963267948966 0 0.4"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <link name="l2a"><inertial><origin xyz="0 0.15 0" rpy="0 0 0"/><mass value="1.2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j3a" type="prismatic"><parent link="l2a"/><child link="l3a"/>
    <origin xyz="0 0.3 0" rpy="0 0.5 0"/><axis xyz="0 1 0"/><limit lower="-0.1" upper="0.2" effort="1" velocity="1"/></joint>
  <link name="l3a"><inertial><origin xyz="0.01 0.05 0" rpy="0.2 0 0"/><mass value="0.5"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.002"/></inertial></link>
  <joint name="j2b" type="continuous"><parent link="l1"/><child link="l2b"/>
    <origin xyz="-0.1 0 0.2" rpy="0 -0.7 0"/><axis xyz="1 0 0"/></joint>
  <link name="l2b"><inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="0.8"/>
    <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.001"/></inertial></link>
  <joint name="tool" type="fixed"><parent link="l2b"/><child link="l2b_tool"/><origin xyz="0 0.05 -0.25" rpy="0.3 0 1.0"/></joint>
  <link name="l2b_tool"><inertial><origin xyz="0.02 0 0" rpy="0 0.4 0"/><mass value="0.3"/>
    <inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial></link>
</robot>)";

// A prismatic root (its rotation is constant, so AD sees poses whose entries carry no derivatives) under a revolute link.
inline constexpr const char* kSliderArmUrdf = R"(<?xml version="1.0"?>
<robot name="slider_arm">
  <link name="base"/>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/>
    <axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <link name="carriage"><inertial><origin xyz="0.03 0 0.01" rpy="0 0.3 0"/><mass value="3.0"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0" izz="0.02"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="carriage"/><child link="rod"/>
    <origin xyz="0.1 0 0" rpy="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="rod"><inertial><origin xyz="0 0 -0.25" rpy="0 0 0"/><mass value="0.7"/>
    <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.001"/></inertial></link>
</robot>)";

// The parameterised dynamics tests' model: "tree" or "slider_arm" (above), or a robot_urdf name; nullopt when its URDF is absent.
inline std::optional<Model> load_case_model(const std::string& name) {
  if (name == "tree") return load_urdf_string(kTreeUrdf, std::filesystem::temp_directory_path());
  if (name == "slider_arm") return load_urdf_string(kSliderArmUrdf, std::filesystem::temp_directory_path());
  const std::filesystem::path urdf = robot_urdf(name);
  if (urdf.empty()) return std::nullopt;
  return load_urdf_file(urdf);
}

// ||value - reference||_F / ||reference||_F.
inline double relative_error(const Eigen::MatrixXd& value, const Eigen::MatrixXd& reference) {
  return (value - reference).norm() / std::max(reference.norm(), 1e-300);
}

// Uniform within the joint limits ([-pi, pi] where a limit is infinite).
inline Eigen::VectorXd random_configuration(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const Body& body = model.bodies[i];
    const double lo = std::isfinite(body.lower) ? body.lower : -M_PI;
    const double hi = std::isfinite(body.upper) ? body.upper : M_PI;
    q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// Uniform in [-bound, bound]^n.
inline Eigen::VectorXd random_vector(int n, double bound, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-bound, bound);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = uniform(rng);
  return x;
}

}  // namespace nnm::test
