#pragma once
// Spatial algebra on fixed-size Eigen types, scalar S: 6-vectors ordered [linear; angular], rigid transforms, inertias.
#include <Eigen/Core>

#include "engine/model/model.hpp"

namespace nnm {

// A motion (twist, acceleration) or force (wrench) 6-vector, [linear; angular], about a stated reference point.
template <class S>
using SpatialVector = Eigen::Matrix<S, 6, 1>;
template <class S>
using SpatialMatrix = Eigen::Matrix<S, 6, 6>;

// [w] with [w] x = w x x.
template <class S>
Eigen::Matrix3<S> skew(const Eigen::Vector3<S>& w) {
  Eigen::Matrix3<S> W;
  W << S(0), -w.z(), w.y(), w.z(), S(0), -w.x(), -w.y(), w.x(), S(0);
  return W;
}

// v x m: motion m seen from a frame moving with v (both about the same point).
template <class S>
SpatialVector<S> cross_motion(const SpatialVector<S>& v, const SpatialVector<S>& m) {
  SpatialVector<S> r;
  r.template head<3>() = v.template tail<3>().cross(m.template head<3>()) + v.template head<3>().cross(m.template tail<3>());
  r.template tail<3>() = v.template tail<3>().cross(m.template tail<3>());
  return r;
}

// v x* f: force f seen from a frame moving with v (both about the same point).
template <class S>
SpatialVector<S> cross_force(const SpatialVector<S>& v, const SpatialVector<S>& f) {
  SpatialVector<S> r;
  r.template head<3>() = v.template tail<3>().cross(f.template head<3>());
  r.template tail<3>() = v.template tail<3>().cross(f.template tail<3>()) + v.template head<3>().cross(f.template head<3>());
  return r;
}

// The matrix of m -> v x m.
template <class S>
SpatialMatrix<S> cross_motion_matrix(const SpatialVector<S>& v) {
  SpatialMatrix<S> X = SpatialMatrix<S>::Zero();
  X.template topLeftCorner<3, 3>() = skew<S>(v.template tail<3>());
  X.template topRightCorner<3, 3>() = skew<S>(v.template head<3>());
  X.template bottomRightCorner<3, 3>() = X.template topLeftCorner<3, 3>();
  return X;
}

// The matrix of v -> v x* f (a skew-symmetric matrix).
template <class S>
SpatialMatrix<S> cross_force_of_motion_matrix(const SpatialVector<S>& f) {
  SpatialMatrix<S> X = SpatialMatrix<S>::Zero();
  X.template topRightCorner<3, 3>() = -skew<S>(f.template head<3>());
  X.template bottomLeftCorner<3, 3>() = X.template topRightCorner<3, 3>();
  X.template bottomRightCorner<3, 3>() = -skew<S>(f.template tail<3>());
  return X;
}

// X_AB: pose of frame B in frame A, p_A = rotation * p_B + translation.
template <class S>
struct RigidTransform {
  Eigen::Matrix3<S> rotation = Eigen::Matrix3<S>::Identity();
  Eigen::Vector3<S> translation = Eigen::Vector3<S>::Zero();

  static RigidTransform from_isometry(const Eigen::Isometry3d& X) {
    return {X.linear().cast<S>(), X.translation().cast<S>()};
  }
  // X_AC = X_AB * X_BC.
  RigidTransform operator*(const RigidTransform& X_BC) const {
    return {rotation * X_BC.rotation, rotation * X_BC.translation + translation};
  }
  RigidTransform inverse() const {
    return {rotation.transpose(), -(rotation.transpose() * translation)};
  }
  Eigen::Vector3<S> apply(const Eigen::Vector3<S>& p_B) const { return rotation * p_B + translation; }
};

// Mass, centre of mass and rotational inertia about the centre of mass, all in one frame's axes and origin.
template <class S>
struct SpatialInertia {
  S mass_kg = S(0);
  Eigen::Vector3<S> p_com = Eigen::Vector3<S>::Zero();
  Eigen::Matrix3<S> I_com = Eigen::Matrix3<S>::Zero();

  static SpatialInertia from_body(const BodyInertia& inertia) {
    return {S(inertia.mass_kg), inertia.p_BoBcm_B.cast<S>(), inertia.I_Bcm_B.cast<S>()};
  }
  // This inertia, given in frame B, expressed in frame A.
  SpatialInertia expressed_in(const RigidTransform<S>& X_AB) const {
    return {mass_kg, X_AB.apply(p_com), X_AB.rotation * I_com * X_AB.rotation.transpose()};
  }
  // Momentum I v of the body moving with spatial velocity v (same reference point as p_com's origin).
  SpatialVector<S> momentum(const SpatialVector<S>& v) const {
    SpatialVector<S> h;
    const Eigen::Vector3<S> v_com = v.template head<3>() + v.template tail<3>().cross(p_com);
    h.template head<3>() = mass_kg * v_com;
    h.template tail<3>() = I_com * v.template tail<3>() + p_com.cross(h.template head<3>());
    return h;
  }
  // The 6x6 matrix [[m 1, -m [c]], [m [c], I_com - m [c]^2]], with -[c]^2 = |c|^2 1 - c c^T.
  SpatialMatrix<S> matrix() const {
    SpatialMatrix<S> I6;
    const Eigen::Matrix3<S> mc = mass_kg * skew<S>(p_com);
    const Eigen::Vector3<S> m_p_com = mass_kg * p_com;
    I6.template topLeftCorner<3, 3>() = mass_kg * Eigen::Matrix3<S>::Identity();
    I6.template topRightCorner<3, 3>() = -mc;
    I6.template bottomLeftCorner<3, 3>() = mc;
    I6.template bottomRightCorner<3, 3>().noalias() = I_com - m_p_com * p_com.transpose();
    I6.template bottomRightCorner<3, 3>().diagonal().array() += m_p_com.dot(p_com);
    return I6;
  }
};

}  // namespace nnm
