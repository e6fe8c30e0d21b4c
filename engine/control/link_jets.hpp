#pragma once
// The links' position stage in second-order time jets (forward kinematics at q(t) and the bodies' inertias in world
// axes), computed once per evaluation and shared by the RNEA passes on it: the link jerk and the ESP law's tau_c.
#include <Eigen/Core>
#include <vector>

#include "engine/dynamics/autodiff.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

class LinkJets {
 public:
  using JetVector = Eigen::VectorX<TimeJet2>;
  explicit LinkJets(const Model& model);

  // The stage at q(t) (jets of q: q, q', q'').
  void set_position(const JetVector& q);
  // M(q) a + C(q, v) v + g(q) at the stage.
  const JetVector& rnea(const JetVector& v, const JetVector& a);
  // M(q) a + B(v, w) + g(q) at the stage, B the symmetric bilinear form of the velocity terms (B(v, v) = C(q, v) v).
  const JetVector& bilinear_rnea(const JetVector& v, const JetVector& w, const JetVector& a);
  // The stage's kinematics (X_WB, S_W), e.g. for the plate contact.
  DataTpl<TimeJet2>& data() { return data_; }

 private:
  template <bool polarized>
  const JetVector& pass(const JetVector& v, const JetVector& w, const JetVector& a);

  const Model& model_;
  DataTpl<TimeJet2> data_;                       // position_stage in jets: X_WB, S_W and the world inertias I_W
  std::vector<SpatialVector<TimeJet2>> w_W_;     // the bodies' velocities from w in a polarized pass
  SpatialVector<TimeJet2> a_base_W_;             // gravity as an upward base acceleration
};

}  // namespace nnm
