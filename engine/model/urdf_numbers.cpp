#include "engine/model/urdf_numbers.hpp"

#include <tinyxml.h>

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <sstream>

#include "engine/common/errors.hpp"

namespace nnm {
namespace {

// A finite decimal number spelling the whole of `token` (no spaces, no hex, no trailing text).
bool is_finite_number(const std::string& token) {
  double value = 0.0;
  const char* end = token.data() + token.size();
  const auto [stop, error] = std::from_chars(token.data(), end, value, std::chars_format::general);
  return error == std::errc() && stop == end && std::isfinite(value);
}

void check_scalar(const char* text, const std::string& field) {
  if (!is_finite_number(text)) throw InputError(field, "'" + std::string(text) + "' is not a finite number");
}

void check_triple(const char* text, const std::string& field) {
  std::istringstream tokens(text);
  int count = 0;
  for (std::string token; tokens >> token; ++count)
    if (!is_finite_number(token))
      throw InputError(field, "'" + token + "' in '" + std::string(text) + "' is not a finite number");
  if (count != 3) throw InputError(field, "'" + std::string(text) + "' must be three numbers");
}

// Checks the attributes of `element`'s child `child` (if present): scalars, or triples where `triples`.
void check_child(const TiXmlElement& element, const char* child, std::initializer_list<const char*> attributes,
                 bool triples, const std::string& field) {
  for (const TiXmlElement* node = element.FirstChildElement(child); node; node = node->NextSiblingElement(child))
    for (const char* attribute : attributes)
      if (const char* text = node->Attribute(attribute)) {
        const std::string name = field + child + (std::string(attribute) == "value" ? "" : std::string(".") + attribute);
        triples ? check_triple(text, name) : check_scalar(text, name);
      }
}

void check_link(const TiXmlElement& link) {
  const std::string field = "link '" + std::string(link.Attribute("name") ? link.Attribute("name") : "") + "' ";
  for (const TiXmlElement* inertial = link.FirstChildElement("inertial"); inertial;
       inertial = inertial->NextSiblingElement("inertial")) {
    check_child(*inertial, "mass", {"value"}, false, field + "inertial.");
    check_child(*inertial, "inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}, false, field + "inertial.");
    check_child(*inertial, "origin", {"xyz", "rpy"}, true, field + "inertial.");
  }
  for (const TiXmlElement* visual = link.FirstChildElement("visual"); visual; visual = visual->NextSiblingElement("visual"))
    check_child(*visual, "origin", {"xyz", "rpy"}, true, field + "visual.");
}

void check_joint(const TiXmlElement& joint) {
  const std::string field = "joint '" + std::string(joint.Attribute("name") ? joint.Attribute("name") : "") + "' ";
  check_child(joint, "origin", {"xyz", "rpy"}, true, field);
  check_child(joint, "axis", {"xyz"}, true, field);
  check_child(joint, "limit", {"lower", "upper", "effort", "velocity"}, false, field);
}

}  // namespace

void check_urdf_numbers(const std::string& urdf_xml) {
  TiXmlDocument document;
  document.Parse(urdf_xml.c_str());
  const TiXmlElement* robot = document.Error() ? nullptr : document.FirstChildElement("robot");
  if (!robot) return;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link"))
    check_link(*link);
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint"))
    check_joint(*joint);
}

}  // namespace nnm
