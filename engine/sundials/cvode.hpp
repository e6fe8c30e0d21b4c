#pragma once
// A CVODES integrator over Eigen: y' = f(t, y), optional dense Jacobian, forward sensitivities with a user sensitivity
// right-hand side, and root finding. One instance per thread; reset() reuses its memory for the next initial value.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <sundials/sundials_context.h>

#include "engine/common/errors.hpp"

namespace nnm {

enum class CvodeMethod { adams, bdf };

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::bdf;  // adams: non-stiff, smooth, tight tolerances; bdf: stiff
  double rtol = 1e-8;
  double atol = 1e-10;                    // absolute tolerance of every component, unless atol_vector is given
  Eigen::VectorXd atol_vector;            // per component (size n) or empty
  long max_steps = 100000;                // per advance_to call
  // Callback evaluations (right-hand side, Jacobian, roots, sensitivities) one internal step may use before the call
  // fails as making no progress: a step needs tens, root finding on non-finite values would loop for ever.
  long max_evaluations_per_step = 10000;
  double max_step = 0.0;                  // 0: no limit
  double initial_step = 0.0;              // 0: CVODES' estimate
  long jacobian_reuse_steps = 0;          // most steps between Jacobian evaluations (msbj); 0: CVODES' 51
};

// Forward sensitivities S = dy/dp (n x count) with S' = J S + df/dp, given as a whole by the user.
struct CvodeSensitivityOptions {
  bool error_control = true;              // include S in the local error test
  double rtol = 1e-8;
  Eigen::VectorXd atol;                   // one per sensitivity (size count)
};

class Cvode {
 public:
  using VectorRef = Eigen::Ref<Eigen::VectorXd>;
  using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;
  using Rhs = std::function<void(double t, ConstVectorRef y, VectorRef ydot)>;
  using Jacobian = std::function<void(double t, ConstVectorRef y, Eigen::Ref<Eigen::MatrixXd> dfdy)>;
  using SensitivityRhs = std::function<void(double t, ConstVectorRef y, ConstVectorRef ydot,
                                            const Eigen::Ref<const Eigen::MatrixXd>& S, Eigen::Ref<Eigen::MatrixXd> Sdot)>;
  using RootFunctions = std::function<void(double t, ConstVectorRef y, VectorRef g)>;

  // Without a Jacobian CVODES approximates it by differences for its Newton iteration (never for sensitivities).
  Cvode(SUNContext context, int size, Rhs rhs, const CvodeOptions& options, Jacobian jacobian = {});
  ~Cvode();
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;

  // Restarts at (t0, y0) with sensitivities off; reset_sensitivities() then turns them on for this run.
  void reset(double t0, ConstVectorRef y0);
  // New tolerances for the next reset (e.g. absolute ones scaled to an amplitude).
  void set_tolerances(double rtol, ConstVectorRef atol);
  // Sets up count = S0.cols() sensitivities and turns them on, starting at S0 (n x count) at the last reset time.
  void enable_sensitivities(SensitivityRhs rhs, const Eigen::Ref<const Eigen::MatrixXd>& S0,
                            const CvodeSensitivityOptions& options);
  // Turns the sensitivities set up by enable_sensitivities on again, starting at S0 at the last reset time.
  void reset_sensitivities(const Eigen::Ref<const Eigen::MatrixXd>& S0, const CvodeSensitivityOptions& options);
  // count root functions g(t, y); direction per function: +1 rising only, -1 falling only, 0 both (empty: all 0).
  void set_roots(int count, RootFunctions g, const std::vector<int>& directions = {});

  // Forbids stepping past t_stop (CVODES tstop) until the next reset or call; without it CVODES may step beyond an
  // output time and interpolate back.
  void set_stop_time(double t_stop);
  // Polled at every callback: once it answers true the running call ends with IntegrationInterrupted (CVODES sees an
  // unrecoverable callback failure), and so does every later call until it answers false. Empty: never.
  void set_interrupt(std::function<bool()> interrupted);
  enum class Stop { reached, root };
  // Integrates to t_out (interpolated when a step passed it), or to the first root before it.
  Stop advance_to(double t_out);
  // One internal step towards t_out (CV_ONE_STEP; it may pass t_out unless a stop time forbids), or to the first root
  // in it; interpolate() then covers the step. For dense output at many times without a CVode call per time.
  Stop step_towards(double t_out);

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return y_; }
  // S at time() (sensitivities must be on).
  void sensitivities(Eigen::Ref<Eigen::MatrixXd> S) const;
  // d^k y / dt^k at t within the last step (dense output).
  void interpolate(double t, int k, VectorRef out) const;
  // Per root function: +1 / -1 when it crossed rising / falling at the last Stop::root, else 0.
  std::vector<int> roots_found() const;
  // Steps taken since the last reset.
  long steps() const;
  // The order of the last internal step: its dense output is a polynomial of that degree.
  int last_order() const;
  int size() const { return size_; }

 private:
  struct Callbacks;
  void check(int flag, const char* call) const;
  // One CVode call (CV_NORMAL or CV_ONE_STEP), each of its internal steps within the evaluation budget.
  Stop run(double t_out, int task);

  int size_;
  long max_evaluations_per_step_;
  void* memory_ = nullptr;
  SUNContext context_;
  std::unique_ptr<Callbacks> callbacks_;
  double t_ = 0.0;
  bool sensitivities_on_ = false;
  Eigen::VectorXd y_;
  std::string last_message_;
};

}  // namespace nnm
