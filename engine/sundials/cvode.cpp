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
  SensitivityRhs sensitivity_rhs;
  RootFunctions roots;
  std::exception_ptr error;
  std::function<bool()> interrupted;
  void* memory = nullptr;
  long evaluations = 0, evaluation_budget = 0;  // in the running internal step
  long steps_counted = -1;                      // CVODES' step count when evaluations was last reset
  std::string stalled;                          // CVODES' "t + h = t" warning: the next step would not advance t
  std::string* last_message = nullptr;
  std::unique_ptr<NVector> y, atol, dky;
  std::unique_ptr<NVectorArray> sensitivities;
  Eigen::MatrixXd S, Sdot, dfdy;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  int root_count = 0;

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
  static int sensitivity_fn(int count, realtype t, N_Vector y, N_Vector ydot, N_Vector* yS, N_Vector* ySdot, void* self,
                            N_Vector, N_Vector) {
    auto* c = static_cast<Callbacks*>(self);
    return c->guarded(t, [&] {
      for (int j = 0; j < count; ++j) c->S.col(j) = as_eigen(yS[j]);
      c->sensitivity_rhs(t, as_eigen(y), as_eigen(ydot), c->S, c->Sdot);
      for (int j = 0; j < count; ++j) as_eigen(ySdot[j]) = c->Sdot.col(j);
    });
  }
  static int root_fn(realtype t, N_Vector y, realtype* g, void* self) {
    auto* c = static_cast<Callbacks*>(self);
    return c->guarded(t, [&] {
      Eigen::Map<Eigen::VectorXd> g_map(g, c->root_count);
      c->roots(t, as_eigen(y), g_map);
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
      context_(context),
      callbacks_(std::make_unique<Callbacks>()),
      y_(Eigen::VectorXd::Zero(size)) {
  Callbacks& c = *callbacks_;
  c.rhs = std::move(rhs);
  c.jacobian = std::move(jacobian);
  c.last_message = &last_message_;
  c.y = std::make_unique<NVector>(context, size);
  c.atol = std::make_unique<NVector>(context, size);
  c.dky = std::make_unique<NVector>(context, size);
  c.dfdy.resize(size, size);
  memory_ = CVodeCreate(options.method == CvodeMethod::adams ? CV_ADAMS : CV_BDF, context);
  if (!memory_) throw IntegrationError("CVodeCreate failed");
  check(CVodeSetErrHandlerFn(memory_, &Callbacks::error_fn, &c), "CVodeSetErrHandlerFn");
  check(CVodeInit(memory_, &Callbacks::rhs_fn, 0.0, c.y->get()), "CVodeInit");
  check(CVodeSetUserData(memory_, &c), "CVodeSetUserData");
  if (options.atol_vector.size() > 0) {
    set_tolerances(options.rtol, options.atol_vector);
  } else {
    set_tolerances(options.rtol, Eigen::VectorXd::Constant(size, options.atol));
  }
  c.matrix = make_dense_matrix(context, size);
  c.linear_solver = make_dense_lu_solver(context, size);
  check(CVodeSetLinearSolver(memory_, c.linear_solver, c.matrix), "CVodeSetLinearSolver");
  if (c.jacobian) check(CVodeSetJacFn(memory_, &Callbacks::jacobian_fn), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(memory_, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) check(CVodeSetMaxStep(memory_, options.max_step), "CVodeSetMaxStep");
  if (options.initial_step > 0.0) check(CVodeSetInitStep(memory_, options.initial_step), "CVodeSetInitStep");
  if (options.jacobian_reuse_steps > 0)
    check(CVodeSetJacEvalFrequency(memory_, options.jacobian_reuse_steps), "CVodeSetJacEvalFrequency");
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
  if (sensitivities_on_) check(CVodeSensToggleOff(memory_), "CVodeSensToggleOff");
  sensitivities_on_ = false;
}

void Cvode::set_tolerances(double rtol, ConstVectorRef atol) {
  callbacks_->atol->values() = atol;
  check(CVodeSVtolerances(memory_, rtol, callbacks_->atol->get()), "CVodeSVtolerances");
}

void Cvode::enable_sensitivities(SensitivityRhs rhs, const Eigen::Ref<const Eigen::MatrixXd>& S0,
                                 const CvodeSensitivityOptions& options) {
  Callbacks& c = *callbacks_;
  if (c.sensitivities) throw IntegrationError("Cvode::enable_sensitivities called twice");
  const int count = static_cast<int>(S0.cols());
  c.sensitivity_rhs = std::move(rhs);
  c.sensitivities = std::make_unique<NVectorArray>(context_, count, size_);
  c.sensitivities->assign(S0);
  c.S.resize(size_, count);
  c.Sdot.resize(size_, count);
  check(CVodeSensInit(memory_, count, CV_STAGGERED, &Callbacks::sensitivity_fn, c.sensitivities->get()),
        "CVodeSensInit");
  reset_sensitivities(S0, options);
}

void Cvode::reset_sensitivities(const Eigen::Ref<const Eigen::MatrixXd>& S0, const CvodeSensitivityOptions& options) {
  Callbacks& c = *callbacks_;
  c.sensitivities->assign(S0);
  Eigen::VectorXd atol = options.atol;
  check(CVodeSensSStolerances(memory_, options.rtol, atol.data()), "CVodeSensSStolerances");
  check(CVodeSetSensErrCon(memory_, options.error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
  check(CVodeSensReInit(memory_, CV_STAGGERED, c.sensitivities->get()), "CVodeSensReInit");
  sensitivities_on_ = true;
}

void Cvode::set_roots(int count, RootFunctions g, const std::vector<int>& directions) {
  callbacks_->roots = std::move(g);
  callbacks_->root_count = count;
  check(CVodeRootInit(memory_, count, count > 0 ? &Callbacks::root_fn : nullptr), "CVodeRootInit");
  if (!directions.empty()) {
    std::vector<int> copy = directions;
    check(CVodeSetRootDirection(memory_, copy.data()), "CVodeSetRootDirection");
  }
}

void Cvode::set_stop_time(double t_stop) { check(CVodeSetStopTime(memory_, t_stop), "CVodeSetStopTime"); }

Cvode::Stop Cvode::run(double t_out, int task) {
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
  return flag == CV_ROOT_RETURN ? Stop::root : Stop::reached;
}

Cvode::Stop Cvode::advance_to(double t_out) { return run(t_out, CV_NORMAL); }

Cvode::Stop Cvode::step_towards(double t_out) { return run(t_out, CV_ONE_STEP); }

void Cvode::set_interrupt(std::function<bool()> interrupted) { callbacks_->interrupted = std::move(interrupted); }

void Cvode::sensitivities(Eigen::Ref<Eigen::MatrixXd> S) const {
  if (!sensitivities_on_) throw IntegrationError("Cvode::sensitivities: sensitivities are off");
  realtype t = t_;
  check(CVodeGetSens(memory_, &t, callbacks_->sensitivities->get()), "CVodeGetSens");
  callbacks_->sensitivities->copy_to(S);
}

void Cvode::interpolate(double t, int k, VectorRef out) const {
  check(CVodeGetDky(memory_, t, k, callbacks_->dky->get()), "CVodeGetDky");
  out = callbacks_->dky->values();
}

std::vector<int> Cvode::roots_found() const {
  std::vector<int> found(static_cast<std::size_t>(callbacks_->root_count), 0);
  if (!found.empty()) check(CVodeGetRootInfo(memory_, found.data()), "CVodeGetRootInfo");
  return found;
}

long Cvode::steps() const {
  long steps = 0;
  check(CVodeGetNumSteps(memory_, &steps), "CVodeGetNumSteps");
  return steps;
}

int Cvode::last_order() const {
  int order = 0;
  check(CVodeGetLastOrder(memory_, &order), "CVodeGetLastOrder");
  return order;
}

}  // namespace nnm
