#include "engine/model/model.hpp"

namespace nnm {

int Model::frame_index(const std::string& frame_name) const {
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == frame_name) return static_cast<int>(i);
  return -1;
}

int Model::body_index_of_joint(const std::string& joint) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].joint_name == joint) return static_cast<int>(i);
  return -1;
}

}  // namespace nnm
