#include "engine/sim/plate_contact.hpp"

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/kinematics.hpp"

namespace nnm {

template <class S>
void plate_contact(const Model& model, DataTpl<S>& data, int tcp_frame, const ImpactParams& plate,
                   const ConstVectorRef<S>& q, const ConstVectorRef<S>& qd, bool active, PlateContact<S>& out) {
  const Eigen::Matrix<S, 6, Eigen::Dynamic>& J = frame_jacobian<S>(model, data, q, tcp_frame);
  out.height_m = data.X_WF.translation.z();
  out.velocity_m_s = J.row(2).dot(qd);
  out.push_N = -plate.stiffness_N_m * (out.height_m - plate.plate_height_m) - plate.damping_Ns_m * out.velocity_m_s;
  out.force_N = active ? out.push_N : S(0);
  out.tau_ext_Nm = J.row(2).transpose() * out.force_N;
}

template void plate_contact<double>(const Model&, DataTpl<double>&, int, const ImpactParams&,
                                    const ConstVectorRef<double>&, const ConstVectorRef<double>&, bool,
                                    PlateContact<double>&);
template void plate_contact<TimeJet2>(const Model&, DataTpl<TimeJet2>&, int, const ImpactParams&,
                                      const ConstVectorRef<TimeJet2>&, const ConstVectorRef<TimeJet2>&, bool,
                                      PlateContact<TimeJet2>&);
template void plate_contact<AdScalar>(const Model&, DataTpl<AdScalar>&, int, const ImpactParams&,
                                      const ConstVectorRef<AdScalar>&, const ConstVectorRef<AdScalar>&, bool,
                                      PlateContact<AdScalar>&);

}  // namespace nnm
