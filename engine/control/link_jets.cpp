#include "engine/control/link_jets.hpp"

#include <limits>
#include <type_traits>

#include "engine/dynamics/kinematics.hpp"

namespace nnm {
namespace {

using Jet = TimeJet2;
template <class J>
using Spatial = std::array<J, 6>;

// The spatial products of engine/dynamics/spatial.hpp written out on jets (Eigen's 3-vector cross products and 3x3
// products on a custom scalar were out-of-line calls at -O2, 60 % of the passes' instructions). The stage's
// quantities (S, I) are second-order jets, the pass's are J; products keep J.

// x s, y + x s, x + y, (x + y) / 2.
template <class J, class X>
Spatial<J> scaled(const X& x, const J& s) {
  Spatial<J> r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r[k] = x[k] * s;
  return r;
}
template <class J, class X>
Spatial<J> plus_scaled(const Spatial<J>& y, const X& x, const J& s) {
  Spatial<J> r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r[k] = y[k] + x[k] * s;
  return r;
}
template <class J>
Spatial<J> sum(const Spatial<J>& x, const Spatial<J>& y) {
  Spatial<J> r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r[k] = x[k] + y[k];
  return r;
}
template <class J>
Spatial<J> mean(const Spatial<J>& x, const Spatial<J>& y) {
  Spatial<J> r;
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) r[k] = 0.5 * (x[k] + y[k]);
  return r;
}

// V x M (motions about one point).
template <class J, class M>
Spatial<J> motion_cross(const Spatial<J>& V, const M& m) {
  return {V[4] * m[2] - V[5] * m[1] + V[1] * m[5] - V[2] * m[4],
          V[5] * m[0] - V[3] * m[2] + V[2] * m[3] - V[0] * m[5],
          V[3] * m[1] - V[4] * m[0] + V[0] * m[4] - V[1] * m[3],
          V[4] * m[5] - V[5] * m[4],
          V[5] * m[3] - V[3] * m[5],
          V[3] * m[4] - V[4] * m[3]};
}

// V x* F (a force seen from a frame moving with V).
template <class J>
Spatial<J> force_cross(const Spatial<J>& V, const Spatial<J>& F) {
  return {V[4] * F[2] - V[5] * F[1],
          V[5] * F[0] - V[3] * F[2],
          V[3] * F[1] - V[4] * F[0],
          V[4] * F[5] - V[5] * F[4] + V[1] * F[2] - V[2] * F[1],
          V[5] * F[3] - V[3] * F[5] + V[2] * F[0] - V[0] * F[2],
          V[3] * F[4] - V[4] * F[3] + V[0] * F[1] - V[1] * F[0]};
}

// I V for the position stage's I_W = [[m 1, -[h]], [[h], I_O]], h = m c: [m v + w x h; I_O w + h x v]. The mass is a
// constant (no jet product), and I_W's structure spares the zero and repeated entries of the 6x6 product.
template <class J>
Spatial<J> momentum(const SpatialMatrix<Jet>& I, const Spatial<J>& V) {
  const double m = I(0, 0).x;
  const Jet &h0 = I(5, 1), &h1 = I(3, 2), &h2 = I(4, 0);
  return {m * V[0] + V[4] * h2 - V[5] * h1,
          m * V[1] + V[5] * h0 - V[3] * h2,
          m * V[2] + V[3] * h1 - V[4] * h0,
          I(3, 3) * V[3] + I(3, 4) * V[4] + I(3, 5) * V[5] + h1 * V[2] - h2 * V[1],
          I(4, 3) * V[3] + I(4, 4) * V[4] + I(4, 5) * V[5] + h2 * V[0] - h0 * V[2],
          I(5, 3) * V[3] + I(5, 4) * V[4] + I(5, 5) * V[5] + h0 * V[1] - h1 * V[0]};
}

// S . f over the six entries.
template <class J>
J dot(const SpatialVector<Jet>& S, const Spatial<J>& f) {
  J r = S[0] * f[0];
#pragma GCC unroll 5
  for (int k = 1; k < 6; ++k) r = r + S[k] * f[k];
  return r;
}

// The pass's jet of an input; a first-order one drops x''.
template <class J>
J input(const Jet& x) {
  if constexpr (std::is_same_v<J, Jet>) return x;
  else return J(x);
}

// The output as a second-order jet; a first-order pass leaves x'' undefined (NaN), so a misuse shows.
template <class J>
Jet output(const J& x) {
  if constexpr (std::is_same_v<J, Jet>) return x;
  else return Jet(x.x, x.x_d1, std::numeric_limits<double>::quiet_NaN());
}

}  // namespace

LinkJets::LinkJets(const Model& model)
    : model_(model),
      data_(model),
      first_order_(model.bodies.size()),
      second_order_(model.bodies.size()),
      tau_(model.dof()) {}

void LinkJets::set_position(const JetVector& q) { position_stage<Jet>(model_, data_, q); }

const LinkJets::JetVector& LinkJets::rnea(const JetVector& v, const JetVector& a) {
  return pass<false>(first_order_, v, v, a);
}

const LinkJets::JetVector& LinkJets::bilinear_rnea(const JetVector& v, const JetVector& w, const JetVector& a) {
  return pass<true>(second_order_, v, w, a);
}

// RNEA (Featherstone 5.3, gravity as an upward base acceleration). With V = V_p + S v_i the velocity product
// V x S v_i is v_i (V_p x S); polarized it is 1/2 (V x S w_i + W x S v_i) = 1/2 (w_i V_p + v_i W_p) x S, and the
// force's 1/2 (V x* I W + W x* I V), V and W the bodies' velocities from v and w.
template <bool polarized, class J>
const LinkJets::JetVector& LinkJets::pass(BodyJets<J>& bodies, const JetVector& v, const JetVector& w,
                                          const JetVector& a) {
  Spatial<J> a_base{};
  for (int k = 0; k < 3; ++k) a_base[k] = J(-model_.gravity_W(k));
  const int n = model_.dof();
  for (int i = 0; i < n; ++i) {
    const int parent = model_.bodies[i].parent;
    const SpatialVector<Jet>& S = data_.S_W[i];
    const SpatialMatrix<Jet>& I = data_.I_W[i];
    const J v_i = input<J>(v(i)), w_i = input<J>(w(i)), a_i = input<J>(a(i));
    Spatial<J>& V = bodies.V[i];
    Spatial<J>& W = bodies.W[i];
    Spatial<J>& A = bodies.A[i];
    if (parent < 0) {
      V = scaled(S, v_i);
      if (polarized) W = scaled(S, w_i);
      A = plus_scaled(a_base, S, a_i);
    } else {
      const Spatial<J>& V_p = bodies.V[parent];
      const Spatial<J>& W_p = bodies.W[parent];
      const Spatial<J> product =
          polarized ? motion_cross(mean(scaled(V_p, w_i), scaled(W_p, v_i)), S) : scaled(motion_cross(V_p, S), v_i);
      V = plus_scaled(V_p, S, v_i);
      if (polarized) W = plus_scaled(W_p, S, w_i);
      A = sum(plus_scaled(bodies.A[parent], S, a_i), product);
    }
    const Spatial<J> I_V = momentum(I, V);
    bodies.f[i] = sum(momentum(I, A), polarized ? mean(force_cross(V, momentum(I, W)), force_cross(W, I_V))
                                                : force_cross(V, I_V));
  }
  // Backward: tau_i = S_i . f_i, each body's force added to its parent's.
  for (int i = n - 1; i >= 0; --i) {
    tau_(i) = output(dot(data_.S_W[i], bodies.f[i]));
    const int parent = model_.bodies[i].parent;
    if (parent >= 0) bodies.f[parent] = sum(bodies.f[parent], bodies.f[i]);
  }
  return tau_;
}

}  // namespace nnm
