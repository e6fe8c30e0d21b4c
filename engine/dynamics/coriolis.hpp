#pragma once
// The Coriolis matrix C(q, v) of the Christoffel-consistent factorisation (dM/dt - 2C skew-symmetric).
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// C(q, v) with C v = h - g and dM/dt = C + C^T, in data.C.
template <class S>
const Eigen::MatrixX<S>& coriolis_matrix(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                                         const ConstVectorRef<S>& v);

}  // namespace nnm
