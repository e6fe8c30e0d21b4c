#pragma once
// The binary pose frame of a simulation stream (docs/api.md, little-endian float32 after a small header).
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace nnm::ws {

inline constexpr std::uint32_t kPoseFrameMagic = 0x464D4E4E;  // "NNMF" read as little-endian bytes
inline constexpr std::uint16_t kPoseFrameVersion = 1;

struct PoseFrame {
  std::uint32_t job = 0;
  std::uint32_t index = 0;
  double t_s = 0.0;
  Eigen::VectorXd q_rad;          // link positions
  Eigen::VectorXd theta_rad;      // motor positions (same size)
  double energy_J = 0.0;
  double energy_target_J = 0.0;   // NaN without an energy target
  Eigen::Vector3d p_WTcp_W = Eigen::Vector3d::Zero();
  double contact_force_z_N = 0.0;
};

// 44 + 8 n bytes.
std::string encode_pose_frame(const PoseFrame& frame);
// Inverse of encode_pose_frame; false when the bytes are not a version-1 frame.
bool decode_pose_frame(const std::string& bytes, PoseFrame& frame);

}  // namespace nnm::ws
