#include "engine/control/link_jets.hpp"

#include "engine/dynamics/kinematics.hpp"
#include "engine/dynamics/rnea.hpp"

namespace nnm {
namespace {

using Jet = TimeJet2;
using SpatialJet = SpatialVector<Jet>;

// The spatial products of engine/dynamics/spatial.hpp written out on jets: Eigen's 3-vector cross products and 3x3
// products on a custom scalar were out-of-line calls at -O2 (60 % of the passes' instructions).

// x s, y + x s, x + y.
SpatialJet scaled(const SpatialJet& x, const Jet& s) {
  SpatialJet r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r(k) = x(k) * s;
  return r;
}
SpatialJet plus_scaled(const SpatialJet& y, const SpatialJet& x, const Jet& s) {
  SpatialJet r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r(k) = y(k) + x(k) * s;
  return r;
}
SpatialJet sum(const SpatialJet& x, const SpatialJet& y) {
  SpatialJet r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r(k) = x(k) + y(k);
  return r;
}

// V x M (motions about one point).
SpatialJet motion_cross(const SpatialJet& V, const SpatialJet& M) {
  SpatialJet r;
  r(0) = V(4) * M(2) - V(5) * M(1) + V(1) * M(5) - V(2) * M(4);
  r(1) = V(5) * M(0) - V(3) * M(2) + V(2) * M(3) - V(0) * M(5);
  r(2) = V(3) * M(1) - V(4) * M(0) + V(0) * M(4) - V(1) * M(3);
  r(3) = V(4) * M(5) - V(5) * M(4);
  r(4) = V(5) * M(3) - V(3) * M(5);
  r(5) = V(3) * M(4) - V(4) * M(3);
  return r;
}

// V x* F (a force seen from a frame moving with V).
SpatialJet force_cross(const SpatialJet& V, const SpatialJet& F) {
  SpatialJet r;
  r(0) = V(4) * F(2) - V(5) * F(1);
  r(1) = V(5) * F(0) - V(3) * F(2);
  r(2) = V(3) * F(1) - V(4) * F(0);
  r(3) = V(4) * F(5) - V(5) * F(4) + V(1) * F(2) - V(2) * F(1);
  r(4) = V(5) * F(3) - V(3) * F(5) + V(2) * F(0) - V(0) * F(2);
  r(5) = V(3) * F(4) - V(4) * F(3) + V(0) * F(1) - V(1) * F(0);
  return r;
}

// I V for the position stage's I_W = [[m 1, -[h]], [[h], I_O]], h = m c: [m v + w x h; I_O w + h x v]. The mass is a
// constant (no jet product), and I_W's structure spares the zero and repeated entries of the 6x6 product.
SpatialJet momentum(const SpatialMatrix<Jet>& I, const SpatialJet& V) {
  const double m = I(0, 0).x;
  const Jet &h0 = I(5, 1), &h1 = I(3, 2), &h2 = I(4, 0);
  SpatialJet r;
  r(0) = m * V(0) + V(4) * h2 - V(5) * h1;
  r(1) = m * V(1) + V(5) * h0 - V(3) * h2;
  r(2) = m * V(2) + V(3) * h1 - V(4) * h0;
  r(3) = I(3, 3) * V(3) + I(3, 4) * V(4) + I(3, 5) * V(5) + h1 * V(2) - h2 * V(1);
  r(4) = I(4, 3) * V(3) + I(4, 4) * V(4) + I(4, 5) * V(5) + h2 * V(0) - h0 * V(2);
  r(5) = I(5, 3) * V(3) + I(5, 4) * V(4) + I(5, 5) * V(5) + h0 * V(1) - h1 * V(0);
  return r;
}

// (a + b) / 2, the mean of two polarized products.
SpatialJet mean(const SpatialJet& a, const SpatialJet& b) {
  SpatialJet m;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) m(k) = {0.5 * (a(k).x + b(k).x), 0.5 * (a(k).x_d1 + b(k).x_d1), 0.5 * (a(k).x_d2 + b(k).x_d2)};
  return m;
}

}  // namespace

LinkJets::LinkJets(const Model& model) : model_(model), data_(model), w_W_(model.bodies.size()) {
  a_base_W_ = SpatialJet::Zero();
  for (int k = 0; k < 3; ++k) a_base_W_(k) = -model.gravity_W(k);
}

void LinkJets::set_position(const JetVector& q) { position_stage<Jet>(model_, data_, q); }

const LinkJets::JetVector& LinkJets::rnea(const JetVector& v, const JetVector& a) { return pass<false>(v, v, a); }

const LinkJets::JetVector& LinkJets::bilinear_rnea(const JetVector& v, const JetVector& w, const JetVector& a) {
  return pass<true>(v, w, a);
}

// RNEA (Featherstone 5.3, gravity as an upward base acceleration). With V = V_p + S v_i the velocity product
// V x S v_i is v_i (V_p x S); polarized it is 1/2 (V x S w_i + W x S v_i) = 1/2 (w_i V_p + v_i W_p) x S, and the
// force's 1/2 (V x* I W + W x* I V), V and W the bodies' velocities from v and w.
template <bool polarized>
const LinkJets::JetVector& LinkJets::pass(const JetVector& v, const JetVector& w, const JetVector& a) {
  for (int i = 0; i < model_.dof(); ++i) {
    const int parent = model_.bodies[i].parent;
    const SpatialJet& S = data_.S_W[i];
    const SpatialMatrix<Jet>& I = data_.I_W[i];
    SpatialJet &V = data_.v_W[i], &A = data_.a_W[i], &W = w_W_[i];
    if (parent < 0) {
      V = scaled(S, v(i));
      if (polarized) W = scaled(S, w(i));
      A = plus_scaled(a_base_W_, S, a(i));
    } else {
      const SpatialJet &V_p = data_.v_W[parent], &W_p = w_W_[parent];
      const SpatialJet product = polarized ? motion_cross(mean(scaled(V_p, w(i)), scaled(W_p, v(i))), S)
                                           : scaled(motion_cross(V_p, S), v(i));
      V = plus_scaled(V_p, S, v(i));
      if (polarized) W = plus_scaled(W_p, S, w(i));
      A = sum(plus_scaled(data_.a_W[parent], S, a(i)), product);
    }
    const SpatialJet I_V = momentum(I, V);
    data_.f_W[i] = sum(momentum(I, A), polarized ? mean(force_cross(V, momentum(I, W)), force_cross(W, I_V))
                                                 : force_cross(V, I_V));
  }
  return rnea_backward_pass<Jet>(model_, data_);
}

}  // namespace nnm
