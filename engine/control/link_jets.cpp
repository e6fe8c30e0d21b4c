#include "engine/control/link_jets.hpp"

#include "engine/dynamics/kinematics.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {
namespace {

using Jet = TimeJet2;
using SpatialJet = SpatialVector<Jet>;

// (a + b) / 2, the mean of two polarized products.
SpatialJet mean(const SpatialJet& a, const SpatialJet& b) {
  SpatialJet m;
  for (int k = 0; k < 6; ++k) m(k) = {0.5 * (a(k).x + b(k).x), 0.5 * (a(k).x_d1 + b(k).x_d1), 0.5 * (a(k).x_d2 + b(k).x_d2)};
  return m;
}

}  // namespace

LinkJets::LinkJets(const Model& model)
    : model_(model), data_(model), inertia_W_(model.bodies.size()), w_W_(model.bodies.size()) {}

void LinkJets::set_position(const JetVector& q) {
  forward_kinematics<Jet>(model_, data_, q);
  for (int i = 0; i < model_.dof(); ++i)
    inertia_W_[i] = SpatialInertia<Jet>::from_body(model_.bodies[i].inertia).expressed_in(data_.X_WB[i]);
}

const LinkJets::JetVector& LinkJets::rnea(const JetVector& v, const JetVector& a) { return pass(v, v, a, false); }

const LinkJets::JetVector& LinkJets::bilinear_rnea(const JetVector& v, const JetVector& w, const JetVector& a) {
  return pass(v, w, a, true);
}

// RNEA (Featherstone 5.3, gravity as an upward base acceleration); polarized, its velocity products become
// 1/2 (V x S w + W x S v) and 1/2 (V x* I W + W x* I V), V and W the bodies' velocities from v and w.
const LinkJets::JetVector& LinkJets::pass(const JetVector& v, const JetVector& w, const JetVector& a, bool polarized) {
  SpatialJet a_base = SpatialJet::Zero();
  a_base.head<3>() = -model_.gravity_W.cast<Jet>();
  for (int i = 0; i < model_.dof(); ++i) {
    const int parent = model_.bodies[i].parent;
    const SpatialJet S_v = data_.S_W[i] * v(i);
    data_.v_W[i] = parent < 0 ? S_v : SpatialJet(data_.v_W[parent] + S_v);
    const SpatialInertia<Jet>& inertia = inertia_W_[i];
    data_.a_W[i] = (parent < 0 ? a_base : data_.a_W[parent]) + data_.S_W[i] * a(i);
    if (polarized) {
      const SpatialJet S_w = data_.S_W[i] * w(i);
      w_W_[i] = parent < 0 ? S_w : SpatialJet(w_W_[parent] + S_w);
      data_.a_W[i] += mean(cross_motion<Jet>(data_.v_W[i], S_w), cross_motion<Jet>(w_W_[i], S_v));
      data_.f_W[i] = inertia.momentum(data_.a_W[i]) + mean(cross_force<Jet>(data_.v_W[i], inertia.momentum(w_W_[i])),
                                                           cross_force<Jet>(w_W_[i], inertia.momentum(data_.v_W[i])));
    } else {
      data_.a_W[i] += cross_motion<Jet>(data_.v_W[i], S_v);
      data_.f_W[i] = inertia.momentum(data_.a_W[i]) + cross_force<Jet>(data_.v_W[i], inertia.momentum(data_.v_W[i]));
    }
  }
  return rnea_backward_pass<Jet>(model_, data_);
}

}  // namespace nnm
