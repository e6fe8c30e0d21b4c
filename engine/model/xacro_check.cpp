#include "engine/model/xacro_check.hpp"

#include "engine/common/errors.hpp"

namespace nnm {

void refuse_xacro(const std::string& xml, const std::string& source) {
  const bool xacro_name = source.size() >= 6 && source.compare(source.size() - 6, 6, ".xacro") == 0;
  // Not the xmlns:xacro declaration alone: expanded URDFs (Drake's iiwa) keep it.
  const bool xacro_text = xml.find("<xacro:") != std::string::npos || xml.find("${") != std::string::npos;
  if (!xacro_name && !xacro_text) return;
  const std::string file = source.empty() ? "FILE.xacro" : source;
  throw InputError("urdf", (source.empty() ? std::string("the text") : "'" + source + "'") +
                               " is xacro (ROS macros), not plain URDF: expand it first, with ROS's `xacro " + file +
                               " > robot.urdf` or the npm package xacro-parser, and name the .urdf in the model file");
}

}  // namespace nnm
