#include "engine/sim/plate_contact.hpp"

#include <cmath>

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {
namespace {

double value_of(double x) { return x; }
double value_of(const AdScalar& x) { return x.value(); }
double value_of(const TimeJet2& x) { return x.value(); }

// x^n for x > 0 (exp and log carry every scalar type's derivatives), 0 at and below 0.
template <class S>
S positive_power(const S& x, double exponent) {
  using std::exp;
  using std::log;
  if (!(value_of(x) > 0.0)) return S(0);
  return exp(exponent * log(x));
}

}  // namespace

template <class S>
void plate_contact_after_kinematics(const Model& model, DataTpl<S>& data, int tcp_frame, const ImpactParams& plate,
                                    const ConstVectorRef<S>& qd, bool active, PlateContact<S>& out) {
  const PlatePlane plane = plate_plane(plate);
  const Eigen::Vector3<S> normal_W = plane.normal_W.cast<S>();
  const Eigen::Vector3<S> p_WTcp_W = frame_placement_after_kinematics<S>(model, data, tcp_frame).translation;
  out.distance_m = normal_W.dot(p_WTcp_W - plane.point_W.cast<S>());
  // n^T J_v: each supporting joint's S_W moves the world origin; shifted to the TCP, n^T (v_O + omega x p).
  const Eigen::Vector3<S> p_cross_n = p_WTcp_W.cross(normal_W);
  // (n^T J_v)^T is built in tau_ext_Nm, which becomes J_v^T n F at the end (no vector of its own).
  Eigen::VectorX<S>& normal_jacobian = out.tau_ext_Nm;
  normal_jacobian.setZero(qd.size());
  for (int j = model.frames[tcp_frame].body; j >= 0; j = model.bodies[j].parent)
    normal_jacobian(j) = normal_W.dot(data.S_W[j].template head<3>()) + p_cross_n.dot(data.S_W[j].template tail<3>());
  out.velocity_m_s = normal_jacobian.dot(qd);
  const S delta = -out.distance_m, delta_d1 = -out.velocity_m_s;
  switch (plate.law) {
    case ContactLaw::linear:
      out.push_N = plate.stiffness_N_m * delta + plate.damping_Ns_m * delta_d1;
      out.push_sign = out.push_N;
      break;
    case ContactLaw::hunt_crossley: {
      const HuntCrossleyParams& hc = plate.hunt_crossley;
      out.push_sign = hc.stiffness_N_mn + hc.damping_Ns_mn1 * delta_d1;
      out.push_N = positive_power(delta, hc.exponent) * out.push_sign;
      break;
    }
  }
  out.force_N = active ? out.push_N : S(0);
  normal_jacobian *= out.force_N;
}

void plate_contact(const Model& model, Data& data, int tcp_frame, const ImpactParams& plate,
                   const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd, bool active,
                   PlateContact<double>& out) {
  forward_kinematics<double>(model, data, q);
  plate_contact_after_kinematics<double>(model, data, tcp_frame, plate, qd, active, out);
}

#define NNM_INSTANTIATE_PLATE_CONTACT(S)                                                                        \
  template void plate_contact_after_kinematics<S>(const Model&, DataTpl<S>&, int, const ImpactParams&,            \
                                                  const ConstVectorRef<S>&, bool, PlateContact<S>&);
NNM_INSTANTIATE_PLATE_CONTACT(double)
NNM_INSTANTIATE_PLATE_CONTACT(TimeJet2)
NNM_INSTANTIATE_PLATE_CONTACT(AdScalar)
#undef NNM_INSTANTIATE_PLATE_CONTACT

}  // namespace nnm
