#pragma once
// The monodromy as the shooter computed it before issue 10: DOP853 with the 2n variational columns inside its error
// test, the independent reference for the Magnus monodromy's tests.
#include <Eigen/Core>
#include <complex>
#include <vector>

#include "engine/modes/conservative_system.hpp"

namespace nnm::test {

// d(q, v)(tau) / d(q0, v0) from rest at q0, the state's tolerances the shooter's (rtol 1e-12, absolute ones scaled to
// the amplitude and to A pi / tau), the columns' at sensitivity_tol; steps gets the integrator's steps.
Eigen::MatrixXd dop853_monodromy(ConservativeSystem& system, const Eigen::VectorXd& q_ref, const Eigen::VectorXd& q0,
                                 double tau_s, double sensitivity_tol, long& steps);

// A brake orbit's multipliers without the trivial pair (a Jordan block at +1, which splits as the square root of any
// error): the two nearest +1 left out.
std::vector<std::complex<double>> nontrivial_multipliers(const Eigen::MatrixXd& monodromy);

// The largest distance from a multiplier of mu to the nearest of reference.
double multiplier_deviation(const std::vector<std::complex<double>>& mu,
                            const std::vector<std::complex<double>>& reference);

}  // namespace nnm::test
