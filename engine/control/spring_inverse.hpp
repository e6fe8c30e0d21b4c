#pragma once
// The spring along a motion: psi and its derivatives at a deflection, and e = psi^-1(tau(t)) with its time derivatives
// (ESP's new motor coordinate and the baseline's feed-forward need both).
#include "engine/elastic/elastic.hpp"

namespace nnm {

// psi(phi), psi'(phi), psi''(phi) of the element's exact local polynomial.
struct SpringLocal {
  double torque_Nm = 0.0;
  double stiffness_Nm_rad = 0.0;
  double curvature_Nm_rad2 = 0.0;
};
SpringLocal spring_local(const ElasticElement& element, double phi_rad);

// psi^-1(tau), also beyond the deflection bound on the element's smooth continuation (elastic.hpp), by Newton from
// the bound: a controller's virtual deflection may pass the bound while the real one stays inside. Throws
// std::runtime_error when the continuation does not reach tau (no spring, or a polynomial that turns).
double spring_deflection_for_torque(const ElasticElement& element, double tau_Nm);

// e = psi^-1(tau(t)), e' = tau' / psi'(e), e'' = (tau'' - psi''(e) e'^2) / psi'(e), and psi at e.
struct SpringInverseJet {
  double e_rad = 0.0;
  double e_d1_rad_s = 0.0;
  double e_d2_rad_s2 = 0.0;
  SpringLocal at_e;
};
SpringInverseJet spring_inverse_jet(const ElasticElement& element, double tau_Nm, double tau_d1_Nm_s,
                                    double tau_d2_Nm_s2);

}  // namespace nnm
