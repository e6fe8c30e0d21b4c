#include "engine/dynamics/kinematics.hpp"

#include <algorithm>
#include <type_traits>

#include "engine/dynamics/autodiff.hpp"

namespace nnm {

namespace {

// R_AC = R_AB R_BC on scalars, unrolled (Eigen's 3x3 product was an out-of-line loop at -O2, a fifth of the kinematics).
template <class S>
void rotation_product(const Eigen::Matrix3<S>& R_AB, const Eigen::Matrix3<S>& R_BC, Eigen::Matrix3<S>& R_AC) {
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) R_AC(r, c) = R_AB(r, 0) * R_BC(0, c) + R_AB(r, 1) * R_BC(1, c) + R_AB(r, 2) * R_BC(2, c);
}

// R_AB p_B on scalars, unrolled as rotation_product.
template <class S, class P>
Eigen::Vector3<S> rotated(const Eigen::Matrix3<S>& R_AB, const Eigen::Matrix<P, 3, 1>& p_B) {
  Eigen::Vector3<S> p_A;
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r) p_A(r) = R_AB(r, 0) * p_B(0) + R_AB(r, 1) * p_B(1) + R_AB(r, 2) * p_B(2);
  return p_A;
}

// SpatialInertia::expressed_in(X_WB).matrix() written out entry by entry on scalars, the loops unrolled (Eigen's 3x3
// expressions here were not inlined at -O2: 500 instructions a body, a third of the ABA's).
template <class S>
void set_spatial_inertia_W(const BodyInertia& inertia, const RigidTransform<S>& X_WB, SpatialMatrix<S>& I_W) {
  const S mass(inertia.mass_kg);
  const Eigen::Matrix3<S>& R = X_WB.rotation;
  const Eigen::Vector3d& p_com_B = inertia.p_BoBcm_B;
  const Eigen::Matrix3d& I_com_B = inertia.I_Bcm_B;
  S p_com[3], mc[3], RI[3][3];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r) {
    p_com[r] = X_WB.translation(r) + R(r, 0) * p_com_B(0) + R(r, 1) * p_com_B(1) + R(r, 2) * p_com_B(2);
    mc[r] = mass * p_com[r];
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) RI[r][c] = R(r, 0) * I_com_B(0, c) + R(r, 1) * I_com_B(1, c) + R(r, 2) * I_com_B(2, c);
  }
  const S m_p_com_squared = mc[0] * p_com[0] + mc[1] * p_com[1] + mc[2] * p_com[2];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = r; c < 3; ++c) {
      // Rotational inertia about the world origin: R I_com R^T + m (|c|^2 1 - c c^T), exactly symmetric.
      S entry = RI[r][0] * R(c, 0) + RI[r][1] * R(c, 1) + RI[r][2] * R(c, 2) - mc[r] * p_com[c];
      if (r == c) entry += m_p_com_squared;
      I_W(3 + r, 3 + c) = entry;
      I_W(3 + c, 3 + r) = entry;
    }
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) I_W(r, c) = r == c ? mass : S(0);
  // [m c] below the diagonal, -[m c] above it.
  const S mc_skew[3][3] = {{S(0), -mc[2], mc[1]}, {mc[2], S(0), -mc[0]}, {-mc[1], mc[0], S(0)}};
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {
      I_W(3 + r, c) = mc_skew[r][c];
      I_W(r, 3 + c) = -mc_skew[r][c];
    }
}

// A pose's constant entries carry no derivatives in AD (a prismatic root's rotation, say), and Eigen resizes an empty
// side only when both sides of a sum are plain vectors, not expressions: give every entry the pose's direction count.
template <class S>
void align_ad_directions(RigidTransform<S>& X) {
  if constexpr (std::is_same_v<S, AdScalar>) {
    Eigen::Index directions = 0;
    for (const S& entry : X.rotation.reshaped()) directions = std::max(directions, entry.derivatives().size());
    for (const S& entry : X.translation) directions = std::max(directions, entry.derivatives().size());
    for (S& entry : X.rotation.reshaped())
      if (entry.derivatives().size() == 0) entry.derivatives().setZero(directions);
    for (S& entry : X.translation)
      if (entry.derivatives().size() == 0) entry.derivatives().setZero(directions);
  }
}

}  // namespace

template <class S>
const std::vector<RigidTransform<S>>& forward_kinematics(const Model& model, DataTpl<S>& data,
                                                         const ConstVectorRef<S>& q) {
  for (int i = 0; i < model.dof(); ++i) {
    const Body& body = model.bodies[i];
    const JointConstants& joint = data.joints[i];
    Eigen::Matrix3<S> R_PB;
    Eigen::Vector3<S> p_PB = joint.p_PJ.cast<S>();
    if (body.kind == JointKind::revolute) {
      using std::cos;
      using std::sin;
      const S sin_q = sin(q(i));
      const S one_minus_cos_q = S(1) - cos(q(i));  // named S: AutoDiff expression types do not mix with matrices
#pragma GCC unroll 3
      for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
        for (int c = 0; c < 3; ++c)
          R_PB(r, c) = joint.R_PJ(r, c) +
                       (sin_q * joint.R_PJ_axis_cross(r, c) + one_minus_cos_q * joint.R_PJ_axis_cross2(r, c));
    } else {
      R_PB = joint.R_PJ.cast<S>();
      p_PB += joint.axis_P.cast<S>() * q(i);
    }
    RigidTransform<S>& X_WB = data.X_WB[i];
    // The joint axis is fixed in P up to the joint rotation about that very axis.
    Eigen::Vector3<S> axis_W;
    if (body.parent < 0) {
      X_WB.rotation = R_PB;
      X_WB.translation = p_PB;
      axis_W = joint.axis_P.cast<S>();
    } else {
      const RigidTransform<S>& X_WP = data.X_WB[body.parent];
      rotation_product<S>(X_WP.rotation, R_PB, X_WB.rotation);
      X_WB.translation = X_WP.translation + rotated<S>(X_WP.rotation, p_PB);
      axis_W = rotated<S>(X_WP.rotation, joint.axis_P);
    }
    align_ad_directions(X_WB);
    SpatialVector<S>& S_W = data.S_W[i];
    if (body.kind == JointKind::revolute) {
      S_W.template head<3>() = X_WB.translation.cross(axis_W);
      S_W.template tail<3>() = axis_W;
    } else {
      S_W.template head<3>() = axis_W;
      S_W.template tail<3>().setZero();
    }
  }
  return data.X_WB;
}

template <class S>
void position_stage(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q) {
  forward_kinematics<S>(model, data, q);
  for (int i = 0; i < model.dof(); ++i) set_spatial_inertia_W<S>(model.bodies[i].inertia, data.X_WB[i], data.I_W[i]);
}

template <class S>
const RigidTransform<S>& frame_placement_after_kinematics(const Model& model, DataTpl<S>& data, int frame) {
  const Frame& f = model.frames.at(static_cast<std::size_t>(frame));
  const RigidTransform<S> X_BF = RigidTransform<S>::from_isometry(f.X_BF);
  data.X_WF = f.body < 0 ? X_BF : data.X_WB[f.body] * X_BF;
  return data.X_WF;
}

template <class S>
const RigidTransform<S>& frame_placement(const Model& model, DataTpl<S>& data, const ConstVectorRef<S>& q,
                                         int frame) {
  forward_kinematics<S>(model, data, q);
  return frame_placement_after_kinematics<S>(model, data, frame);
}

template <class S>
const Eigen::Matrix<S, 6, Eigen::Dynamic>& frame_jacobian(const Model& model, DataTpl<S>& data,
                                                          const ConstVectorRef<S>& q, int frame) {
  const Eigen::Vector3<S> p_WF = frame_placement<S>(model, data, q, frame).translation;
  data.J.setZero();
  for (int j = model.frames[frame].body; j >= 0; j = model.bodies[j].parent) {
    // S_W is the motion of the point at the world origin; shift it to the frame origin.
    const SpatialVector<S>& S_W = data.S_W[j];
    data.J.col(j).template head<3>() = S_W.template head<3>() + S_W.template tail<3>().cross(p_WF);
    data.J.col(j).template tail<3>() = S_W.template tail<3>();
  }
  return data.J;
}

#define NNM_INSTANTIATE_KINEMATICS(S)                                                                          \
  template const std::vector<RigidTransform<S>>& forward_kinematics<S>(const Model&, DataTpl<S>&,              \
                                                                       const ConstVectorRef<S>&);              \
  template void position_stage<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&);                       \
  template const RigidTransform<S>& frame_placement<S>(const Model&, DataTpl<S>&, const ConstVectorRef<S>&, int); \
  template const RigidTransform<S>& frame_placement_after_kinematics<S>(const Model&, DataTpl<S>&, int);       \
  template const Eigen::Matrix<S, 6, Eigen::Dynamic>& frame_jacobian<S>(const Model&, DataTpl<S>&,             \
                                                                        const ConstVectorRef<S>&, int);
NNM_INSTANTIATE_KINEMATICS(double)
NNM_INSTANTIATE_KINEMATICS(AdScalar)
NNM_INSTANTIATE_KINEMATICS(TimeJet2)
#undef NNM_INSTANTIATE_KINEMATICS

}  // namespace nnm
