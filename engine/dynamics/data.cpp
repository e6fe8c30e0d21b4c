#include "engine/dynamics/data.hpp"

#include "engine/dynamics/autodiff.hpp"

namespace nnm {

namespace {

JointConstants joint_constants(const Body& body) {
  JointConstants joint;
  joint.R_PJ = body.X_PJ.linear();
  joint.p_PJ = body.X_PJ.translation();
  joint.axis_P = joint.R_PJ * body.axis_J;
  const Eigen::Matrix3d axis_cross = skew<double>(body.axis_J);
  joint.R_PJ_axis_cross = joint.R_PJ * axis_cross;
  joint.R_PJ_axis_cross2 = joint.R_PJ_axis_cross * axis_cross;
  return joint;
}

}  // namespace

template <class S>
DataTpl<S>::DataTpl(const Model& model) {
  const auto n = static_cast<std::size_t>(model.dof());
  const SpatialVector<S> zero6 = SpatialVector<S>::Zero();
  joints.reserve(n);
  for (const Body& body : model.bodies) joints.push_back(joint_constants(body));
  X_WB.assign(n, RigidTransform<S>{});
  S_W.assign(n, zero6);
  I_W.assign(n, SpatialMatrix<S>::Zero());
  v_W.assign(n, zero6);
  a_W.assign(n, zero6);
  f_W.assign(n, zero6);
  bias_a_W.assign(n, zero6);
  bias_f_W.assign(n, zero6);
  U_W.assign(n, zero6);
  composite_W.assign(n, SpatialMatrix<S>::Zero());
  coriolis_W.assign(n, SpatialMatrix<S>::Zero());
  D.assign(n, S(0));
  u.assign(n, S(0));
  const Eigen::Index dof = model.dof();
  zero_n = Eigen::VectorX<S>::Zero(dof);
  tau = Eigen::VectorX<S>::Zero(dof);
  qdd = Eigen::VectorX<S>::Zero(dof);
  M = Eigen::MatrixX<S>::Zero(dof, dof);
  C = Eigen::MatrixX<S>::Zero(dof, dof);
  J = Eigen::Matrix<S, 6, Eigen::Dynamic>::Zero(6, dof);
}

template struct DataTpl<double>;
template struct DataTpl<AdScalar>;
template struct DataTpl<TimeJet2>;

}  // namespace nnm
