#pragma once
// A number as error messages print it (6 significant digits).
#include <sstream>
#include <string>

namespace nnm {

inline std::string number_text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace nnm
