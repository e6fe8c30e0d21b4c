#pragma once
// The URDF's numeric attributes read strictly: urdfdom turns "nan", "1e999" or "2.5abc" into 0 or a non-finite value
// without a word.
#include <string>

namespace nnm {

// Throws InputError (e.g. "link 'upper_arm_link' inertial.mass") for a numeric attribute of a link's inertial
// (mass, inertia, origin) or visual origin, or of a joint's origin, axis or limit, that is not a finite decimal number
// (or, for xyz / rpy, three of them separated by spaces). Malformed XML is left to urdfdom to report.
void check_urdf_numbers(const std::string& urdf_xml);

}  // namespace nnm
