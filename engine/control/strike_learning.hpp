#pragma once
// Iterative learning of the strike point (the study's 5.2, with impacts): after every hit (the palm crossing the plate
// downwards) the miss e_k = P (p*_W - p_hit,k), in the plate's two tangent axes, moves Energy Pumping's motor
// equilibrium by a motor-side offset, Dtheta_{k+1} = Dtheta_k + gain S^+ mean(e_k, .., e_{k-m+1}), S = dP p_hit/d theta_0
// the hit's sensitivity to the motors (a motor-side correction, not a force at the palm). The mean over the last m hits
// (m = the window) keeps out of the correction a slow mode that the hits excite and sample m times per period: fed
// back hit by hit it grows (on the David-like arm the 2.1 Hz shoulder mode under 6.4 Hz hits, m = 3).
// On a linear plant with m = 1, e_{k+1} = (1 - gain) e_k: geometric.
// A moved theta_0 moves the equilibrium and its potential V_rest: Energy Pumping measures its energy from the moved one
// (rest_potential_shift_J), or the energy it regulates would no longer be the mode's and the amplitude, so the hit,
// would drift with every correction.
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace nnm {

struct StrikeCycle {
  double t_s = 0.0;
  Eigen::Vector3d p_hit_W = Eigen::Vector3d::Zero();
  Eigen::Vector2d miss_m = Eigen::Vector2d::Zero();   // p* - p_hit in the plate's tangent axes
};

// V_rest(theta_0 + offset) - V_rest(theta_0) [J], V_rest(theta) the potential at the static equilibrium of motors at theta.
using RestPotentialShift = std::function<double(const Eigen::VectorXd& offset_rad)>;

class StrikeLearning {
 public:
  // axes_W: the plate's two unit tangents (3 x 2); sensitivity (2 x n): S in those axes; gain 0 only measures;
  // window_hits m >= 1 (fewer at the first hits); rest_potential_shift empty: a plant whose equilibrium potential does
  // not move with theta_0 (the shift stays 0).
  StrikeLearning(Eigen::Vector3d target_W, Eigen::Matrix<double, 3, 2> axes_W, const Eigen::MatrixXd& sensitivity_m_rad,
                 double gain, int window_hits = 1, RestPotentialShift rest_potential_shift = {});

  // A hit at t: recorded, and (gain > 0) the offset corrected. Returns whether the offset changed.
  bool record_hit(double t_s, const Eigen::Vector3d& p_hit_W);

  const Eigen::VectorXd& offset_rad() const { return offset_rad_; }
  // V_rest at the current offset less V_rest at none: what Energy Pumping subtracts from E.
  double rest_potential_shift_J() const { return rest_potential_shift_J_; }
  const std::vector<StrikeCycle>& cycles() const { return cycles_; }
  const Eigen::Vector3d& target_W() const { return target_W_; }
  double gain() const { return gain_; }
  int window_hits() const { return static_cast<int>(window_hits_); }

 private:
  Eigen::Vector3d target_W_;
  Eigen::Matrix<double, 3, 2> axes_W_;
  Eigen::MatrixXd correction_rad_m_;                   // gain S^+ (n x 2)
  double gain_;
  std::size_t window_hits_;
  RestPotentialShift rest_potential_shift_;
  Eigen::VectorXd offset_rad_;
  double rest_potential_shift_J_ = 0.0;
  std::vector<StrikeCycle> cycles_;
};

// Two unit tangents of the plane with unit normal n_W, the first along the base x axis projected (or y, for a plate
// facing x): for a horizontal plate, x and y.
Eigen::Matrix<double, 3, 2> plate_axes(const Eigen::Vector3d& normal_W);

}  // namespace nnm
