#pragma once
// The workspace of every dynamics algorithm, sized once from a Model; the algorithms then never allocate (S = double).
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "engine/dynamics/spatial.hpp"
#include "engine/model/model.hpp"

namespace nnm {

// A joint-space vector argument; S is taken from the Data argument (type_identity keeps it out of deduction).
template <class S>
using ConstVectorRef = Eigen::Ref<const Eigen::VectorX<std::type_identity_t<S>>>;

// What forward_kinematics needs of one joint, taken from the Model once (a Data serves the Model it was built from):
// the joint frame J in the parent P at q = 0 and, revolute, R_PB(q) = R_PJ + sin q R_PJ [a] + (1 - cos q) R_PJ [a]^2.
struct JointConstants {
  Eigen::Matrix3d R_PJ;
  Eigen::Matrix3d R_PJ_axis_cross;     // R_PJ [a], a = Body::axis_J
  Eigen::Matrix3d R_PJ_axis_cross2;    // R_PJ [a]^2
  Eigen::Vector3d p_PJ;
  Eigen::Vector3d axis_P;              // R_PJ a: the joint axis in parent axes, whatever q
};

// Spatial quantities are in world axes about the world origin (Featherstone's ground coordinates): no per-body transforms
// of velocities, forces or inertias are needed between parent and child.
template <class S>
struct DataTpl {
  explicit DataTpl(const Model& model);

  std::vector<JointConstants> joints;          // of model.bodies, in their order
  std::vector<RigidTransform<S>> X_WB;         // body placements
  std::vector<SpatialVector<S>> S_W;           // joint motion subspace (unit joint rate)
  std::vector<SpatialMatrix<S>> I_W;           // position_stage: body spatial inertias
  std::vector<SpatialVector<S>> v_W;           // body spatial velocities
  std::vector<SpatialVector<S>> a_W;           // body spatial accelerations (gravity as a base acceleration)
  std::vector<SpatialVector<S>> f_W;           // RNEA: force the parent exerts through the joint
  std::vector<SpatialVector<S>> bias_a_W;      // ABA: velocity-product acceleration v x S qd
  std::vector<SpatialVector<S>> bias_f_W;      // ABA: articulated bias force
  std::vector<SpatialVector<S>> U_W;           // ABA: articulated inertia times S
  std::vector<SpatialMatrix<S>> composite_W;   // CRBA composite / ABA articulated inertias
  std::vector<SpatialMatrix<S>> coriolis_W;    // coriolis_matrix: composite body Coriolis matrices
  std::vector<S> D;                            // ABA: S^T I^A S
  std::vector<S> u;                            // ABA: tau - S^T p^A

  Eigen::VectorX<S> zero_n;                    // zero joint vector for v = 0 or a = 0 calls
  Eigen::VectorX<S> tau;                       // rnea, gravity_torque, nonlinear_effects
  Eigen::VectorX<S> qdd;                       // aba
  Eigen::MatrixX<S> M;                         // crba, both triangles
  Eigen::MatrixX<S> C;                         // coriolis_matrix
  Eigen::Matrix<S, 6, Eigen::Dynamic> J;       // frame_jacobian
  RigidTransform<S> X_WF;                      // frame_placement
};

using Data = DataTpl<double>;

}  // namespace nnm
