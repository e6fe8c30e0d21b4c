#include "engine/sundials/cvode.hpp"

#include <cvodes/cvodes.h>
#include <exception>
#include <string_view>
#include <sunmatrix/sunmatrix_dense.h>

#include "engine/common/warnings.hpp"
#include "engine/sundials/dense_lu_solver.hpp"
#include "engine/sundials/dense_matrix.hpp"
#include "engine/sundials/nvector.hpp"

namespace nnm {

// C-side state: the user's functions, SUNDIALS objects, and the first exception a callback threw.
struct Cvode::Callbacks {
  Rhs rhs;
  Jacobian jacobian;
  std::exception_ptr error;
  std::function<bool()> interrupted;
  void* memory = nullptr;
  long evaluations = 0, evaluation_budget = 0;  // in the running internal step
  long steps_counted = -1;                      // CVODES' step count when evaluations was last reset
  std::string stalled;                          // CVODES' "t + h = t" warning: the next step would not advance t
  std::string* last_message = nullptr;
  std::unique_ptr<NVector> y, dky;
  Eigen::MatrixXd dfdy;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;

  // Runs a user function at time t; an exception becomes CVODES' unrecoverable failure (-1) and is rethrown after CVode
  // returns. So do the caller's interrupt, a step below rounding and an evaluation count beyond the call's budget.
  template <class F>
  int guarded(double t, F&& f) {
    if (interrupted && interrupted()) return fail(std::make_exception_ptr(IntegrationInterrupted()));
    if (!stalled.empty())
      return fail(std::make_exception_ptr(IntegrationError("the step size fell below rounding (" + stalled +
                                                     "): the dynamics explode or are not finite")));
    if (++evaluations > evaluation_budget && !step_completed_since_reset())
      return fail(std::make_exception_ptr(IntegrationError(
          "no progress: " + std::to_string(evaluation_budget) + " callback evaluations in one step near t = " +
          std::to_string(t) + " s (non-finite or exploding values in the dynamics?)")));
    try {
      f();
      return 0;
    } catch (...) {
      return fail(std::current_exception());
    }
  }
  // The budget is per internal step: a completed step since the count began starts it again.
  bool step_completed_since_reset() {
    long steps = 0;
    CVodeGetNumSteps(memory, &steps);
    if (steps == steps_counted) return false;
    steps_counted = steps;
    evaluations = 1;
    return true;
  }
  int fail(std::exception_ptr e) {
    if (!error) error = std::move(e);
    return -1;
  }

  static int rhs_fn(realtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* c = static_cast<Callbacks*>(self);
    return c->guarded(t, [&] { c->rhs(t, as_eigen(y), as_eigen(ydot)); });
  }
  static int jacobian_fn(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* self, N_Vector, N_Vector, N_Vector) {
    auto* c = static_cast<Callbacks*>(self);
    return c->guarded(t, [&] {
      c->jacobian(t, as_eigen(y), c->dfdy);
      const Eigen::Index n = c->dfdy.rows();
      Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(J), n, n) = c->dfdy;  // both column-major
    });
  }
  static void error_fn(int code, const char* module, const char* function, char* message, void* self) {
    auto* c = static_cast<Callbacks*>(self);
    const std::string text = std::string(module) + "." + function + ": " + message;
    // CVODES only warns that t + h = t and goes on stepping without advancing t, inside the one call: a failure here.
    const std::string_view warning(message);
    if (code == CV_WARNING && warning.find("t + h = t") != std::string_view::npos)
      c->stalled = warning.substr(0, warning.find(" on the next step"));
    else if (code == CV_WARNING)
      warn(text);
    else
      *c->last_message = text;
  }
};

Cvode::Cvode(SUNContext context, int size, Rhs rhs, const CvodeOptions& options, Jacobian jacobian)
    : size_(size),
      max_evaluations_per_step_(options.max_evaluations_per_step),
      callbacks_(std::make_unique<Callbacks>()),
      y_(Eigen::VectorXd::Zero(size)) {
  Callbacks& c = *callbacks_;
  c.rhs = std::move(rhs);
  c.jacobian = std::move(jacobian);
  c.last_message = &last_message_;
  c.y = std::make_unique<NVector>(context, size);
  c.dky = std::make_unique<NVector>(context, size);
  c.dfdy.resize(size, size);
  memory_ = CVodeCreate(CV_BDF, context);
  if (!memory_) throw IntegrationError("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(memory_, &Callbacks::error_fn, &c), "CVodeSetErrHandlerFn");
  check(CVodeInit(memory_, &Callbacks::rhs_fn, 0.0, c.y->get()), "CVodeInit");
  check(CVodeSetUserData(memory_, &c), "CVodeSetUserData");
  check(CVodeSStolerances(memory_, options.rtol, options.atol), "CVodeSStolerances");
  c.matrix = make_dense_matrix(context, size);
  c.linear_solver = make_dense_lu_solver(context, size);
  check(CVodeSetLinearSolver(memory_, c.linear_solver, c.matrix), "CVodeSetLinearSolver");
  if (c.jacobian) check(CVodeSetJacFn(memory_, &Callbacks::jacobian_fn), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(memory_, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) check(CVodeSetMaxStep(memory_, options.max_step), "CVodeSetMaxStep");
}

Cvode::~Cvode() {
  CVodeFree(&memory_);
  SUNLinSolFree(callbacks_->linear_solver);
  SUNMatDestroy(callbacks_->matrix);
}

void Cvode::check(int flag, const char* call) const {
  if (callbacks_->error) {
    std::exception_ptr error = callbacks_->error;
    callbacks_->error = nullptr;
    std::rethrow_exception(error);
  }
  if (flag < 0)
    throw IntegrationError(std::string(call) + " failed (" + CVodeGetReturnFlagName(flag) + ")" +
                     (last_message_.empty() ? "" : ": " + last_message_));
}

void Cvode::reset(double t0, ConstVectorRef y0) {
  t_ = t0;
  y_ = y0;
  callbacks_->y->values() = y0;
  last_message_.clear();
  check(CVodeReInit(memory_, t0, callbacks_->y->get()), "CVodeReInit");
}

void Cvode::set_stop_time(double t_stop) { check(CVodeSetStopTime(memory_, t_stop), "CVodeSetStopTime"); }

void Cvode::run(double t_out, int task) {
  Callbacks& c = *callbacks_;
  c.evaluations = 0;
  c.stalled.clear();
  c.memory = memory_;
  CVodeGetNumSteps(memory_, &c.steps_counted);
  c.evaluation_budget = max_evaluations_per_step_;
  realtype t_reached = t_;
  const int flag = CVode(memory_, t_out, c.y->get(), &t_reached, task);
  check(flag, "CVode");
  t_ = t_reached;
  y_ = c.y->values();
}

void Cvode::advance_to(double t_out) { run(t_out, CV_NORMAL); }

void Cvode::step_towards(double t_out) { run(t_out, CV_ONE_STEP); }

void Cvode::set_interrupt(std::function<bool()> interrupted) { callbacks_->interrupted = std::move(interrupted); }

void Cvode::interpolate(double t, int k, VectorRef out) const {
  check(CVodeGetDky(memory_, t, k, callbacks_->dky->get()), "CVodeGetDky");
  out = callbacks_->dky->values();
}

long Cvode::steps() const {
  long steps = 0;
  check(CVodeGetNumSteps(memory_, &steps), "CVodeGetNumSteps");
  return steps;
}

}  // namespace nnm
