#pragma once
// A number as error messages print it (6 significant digits), and a number the user gave as they typed it.
#include <charconv>
#include <sstream>
#include <string>

namespace nnm {

inline std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// The shortest text that reads back as the same double: a value just past a bound never prints as the bound.
inline std::string given_number_text(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace nnm
