#include "engine/control/spring_inverse.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/control/time_jet.hpp"

namespace nnm {

SpringLocal spring_local(const ElasticElement& element, double phi_rad) {
  const TimeJet2 psi = elastic_torque<TimeJet2>(element, time_jet(phi_rad, 1.0, 0.0));
  return {jet_value(psi), jet_d1(psi), jet_d2(psi)};
}

double spring_deflection_for_torque(const ElasticElement& element, double tau_Nm) {
  const DeflectionBound bound = elastic_deflection_bound(element);
  const bool finite_bounds = std::isfinite(bound.lower_rad) && std::isfinite(bound.upper_rad);
  if (!finite_bounds || (tau_Nm >= elastic_torque(element, bound.lower_rad) &&
                         tau_Nm <= elastic_torque(element, bound.upper_rad))) {
    if (std::holds_alternative<NoSpringElement>(element))
      throw std::runtime_error("a joint without spring cannot transmit " + std::to_string(tau_Nm) + " N m");
    return elastic_deflection_for_torque(element, tau_Nm);
  }
  // Beyond the bound: Newton on the continuation, which is increasing and convex outward for FSJ and linear for
  // tables, so the iterates approach the root from outside after the first step.
  double phi = tau_Nm > 0.0 ? bound.upper_rad : bound.lower_rad;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double stiffness = elastic_stiffness(element, phi);
    if (!(stiffness > 0.0)) break;
    const double step = (elastic_torque(element, phi) - tau_Nm) / stiffness;
    phi -= step;
    if (std::abs(step) <= 1e-15 * (1.0 + std::abs(phi))) return phi;
  }
  throw std::runtime_error("the spring's continuation beyond its deflection bound does not reach " +
                           std::to_string(tau_Nm) + " N m");
}

SpringInverseJet spring_inverse_jet(const ElasticElement& element, double tau_Nm, double tau_d1_Nm_s,
                                    double tau_d2_Nm_s2) {
  SpringInverseJet jet;
  jet.e_rad = spring_deflection_for_torque(element, tau_Nm);
  jet.at_e = spring_local(element, jet.e_rad);
  jet.e_d1_rad_s = tau_d1_Nm_s / jet.at_e.stiffness_Nm_rad;
  jet.e_d2_rad_s2 =
      (tau_d2_Nm_s2 - jet.at_e.curvature_Nm_rad2 * jet.e_d1_rad_s * jet.e_d1_rad_s) / jet.at_e.stiffness_Nm_rad;
  return jet;
}

}  // namespace nnm
