#include "engine/dynamics/crba.hpp"

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

template <class S>
const Eigen::MatrixX<S>& crba(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q) {
  position_stage<S>(model, data, q);
  for (int i = 0; i < model.dof(); ++i) data.composite_W[i] = data.I_W[i];
  // Children have larger indices, so each composite is complete when its body is reached.
  for (int i = model.dof() - 1; i >= 0; --i) {
    const SpatialVector<S> F = data.composite_W[i] * data.S_W[i];
    data.M(i, i) = data.S_W[i].dot(F);
    for (int j = model.bodies[i].parent; j >= 0; j = model.bodies[j].parent) {
      data.M(i, j) = data.S_W[j].dot(F);
      data.M(j, i) = data.M(i, j);
    }
    const int parent = model.bodies[i].parent;
    if (parent >= 0) data.composite_W[parent] += data.composite_W[i];
  }
  return data.M;
}

template const Eigen::MatrixX<double>& crba<double>(const Model&, DataTpl<double>&, const ConstVectorRef<double>&);
template const Eigen::MatrixX<AdScalar>& crba<AdScalar>(const Model&, DataTpl<AdScalar>&,
                                                        const ConstVectorRef<AdScalar>&);

}  // namespace nnm
