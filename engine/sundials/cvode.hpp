#pragma once
// CVODE's BDF over Eigen: y' = f(t, y) with an optional dense Jacobian and dense output. The independent integrator the
// tests and benchmarks compare engine/ode's with (the simulation's own). One instance per thread; reset() reuses its
// memory for the next initial value.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include <sundials/sundials_context.h>

#include "engine/common/errors.hpp"

namespace nnm {

struct CvodeOptions {
  double rtol = 1e-8;
  double atol = 1e-10;                    // absolute tolerance of every component
  long max_steps = 100000;                // per advance_to call
  // Callback evaluations (right-hand side, Jacobian) one internal step may use before the call fails as making no
  // progress: a step needs tens, non-finite values could loop for ever.
  long max_evaluations_per_step = 10000;
  double max_step = 0.0;                  // 0: no limit
};

class Cvode {
 public:
  using VectorRef = Eigen::Ref<Eigen::VectorXd>;
  using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;
  using Rhs = std::function<void(double t, ConstVectorRef y, VectorRef ydot)>;
  using Jacobian = std::function<void(double t, ConstVectorRef y, Eigen::Ref<Eigen::MatrixXd> dfdy)>;

  // Without a Jacobian CVODE approximates it by differences for its Newton iteration.
  Cvode(SUNContext context, int size, Rhs rhs, const CvodeOptions& options, Jacobian jacobian = {});
  ~Cvode();
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;

  // Restarts at (t0, y0).
  void reset(double t0, ConstVectorRef y0);

  // Forbids stepping past t_stop (CVODES tstop) until the next reset or call; without it CVODES may step beyond an
  // output time and interpolate back.
  void set_stop_time(double t_stop);
  // Polled at every callback: once it answers true the running call ends with IntegrationInterrupted (CVODES sees an
  // unrecoverable callback failure), and so does every later call until it answers false. Empty: never.
  void set_interrupt(std::function<bool()> interrupted);
  // Integrates to t_out (interpolated when a step passed it).
  void advance_to(double t_out);
  // One internal step towards t_out (CV_ONE_STEP; it may pass t_out unless a stop time forbids); interpolate() then
  // covers the step. For dense output at many times without a CVode call per time.
  void step_towards(double t_out);

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return y_; }
  // d^k y / dt^k at t within the last step (dense output).
  void interpolate(double t, int k, VectorRef out) const;
  // Steps taken since the last reset.
  long steps() const;
  int size() const { return size_; }

 private:
  struct Callbacks;
  void check(int flag, const char* call) const;
  // One CVode call (CV_NORMAL or CV_ONE_STEP), each of its internal steps within the evaluation budget.
  void run(double t_out, int task);

  int size_;
  long max_evaluations_per_step_;
  void* memory_ = nullptr;
  std::unique_ptr<Callbacks> callbacks_;
  double t_ = 0.0;
  Eigen::VectorXd y_;
  std::string last_message_;
};

}  // namespace nnm
