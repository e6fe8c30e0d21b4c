#pragma once
// Impacts on a plate (physics.md 4, study 4.3): with the TCP's penetration delta = -n^T (p - p0) below the plane
// through p0 with unit normal n, the push along n is linear K delta + d delta' or Hunt-Crossley
// delta^n (k + lambda delta'); F = push while the TCP is below the plane and the plate pushes (never pulling),
// tau_ext = J_v^T n F. Whether the contact is active is a discrete state the integrator switches at roots of the
// distance and of the push's sign.
#include <Eigen/Core>

#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

template <class S>
struct PlateContact {
  S distance_m = S(0);                   // n^T (p - p0): above the plane > 0
  S velocity_m_s = S(0);                 // its rate n^T p'
  S push_N = S(0);                       // the force along n were the TCP in contact
  S push_sign = S(0);                    // has the sign of push while delta > 0 (linear: push; Hunt-Crossley: k + lambda delta')
  S force_N = S(0);                      // push when active, else 0
  Eigen::VectorX<S> tau_ext_Nm;          // J_v^T n F
};

// Distance, normal velocity and push at (q, q') for a plate whose plane's normal has unit length; force and torque
// only when active.
void plate_contact(const Model& model, Data& data, int tcp_frame, const ImpactParams& plate,
                   const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd, bool active,
                   PlateContact<double>& out);

// The same after forward_kinematics (or position_stage) at q in data, in any scalar (double, AdScalar, TimeJet2).
template <class S>
void plate_contact_after_kinematics(const Model& model, DataTpl<S>& data, int tcp_frame, const ImpactParams& plate,
                                    const ConstVectorRef<S>& qd, bool active, PlateContact<S>& out);

}  // namespace nnm
