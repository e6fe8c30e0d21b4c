// The binary pose frame: 44 + 8 n bytes, little-endian, fields where docs/api.md puts them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "server/ws/pose_frame.hpp"

namespace nnm::ws {
namespace {

float f32_at(const std::string& bytes, std::size_t offset) {
  float value;
  std::memcpy(&value, bytes.data() + offset, 4);
  return value;
}

TEST(PoseFrame, LayoutMatchesTheContract) {
  PoseFrame frame;
  frame.job = 12;
  frame.index = 345;
  frame.t_s = 1.25;
  frame.q_rad = Eigen::Vector4d(0.1, -0.2, 0.3, -0.4);
  frame.theta_rad = Eigen::Vector4d(1.1, -1.2, 1.3, -1.4);
  frame.energy_J = 2.5;
  frame.energy_target_J = std::nan("");
  frame.p_WTcp_W = Eigen::Vector3d(0.5, -0.25, -0.75);
  frame.contact_force_z_N = 42.0;
  const std::string bytes = encode_pose_frame(frame);
  const std::size_t n = 4;
  ASSERT_EQ(bytes.size(), 44 + 8 * n);
  EXPECT_EQ(bytes.substr(0, 4), "NNMF");  // magic 0x464D4E4E stored little-endian
  EXPECT_EQ(static_cast<unsigned char>(bytes[6]), n);
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), 12);
  // Every value below is exactly representable in float32, so equality is exact.
  EXPECT_EQ(f32_at(bytes, 16), 1.25f);
  EXPECT_EQ(f32_at(bytes, 20 + 4 * 3), -0.4f);
  EXPECT_EQ(f32_at(bytes, 20 + 4 * n), static_cast<float>(1.1));
  EXPECT_EQ(f32_at(bytes, 20 + 8 * n), 2.5f);
  EXPECT_TRUE(std::isnan(f32_at(bytes, 24 + 8 * n)));
  EXPECT_EQ(f32_at(bytes, 28 + 8 * n + 8), -0.75f);
  EXPECT_EQ(f32_at(bytes, 40 + 8 * n), 42.0f);

  PoseFrame decoded;
  ASSERT_TRUE(decode_pose_frame(bytes, decoded));
  EXPECT_EQ(decoded.index, 345u);
  EXPECT_EQ(decoded.q_rad.size(), 4);
  EXPECT_FLOAT_EQ(static_cast<float>(decoded.theta_rad[3]), -1.4f);
  EXPECT_FALSE(decode_pose_frame(bytes.substr(0, bytes.size() - 1), decoded));
}

}  // namespace
}  // namespace nnm::ws
