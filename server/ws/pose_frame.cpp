#include "server/ws/pose_frame.hpp"

#include <bit>
#include <cstring>

namespace nnm::ws {
namespace {

static_assert(std::endian::native == std::endian::little, "pose frames are written in native order: a little-endian host");

template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

void put_f32(std::string& out, double value) { put(out, static_cast<float>(value)); }

template <class T>
T get(const std::string& in, std::size_t& offset) {
  T value;
  std::memcpy(&value, in.data() + offset, sizeof(T));
  offset += sizeof(T);
  return value;
}

}  // namespace

std::string encode_pose_frame(const PoseFrame& frame) {
  const auto n = static_cast<std::uint16_t>(frame.q_rad.size());
  std::string out;
  out.reserve(44 + 8 * n);
  put(out, kPoseFrameMagic);
  put(out, kPoseFrameVersion);
  put(out, n);
  put(out, frame.job);
  put(out, frame.index);
  put_f32(out, frame.t_s);
  for (Eigen::Index i = 0; i < n; ++i) put_f32(out, frame.q_rad[i]);
  for (Eigen::Index i = 0; i < n; ++i) put_f32(out, i < frame.theta_rad.size() ? frame.theta_rad[i] : 0.0);
  put_f32(out, frame.energy_J);
  put_f32(out, frame.energy_target_J);
  for (int k = 0; k < 3; ++k) put_f32(out, frame.p_WTcp_W[k]);
  put_f32(out, frame.contact_force_z_N);
  return out;
}

bool decode_pose_frame(const std::string& bytes, PoseFrame& frame) {
  if (bytes.size() < 44) return false;
  std::size_t offset = 0;
  if (get<std::uint32_t>(bytes, offset) != kPoseFrameMagic || get<std::uint16_t>(bytes, offset) != kPoseFrameVersion) return false;
  const auto n = get<std::uint16_t>(bytes, offset);
  if (bytes.size() != 44u + 8u * n) return false;
  frame.job = get<std::uint32_t>(bytes, offset);
  frame.index = get<std::uint32_t>(bytes, offset);
  frame.t_s = get<float>(bytes, offset);
  frame.q_rad.resize(n);
  frame.theta_rad.resize(n);
  for (int i = 0; i < n; ++i) frame.q_rad[i] = get<float>(bytes, offset);
  for (int i = 0; i < n; ++i) frame.theta_rad[i] = get<float>(bytes, offset);
  frame.energy_J = get<float>(bytes, offset);
  frame.energy_target_J = get<float>(bytes, offset);
  for (int k = 0; k < 3; ++k) frame.p_WTcp_W[k] = get<float>(bytes, offset);
  frame.contact_force_z_N = get<float>(bytes, offset);
  return true;
}

}  // namespace nnm::ws
