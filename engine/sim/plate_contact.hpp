#pragma once
// Impacts on a horizontal plate (physics.md 4, study 4.3): F_z = -K (z - z*) - d z' while the TCP is below z* and the
// plate pushes (F_z >= 0, never pulling), tau_ext = J_tcp^T [0 0 F_z 0 0 0]^T. Whether the contact is active is a
// discrete state the integrator switches at roots of z - z* and of the push.
#include <Eigen/Core>

#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

template <class S>
struct PlateContact {
  S height_m = S(0);                     // z of the TCP in the base frame
  S velocity_m_s = S(0);                 // z'
  S push_N = S(0);                       // -K (z - z*) - d z', the spring-damper force were it in contact
  S force_N = S(0);                      // push when active, else 0
  Eigen::VectorX<S> tau_ext_Nm;          // J_tcp^T [0 0 F_z 0 0 0]^T
};

// TCP height, vertical velocity and push at (q, q'); force and torque only when active.
template <class S>
void plate_contact(const Model& model, DataTpl<S>& data, int tcp_frame, const ImpactParams& plate,
                   const ConstVectorRef<S>& q, const ConstVectorRef<S>& qd, bool active, PlateContact<S>& out);

}  // namespace nnm
