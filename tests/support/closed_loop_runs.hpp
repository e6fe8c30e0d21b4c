#pragma once
// The David-like arm's Energy Pumping loop (candidate 2, from its lowest mode at 2 J, the study's friction; optionally
// with bench_sim's plate 1 cm above the palm's low point) integrated by this project's BDF (engine/ode) and by CVODE's
// (engine/sundials), without frames or roots: the two integrators on the same right-hand side, for tests and
// benchmarks; and the loop itself. Header-only.
#include <Eigen/Core>

#include "engine/ode/bdf_integrator.hpp"
#include "engine/sim/closed_loop.hpp"
#include "engine/sim/scenario_setup.hpp"
#include "engine/sim/simulate.hpp"
#include "engine/sundials/context.hpp"
#include "engine/sundials/cvode.hpp"
#include "support/bench_plate.hpp"
#include "support/david_arm.hpp"

namespace nnm::test {

struct LoopRun {
  Eigen::VectorXd x_end;
  long steps = 0, rhs = 0;
};

class EnergyPumpingLoopRuns {
 public:
  explicit EnergyPumpingLoopRuns(bool with_plate = false)
      : request_(make_request()),
        modes_(compute_needed_modes(david_arm(), request_, modes_needed(david_arm(), request_))) {
    if (with_plate) request_.impacts = plate_under_palm(david_arm(), request_, modes_);
  }

  // use(loop, x0) on a fresh loop at its initial state.
  template <class Use>
  void with_loop(Use use) const {
    PreparedScenario s = prepare_scenario(david_arm(), request_, modes_);
    ClosedLoop loop(*s.arm, s.plant, s.phases,
                    Eigen::VectorXd(0.5 * (s.reference_mode->q_plus_rad - s.reference_mode->q_minus_rad)),
                    s.energy_target_J);
    use(loop, s.x0);
  }

  LoopRun bdf(double duration_s, double rtol, double atol) const {
    return run([&](ClosedLoop& loop, const Eigen::VectorXd& x0, LoopRun& r) {
      BdfOptions o;
      o.rtol = rtol;
      o.atol = atol;
      o.max_step = kMaxStep_s;
      BdfIntegrator integrator(
          static_cast<int>(x0.size()),
          [&](double t, BdfIntegrator::ConstVectorRef x, BdfIntegrator::VectorRef xd) { loop.rhs(t, x, xd); },
          [&](double t, BdfIntegrator::ConstVectorRef x, Eigen::Ref<Eigen::MatrixXd> J) { loop.jacobian(t, x, J); },
          o);
      integrator.reset(0.0, x0);
      integrator.set_stop_time(duration_s);
      while (integrator.time() < duration_s) integrator.step();
      r.x_end = integrator.state();
      r.steps = integrator.steps();
    });
  }

  LoopRun cvode(double duration_s, double rtol, double atol) const {
    return run([&](ClosedLoop& loop, const Eigen::VectorXd& x0, LoopRun& r) {
      SundialsContext context;
      CvodeOptions o;
      o.rtol = rtol;
      o.atol = atol;
      o.max_step = kMaxStep_s;
      o.max_steps = 100000000;
      Cvode integrator(
          context.get(), static_cast<int>(x0.size()),
          [&](double t, Cvode::ConstVectorRef x, Cvode::VectorRef xd) { loop.rhs(t, x, xd); }, o,
          [&](double t, Cvode::ConstVectorRef x, Eigen::Ref<Eigen::MatrixXd> J) { loop.jacobian(t, x, J); });
      integrator.reset(0.0, x0);
      integrator.set_stop_time(duration_s);
      integrator.advance_to(duration_s);
      r.x_end = integrator.state();
      r.steps = integrator.steps();
    });
  }

 private:
  static constexpr double kMaxStep_s = 0.01;  // the simulation's default bound

  static SimulationRequest make_request() {
    const Preset& preset = david_arm().preset("candidate 2");
    SimulationRequest r;
    r.setup.sigma_rad = preset.sigma_rad;
    r.setup.q_eq_rad = preset.q_eq_rad;
    r.controller.target = ModeTarget{1, 2.0};
    r.initial.kind = InitialState::Kind::on_generator;
    r.initial.mode = *r.controller.target;
    r.controller.params = EnergyPumpingParams{};
    return r;
  }

  template <class Integrate>
  LoopRun run(Integrate integrate) const {
    LoopRun r;
    with_loop([&](ClosedLoop& loop, const Eigen::VectorXd& x0) {
      integrate(loop, x0, r);
      r.rhs = loop.rhs_evaluations();
    });
    return r;
  }

  SimulationRequest request_;
  ModesResult modes_;
};

}  // namespace nnm::test
