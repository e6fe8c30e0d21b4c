#pragma once
// A ROS xacro file handed over as URDF: recognised and refused with the command that expands it, rather than failing
// deep inside urdfdom ("Unable to parse component [-${pi2}] to a double").
#include <string>

namespace nnm {

// Throws InputError("urdf") when `source` (a file name, or "" for text) ends in .xacro or `xml` uses xacro (a
// <xacro:...> element or a ${...} expression; the xmlns:xacro declaration alone is left in many expanded URDFs).
void refuse_xacro(const std::string& xml, const std::string& source);

}  // namespace nnm
