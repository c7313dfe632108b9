#include "solvers/odeint_integrators.hpp"

#include <fmt/format.h>

#include <boost/numeric/odeint/integrate/integrate_const.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <chrono>
#include <cmath>
#include <limits>

#include "model/common/errors.hpp"
#include "solvers/explicit_form.hpp"
#include "solvers/fixed_step_support.hpp"
#include "solvers/rosenbrock4_core.hpp"

namespace railflex::solvers {

namespace odeint = boost::numeric::odeint;

namespace {

using Clock = std::chrono::steady_clock;
using State = std::vector<double>;

// Thrown inside odeint's callbacks, turned into IntegrationError by Driver::fail.
struct RhsFailure {
  double t;
};

// What every odeint-based solve shares: the explicit form, statistics, outputs.
struct Driver {
  Driver(const char* who, model::DaeSystem& sys, const SolveRequest& req,
         const IntegratorOptions& opt)
      : name(who),
        system(sys),
        request(req),
        o(opt),
        form(sys),
        t0(sys.initial_time()),
        yf(sys.size()),
        ypf(sys.size()) {
    detail::check_request(req, t0, who);
  }
  const char* name;
  model::DaeSystem& system;
  const SolveRequest& request;
  const IntegratorOptions& o;
  ExplicitForm form;
  double t0;
  Clock::time_point wall0 = Clock::now();
  double cpu0 = detail::thread_cpu_now();
  std::vector<double> yf, ypf;
  std::size_t next_out = 0;
  long steps = 0;
  double t = 0.0;
  SolveResult result;

  void rhs(const State& x, State& dxdt, double tt) {
    if (!form.rhs(tt, x, dxdt)) throw RhsFailure{tt};
  }
  SolverStatistics statistics() const {
    SolverStatistics s;
    s.steps = steps;
    s.residual_evals = form.rhs_evals;
    s.fd_residual_evals = form.fd_rhs_evals;
    s.jacobian_evals = form.jac_evals;
    s.t = t;
    s.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
    s.cpu_s = detail::thread_cpu_now() - cpu0;
    s.residual_s = form.rhs_s;
    s.jacobian_s = form.jac_s;
    return s;
  }
  [[noreturn]] void fail(const std::string& flag, const std::string& why) const {
    const auto s = statistics();
    throw IntegrationError(
        fmt::format("{} failed at t = {:.9g} with {}: {}; {}", name, t, flag, why, s.to_string()),
        t, flag, s);
  }
  // Full state and observer call; false: the observer asked to stop.
  bool observe(double tt, std::span<const double> yd) {
    if (!request.observer) return true;
    if (!form.full_state(tt, yd, yf, ypf))
      throw ModelError(fmt::format("{}: model failed at output time {:.9g}", name, tt));
    return request.observer(tt, yf, ypf);
  }
  // DaeSystem::step_completed() at an accepted step (tt, y_d), the full state evaluated without
  // disturbing the nested solve's warm start.
  void completed(double tt, std::span<const double> yd) {
    if (!form.peek_full_state(tt, yd, yf, ypf))
      throw ModelError(fmt::format("{}: model failed at the accepted step t = {:.9g}", name, tt));
    system.step_completed(tt, yf, ypf);
  }
  // The same with the full state of the last rhs() (a method whose last evaluation was at the
  // accepted step: no evaluation).
  void completed_last_rhs(double tt) {
    form.last_full_state(yf, ypf);
    system.step_completed(tt, yf, ypf);
  }
  // Outputs at t0; false: stop.
  bool start(std::span<const double> y0) {
    while (next_out < request.output_times.size() && request.output_times[next_out] <= t0) {
      if (request.output_times[next_out] == t0 && !observe(t0, y0)) return false;
      ++next_out;
    }
    return true;
  }
  // Outputs in (ta, tb] through interp(t, y); false: stop.
  template <class Interp>
  bool outputs_until(double tb, std::span<double> scratch, Interp&& interp) {
    while (next_out < request.output_times.size() && request.output_times[next_out] <= tb) {
      const double to = request.output_times[next_out++];
      interp(to, scratch);
      if (!observe(to, scratch)) return false;
    }
    return true;
  }
  SolveResult finish(std::span<const double> yd) {
    result.t = t;
    result.y.assign(system.size(), 0.0);
    result.yp.assign(system.size(), 0.0);
    if (!form.full_state(t, yd, result.y, result.yp))
      throw ModelError(fmt::format("{}: model failed at the final time {:.9g}", name, t));
    result.stats = statistics();
    return result;
  }
  double atol_scalar() const {
    if (o.atol_vector.empty()) return o.atol;
    return *std::min_element(o.atol_vector.begin(), o.atol_vector.end());
  }
  double first_step() const {
    return o.initial_step > 0 ? o.initial_step : 1e-6 * std::max(1.0, request.t_end - t0);
  }
};

// Adaptive dense-output loop of dopri5 (explicit: with the step-size collapse check).
template <class Stepper, class Sys, class Vec>
SolveResult run_dense(Driver& d, Stepper& stepper, Sys&& sys, Vec x0) {
  const double tend = d.request.t_end;
  std::vector<double> ys(d.form.size());
  Vec xs = x0;
  auto to_span = [&](const Vec& v) {
    std::copy(v.begin(), v.end(), ys.begin());
    return std::span<const double>(ys);
  };
  d.t = d.t0;
  d.completed(d.t0, to_span(x0));
  if (!d.start(to_span(x0))) {
    d.result.reason = StopReason::ObserverRequest;
    return d.finish(to_span(x0));
  }
  stepper.initialize(x0, d.t0, d.first_step());
  const detail::DivergenceCheck div(d.o, to_span(x0));
  std::vector<double> scratch(d.form.size());
  constexpr long kWindow = 101;
  std::vector<double> window(static_cast<std::size_t>(kWindow), d.t0);
  try {
    while (stepper.current_time() < tend) {
      if (d.steps >= d.o.max_steps)
        d.fail("TOO_MUCH_WORK", fmt::format("more than max_steps = {} steps", d.o.max_steps));
      stepper.do_step(sys);
      ++d.steps;
      d.t = std::min(stepper.current_time(), tend);
      // Step-size collapse: at the mean step of the last kWindow steps the rest of the run
      // would take more than max_steps. An explicit method on a stiff problem is held to its
      // stability limit (h ~ 1/|lambda_max|): reported at once as unstable instead of
      // crawling until max_steps.
      window[static_cast<std::size_t>(d.steps % kWindow)] = d.t;
      if (d.steps > kWindow) {
        const double t_old = window[static_cast<std::size_t>((d.steps + 1) % kWindow)];
        const double h_mean = (d.t - t_old) / static_cast<double>(kWindow - 1);
        const double projected = static_cast<double>(d.steps) + (tend - d.t) / h_mean;
        if (h_mean > 0.0 && projected > static_cast<double>(d.o.max_steps))
          d.fail(kUnstableFlag,
                 fmt::format("step-size collapse: mean step {:.3g} s over the last {} steps, "
                             "{:.3g} steps projected for the run (max_steps = {}); the problem "
                             "is stiff for an explicit method",
                             h_mean, kWindow - 1, projected, d.o.max_steps));
      }
      if (!div.ok(to_span(stepper.current_state())))
        d.fail(kUnstableFlag, "the state diverged or became non-finite");
      d.completed(stepper.current_time(), to_span(stepper.current_state()));
      const bool go = d.outputs_until(d.t, scratch, [&](double to, std::span<double> out) {
        stepper.calc_state(to, xs);
        std::copy(xs.begin(), xs.end(), out.begin());
      });
      if (!go) {
        d.result.reason = StopReason::ObserverRequest;
        break;
      }
      if (d.request.observe_steps && d.t < tend &&
          !d.observe(d.t, to_span(stepper.current_state()))) {
        d.result.reason = StopReason::ObserverRequest;
        break;
      }
    }
    if (stepper.current_time() > tend) {
      stepper.calc_state(tend, xs);
    } else {
      xs = stepper.current_state();
    }
  } catch (const RhsFailure& f) {
    d.t = f.t;
    d.fail("RHS_FAILURE", "the model's right-hand side reported a failure");
  }
  return d.finish(to_span(xs));
}

}  // namespace

SolveResult Dopri5Integrator::solve(model::DaeSystem& system, const SolveRequest& request) {
  Driver d("dopri5", system, request, options_);
  State x0(d.form.size());
  d.form.initial_state(x0);
  auto sys = [&](const State& x, State& dxdt, double t) { d.rhs(x, dxdt, t); };
  auto make = [&]() {
    using Dopri = odeint::runge_kutta_dopri5<State>;
    if (options_.max_step > 0)
      return odeint::make_dense_output(d.atol_scalar(), options_.rtol, options_.max_step, Dopri());
    return odeint::make_dense_output(d.atol_scalar(), options_.rtol, Dopri());
  };
  auto stepper = make();
  return run_dense(d, stepper, sys, x0);
}

SolveResult Rosenbrock4Integrator::solve(model::DaeSystem& system, const SolveRequest& request) {
  Driver d("rosenbrock4", system, request, options_);
  const std::size_t nd = d.form.size();
  State x0(nd), xs(nd), fs(nd), f2(nd), floor(nd, d.atol_scalar()), cur(nd);
  d.form.initial_state(x0);
  std::vector<double> values;
  auto rhs = [&](const double* x, double* dxdt, double t) {
    std::copy(x, x + nd, xs.begin());
    if (!d.form.rhs(t, xs, fs)) throw RhsFailure{t};
    std::copy(fs.begin(), fs.end(), dxdt);
  };
  auto jac = [&](const double* x, double* J, double t, double* dfdt) {
    d.form.refresh_pattern(t);
    const auto& p = d.form.pattern();
    values.resize(static_cast<std::size_t>(p.nnz()));
    std::copy(x, x + nd, xs.begin());
    if (!d.form.rhs(t, xs, fs)) throw RhsFailure{t};
    if (!d.form.jacobian(t, xs, fs, values, floor)) throw RhsFailure{t};
    std::fill(J, J + nd * nd, 0.0);
    const auto cp = p.col_ptr();
    const auto ri = p.row_idx();
    for (model::Index c = 0; c < p.cols(); ++c)
      for (model::Index k = cp[c]; k < cp[c + 1]; ++k)
        J[static_cast<std::size_t>(ri[k]) * nd + static_cast<std::size_t>(c)] = values[k];
    // df/dt by a forward difference (0 for autonomous models, up to round-off).
    const double dt =
        std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t));
    if (!d.form.rhs(t + dt, xs, f2)) throw RhsFailure{t};
    for (std::size_t i = 0; i < nd; ++i) dfdt[i] = (f2[i] - fs[i]) / dt;
  };
  detail::Rosenbrock4Dense stepper(nd, d.atol_scalar(), options_.rtol, options_.max_step, rhs, jac);
  const double tend = request.t_end;
  d.t = d.t0;
  d.completed(d.t0, x0);
  if (!d.start(x0)) {
    d.result.reason = StopReason::ObserverRequest;
    return d.finish(x0);
  }
  stepper.initialize(x0.data(), d.t0, d.first_step());
  const detail::DivergenceCheck div(options_, x0);
  State scratch(nd);
  try {
    while (stepper.current_time() < tend) {
      if (d.steps >= options_.max_steps)
        d.fail("TOO_MUCH_WORK", fmt::format("more than max_steps = {} steps", options_.max_steps));
      stepper.do_step();
      ++d.steps;
      d.t = std::min(stepper.current_time(), tend);
      stepper.current_state(cur.data());
      if (!div.ok(cur)) d.fail(kUnstableFlag, "the state diverged or became non-finite");
      d.completed(stepper.current_time(), cur);
      const bool go = d.outputs_until(d.t, scratch, [&](double to, std::span<double> out) {
        stepper.calc_state(to, out.data());
      });
      if (!go || (request.observe_steps && d.t < tend && !d.observe(d.t, cur))) {
        d.result.reason = StopReason::ObserverRequest;
        break;
      }
    }
    if (stepper.current_time() > tend) stepper.calc_state(tend, cur.data());
  } catch (const RhsFailure& f) {
    d.t = f.t;
    d.fail("RHS_FAILURE", "the model's right-hand side reported a failure");
  }
  return d.finish(cur);
}

SolveResult Rk4Integrator::solve(model::DaeSystem& system, const SolveRequest& request) {
  Driver d("rk4", system, request, options_);
  const std::size_t nd = d.form.size();
  const double h = detail::fixed_step(options_);
  State x(nd), f(nd), xa(nd), fa(nd), scratch(nd), yp_s(nd);
  d.form.initial_state(x);
  d.t = d.t0;
  const detail::DivergenceCheck div(options_, x);
  auto sys = [&](const State& xx, State& dxdt, double t) { d.rhs(xx, dxdt, t); };
  odeint::runge_kutta4<State> rk;
  try {
    d.rhs(x, f, d.t);
    d.completed_last_rhs(d.t);
    if (!d.start(x)) {
      d.result.reason = StopReason::ObserverRequest;
      return d.finish(x);
    }
    const double tend = request.t_end;
    const auto nsteps = static_cast<long>(std::ceil((tend - d.t0) / h - 1e-9));
    for (long k = 0; k < nsteps; ++k) {
      if (d.steps >= options_.max_steps)
        d.fail("TOO_MUCH_WORK", fmt::format("more than max_steps = {} steps", options_.max_steps));
      const double ta = d.t, tb = k + 1 == nsteps ? tend : d.t0 + static_cast<double>(k + 1) * h;
      xa = x;
      fa = f;
      rk.do_step(sys, x, f, ta, tb - ta);  // f = f(ta, x) is the first stage
      ++d.steps;
      d.t = tb;
      if (!div.ok(x)) d.fail(kUnstableFlag, "the state diverged or became non-finite");
      d.rhs(x, f, tb);
      d.completed_last_rhs(tb);
      const bool go = d.outputs_until(tb, scratch, [&](double to, std::span<double> out) {
        detail::hermite(ta, xa, fa, tb, x, f, to, out, yp_s);
      });
      if (!go || (request.observe_steps && !d.observe(tb, x))) {
        d.result.reason = StopReason::ObserverRequest;
        break;
      }
    }
  } catch (const RhsFailure& fl) {
    d.t = fl.t;
    d.fail("RHS_FAILURE", "the model's right-hand side reported a failure");
  }
  return d.finish(x);
}

}  // namespace railflex::solvers
