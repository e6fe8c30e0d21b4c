#pragma once
// The links' position stage in second-order time jets (forward kinematics at q(t) and the bodies' inertias in world
// axes), computed once per evaluation and shared by the RNEA passes on it: the link jerk and the ESP law's tau_c.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "engine/control/time_jet.hpp"
#include "engine/dynamics/data.hpp"
#include "engine/model/model.hpp"

namespace nnm {

class LinkJets {
 public:
  using JetVector = Eigen::VectorX<TimeJet2>;
  explicit LinkJets(const Model& model);

  // The stage at q(t) (jets of q: q, q', q'').
  void set_position(const JetVector& q);
  // M(q) a + C(q, v) v + g(q) at the stage and its first time derivative; x'' is not computed (NaN): the link jerk
  // needs x' only, and first-order jets halve the pass.
  const JetVector& rnea(const JetVector& v, const JetVector& a);
  // M(q) a + B(v, w) + g(q) at the stage, B the symmetric bilinear form of the velocity terms (B(v, v) = C(q, v) v).
  const JetVector& bilinear_rnea(const JetVector& v, const JetVector& w, const JetVector& a);
  // The stage's kinematics (X_WB, S_W), e.g. for the plate contact.
  DataTpl<TimeJet2>& data() { return data_; }

 private:
  // A pass's body quantities in jets J, spatial 6-vectors [linear; angular] in world axes about the world origin.
  template <class J>
  struct BodyJets {
    explicit BodyJets(std::size_t bodies) : V(bodies), W(bodies), A(bodies), f(bodies) {}
    std::vector<std::array<J, 6>> V, W, A, f;   // velocities from v and w, accelerations, joint forces
  };

  template <bool polarized, class J>
  const JetVector& pass(BodyJets<J>& bodies, const JetVector& v, const JetVector& w, const JetVector& a);

  const Model& model_;
  DataTpl<TimeJet2> data_;            // position_stage in jets: X_WB, S_W and the world inertias I_W
  BodyJets<TimeJet1> first_order_;    // the link jerk's pass
  BodyJets<TimeJet2> second_order_;   // the bilinear pass
  JetVector tau_;
};

}  // namespace nnm
