#pragma once
// The bounds check of a number the user gave: InputError(field) naming the bounds and the value as given.
#include <cmath>
#include <string>

#include "engine/common/errors.hpp"
#include "engine/common/number_text.hpp"

namespace nnm {

// lowest <= value <= highest; unit is "" or begins with a space (" J").
inline void check_within(double value, double lowest, double highest, const std::string& field, const std::string& unit) {
  if (!std::isfinite(value)) throw InputError(field, "must be finite");
  if (!(value >= lowest && value <= highest))
    throw InputError(field, "must be within " + number_text(lowest) + " .. " + number_text(highest) + unit + ", not " +
                                given_number_text(value));
}

}  // namespace nnm
