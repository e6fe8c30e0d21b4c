#pragma once
// The one engine entry point for nonlinear normal modes (physics.md 2): equilibrium, linear modes, generators by
// brake-orbit shooting and pseudo-arclength continuation, Floquet stability, eigenmanifold samples, Fourier references.
#include <Eigen/Core>
#include <atomic>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "engine/model/robot.hpp"
#include "engine/model/setup_request.hpp"
#include "engine/modes/fourier_reference.hpp"

namespace nnm {

// What a generator does at a branch point (a brake-orbit branch crossing it: det [J; t^T] changes sign).
// continue_through: flag the point and go on along the same branch; stop: end there (StopReason::branch_point);
// switch_branch: at the first one, follow the bifurcating branch instead (AUTO's and NNMcont's branch switching).
enum class BranchPointAction { continue_through, stop, switch_branch };

// "continue", "stop", "switch".
const char* branch_point_action_name(BranchPointAction action);

// Numerical settings of shooting and continuation; the defaults meet physics.md's tolerances on the David-like arm.
struct ContinuationOptions {
  double seed_energy_J = 1e-4;           // energy of the first orbit (physics.md 2: about 1e-4 J)
  double residual_tol_rad_s = 5e-10;     // Newton stops below this; half the spec's 1e-9 leaves room for integration error
  int max_newton_iterations = 8;         // exact Newton iterations per point; more: the step shrinks
  // Step control: the next step aims at this distance between predicted and corrected point in (q, omega_k tau).
  double predictor_error_target_rad = 1.5e-2;
  double min_step_factor = 0.6;          // bounds of the step's change from one point to the next; a rejected step
  double max_step_factor = 4.0;          // is retried min_step_factor times as long
  double max_step_rad = 0.3;             // arclength step cap in (q, omega_k tau) [rad]
  double max_relative_step = 1.5;        // step cap relative to the amplitude |q+ - q_eq|: at most 2.5 times it
  double min_step_rad = 1e-7;            // below this: stop with StopReason::min_step
  double max_turn_deg = 90.0;            // branch-jump guard: largest tangent turn per step (more turns back)
  double max_arc_deviation = 0.5;        // branch-jump guard: the new tangent's angle to the old one mirrored about
                                         // the chord (0 on a circular arc), at most this times the turn
  double max_period_jump = 0.1;          // branch-jump guard: largest relative corrector change of tau per step
  BranchPointAction at_branch_point = BranchPointAction::continue_through;
  double rtol = 1e-12;                   // the shots' relative tolerance (DOP853); absolute ones scale with the amplitude
};

// The lowest energy limit of a generator: below it the orbits' velocities come within a few orders of magnitude of
// Newton's residual tolerance.
inline constexpr double kMinModeEnergyJ = 1e-8;

// Throws InputError on field unless energy_J is a finite number of joules of at least kMinModeEnergyJ.
void check_mode_energy(double energy_J, const std::string& field);

// A modes computation: equilibrium, which generators, and the budget of each.
struct ModesRequest {
  SetupRequest setup;
  std::vector<int> generators;           // 1-based mode numbers; empty = all
  double max_energy_J = 10.0;            // stop a generator above this orbit energy
  int max_points = 50;                   // points per generator
  int orbit_samples = 33;                // samples (t, q, q') per half period kept in each point (>= 3, odd)
  int threads = 0;                       // threads tracing generators at once (the caller's too); 0 = all cores
  ContinuationOptions continuation;
};

// The rest configuration with motors locked.
struct Equilibrium {
  Eigen::VectorXd q_rad;                 // q_eq
  Eigen::VectorXd theta_rad;             // theta_0
  double potential_J = 0.0;              // V(q_eq) = V_g(q_eq) + sum U_i(theta_0,i - q_eq,i), the V_eq of eq. (3)
};

// A linear normal mode: K v = omega^2 M0 v.
struct LinearMode {
  int index = 0;                         // 1-based, ascending frequency
  double omega_rad_s = 0.0;
  double frequency_hz = 0.0;
  Eigen::VectorXd shape;                 // M0-normalized, largest component positive
  int dominant_joint = 0;                // 0-based joint with the largest |shape| component
};

// One half period of a brake orbit, from rest at q+ (t = 0) to rest at q- (t = T/2), uniform in t.
struct OrbitSamples {
  Eigen::VectorXd t_s;                   // N samples
  Eigen::MatrixXd q_rad;                 // n x N
  Eigen::MatrixXd qd_rad_s;              // n x N
  Eigen::MatrixXd p_WTcp_m;              // 3 x N palm (TCP) path in the base frame; 0 x N without a TCP
};

// One periodic orbit of the eigenmanifold (a point of the generator).
struct GeneratorPoint {
  double energy_J = 0.0;                 // V(q+) - V(q_eq)
  Eigen::VectorXd q_plus_rad;            // rest point on sub-generator k.1
  Eigen::VectorXd q_minus_rad;           // rest point on sub-generator k.2
  double period_s = 0.0;
  double frequency_hz = 0.0;
  std::vector<std::complex<double>> floquet;  // all 2n multipliers of the monodromy over one period
  bool stable = false;                   // every |mu| <= 1 + 1e-6 apart from the trivial pair at +1
  bool branch_point = false;             // a multiplier pair crossed +1 between the previous point and this one
  bool switched_branch = false;          // on the bifurcating branch followed from the generator's first branch point
  Eigen::VectorXd max_deflection_rad;    // max |theta_0 - q(t)| per joint along the orbit
  bool within_limits = true;             // q(t) inside the joint limits along the orbit
  bool within_deflection_bounds = true;  // theta_0 - q(t) inside every elastic deflection bound along the orbit
  double residual_rad_s = 0.0;           // |q'(T/2)|, max norm
  double energy_drift = 0.0;             // max |E(t) - E(0)| / E(0) along the orbit
  OrbitSamples orbit;
  FourierReference fourier;              // exactly periodic reference of q(t) (t = 0 at q+)
  double fourier_fit_error_rad = 0.0;    // max |q_fourier(t) - q(t)| at samples not used by the fit
};

// closed_curve: q+ meets q- (the generator is a closed curve, both halves traced; beyond it the continuation would
// retrace its orbits with q+ and q- swapped).
enum class StopReason { energy_limit, joint_limit, deflection_bound, point_budget, min_step, branch_point, closed_curve, cancelled };

// "energy_limit", "joint_limit", "deflection_bound", "point_budget", "min_step", "branch_point", "closed_curve",
// "cancelled".
const char* stop_reason_name(StopReason reason);

// The generator of one mode: its points by increasing arclength from the equilibrium.
struct GeneratorResult {
  int index = 0;                         // 1-based mode number
  StopReason stop_reason = StopReason::point_budget;
  std::string stop_detail;               // what stopped it, in words (which joint, which energy)
  std::vector<GeneratorPoint> points;
};

struct ModesResult {
  Equilibrium equilibrium;
  std::vector<DeflectionBound> deflection_bounds;  // of each joint's element, on phi = theta - q (+-inf: unbounded)
  std::vector<LinearMode> linear_modes;
  std::vector<GeneratorResult> generators;  // in the order requested
  double seconds = 0.0;                  // wall time of compute_modes
  int points = 0;                        // generator points in total
  bool cancelled = false;
};

// Progress of a running computation (called from worker threads, one call at a time).
struct ModesProgress {
  int generator = 0;                     // 1-based mode number of the point just found
  int points_done = 0;                   // points of all generators so far
  int points_budget = 0;                 // max_points times the number of generators
  double energy_J = 0.0;                 // energy of the point just found
};

// Callbacks are optional and called one at a time (a mutex serializes them), from worker threads.
struct ModesCallbacks {
  std::function<void(const ModesProgress&)> on_progress;
  std::function<void(int generator, const GeneratorPoint& point)> on_point;
  const std::atomic<bool>* cancel = nullptr;  // set to true to stop: the result then holds what was found
};

// Computes equilibrium, linear modes and the requested generators of the robot with motors locked (physics.md 2).
// Throws InputError naming the request field at fault: "sigma_deg", "q_eq_deg" / "theta_deg" (equilibrium not a strict
// minimum, outside the joint limits or beyond a deflection bound), "generators", "max_energy", "max_points".
ModesResult compute_modes(const Robot& robot, const ModesRequest& request, const ModesCallbacks& callbacks = {});

}  // namespace nnm
