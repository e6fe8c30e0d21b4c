#pragma once
// The physical range of an input parameter: beyond it a number is taken for a typing error and refused.

namespace nnm {

struct ParameterRange {
  double lowest, highest;
  const char* unit;
  // False for NaN as well.
  bool contains(double value) const { return value >= lowest && value <= highest; }
};

}  // namespace nnm
