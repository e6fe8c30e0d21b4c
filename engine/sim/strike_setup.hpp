#pragma once
// The strike learning of a scenario (engine/control/strike_learning.hpp): its target on the plate, the hit's
// sensitivity to the motors on the target orbit, and the moved equilibrium's potential.
#include <memory>

#include "engine/control/strike_learning.hpp"
#include "engine/modes/equilibrium.hpp"
#include "engine/modes/modes.hpp"
#include "engine/plant/elastic_arm.hpp"
#include "engine/sim/simulate.hpp"

namespace nnm {

// The learning for params on plate about the equilibrium eq. The hit's sensitivity S_hit = A^T (I - v n^T / n^T v) S_3:
// S_3 the palm's shift for a motor shift at q_hit, where the target orbit's palm path crosses the plate, with the orbit
// carried along by the equilibrium's shift (palm_sensitivity_at); carried along the path direction v there (a shifted
// path crosses a fixed plate elsewhere along it), in the plate axes A. The window: strike_window_hits of the slowest
// linear mode. And the potential of the moved equilibrium for Energy Pumping's energy. The request passed
// check_simulation_request (a plate, a TCP).
std::shared_ptr<StrikeLearning> make_strike_learning(const ElasticArm& arm, const Equilibrium& eq,
                                                     const ImpactParams& plate, const GeneratorPoint& target,
                                                     double slowest_omega_rad_s, const StrikeLearningParams& params);

// The hits per period of the slowest linear mode (one hit per period of the target orbit), at least 1.
int strike_window_hits(double slowest_omega_rad_s, double target_period_s);

// S_3 (3 x n) = d p_tcp(q + q_eq(theta) - q_eq(theta_0)) / d theta at theta_0, by central differences of the static
// equilibrium: the palm at configuration q when the motion moves with the equilibrium (at q = q_eq: the rest point's).
Eigen::MatrixXd palm_sensitivity_at(const ElasticArm& arm, const Equilibrium& eq, const Eigen::VectorXd& q_rad);

// The first segment (k, k + 1) of a palm path (3 x N) whose ends lie on either side of the plane, and the fraction s
// along it where it crosses; k = -1 when it never does.
struct PathCrossing {
  Eigen::Index k = -1;
  double s = 0.0;
};
PathCrossing path_crossing(const Eigen::MatrixXd& palm_path_W, const PlatePlane& plane);

// The unit direction, downwards through the plane, of the palm path at its crossing; the normal itself when the path
// never crosses (a hit then moves as the rest point does).
Eigen::Vector3d path_direction_at_plate(const Eigen::MatrixXd& palm_path_W, const PlatePlane& plane);

}  // namespace nnm
