#pragma once
// Joint-space inertia matrix by the composite-rigid-body algorithm.
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// M(q), symmetric positive definite, both triangles filled, in data.M.
template <class S>
const Eigen::MatrixX<S>& crba(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q);

}  // namespace nnm
