#include "solvers/sundials_driver.hpp"

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

#include <fmt/format.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

namespace railflex::solvers::sundials {

Counters& Counters::operator+=(const Counters& c) {
  steps += c.steps;
  residuals += c.residuals;
  setups += c.setups;
  error_test_fails += c.error_test_fails;
  nonlinear_iters += c.nonlinear_iters;
  conv_fails += c.conv_fails;
  jacobians += c.jacobians;
  root_evals += c.root_evals;
  return *this;
}

Counters read_counters(void* mem, std::span<const CounterGetter> getters,
                       std::string (*flag_name)(int)) {
  Counters c;
  for (const auto& g : getters)
    if (const int flag = g.get(mem, &(c.*g.field)); flag < 0)
      throw std::runtime_error(fmt::format("{} failed: {}", g.name, flag_name(flag)));
  return c;
}

void error_handler(int code, const char* module, const char* function, char* msg, void* user) {
  if (code > 0) return;  // IDA_WARNING, CV_WARNING
  static_cast<CallbackState*>(user)->last_message =
      fmt::format("{}: {}: {}", module ? module : "", function ? function : "", msg ? msg : "");
}

double thread_cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

#if defined(__x86_64__)
namespace {
// Seconds per time-stamp-counter tick, measured once against steady_clock over 2 ms (the
// invariant TSC of x86-64 CPUs since about 2008 runs at a constant rate: relative error of
// the phase times ~1e-3, far below their run-to-run spread).
double seconds_per_tick() {
  static const double value = [] {
    using Clock = std::chrono::steady_clock;
    const auto w0 = Clock::now();
    const auto c0 = __rdtsc();
    auto w1 = w0;
    while (w1 - w0 < std::chrono::milliseconds(2)) w1 = Clock::now();
    const auto c1 = __rdtsc();
    return std::chrono::duration<double>(w1 - w0).count() / static_cast<double>(c1 - c0);
  }();
  return value;
}
}  // namespace

double tick_now() { return static_cast<double>(__rdtsc()) * seconds_per_tick(); }
#else
double tick_now() { return wall_now(); }
#endif

void check_request(const SolveRequest& request, const IntegratorOptions& o, std::size_t n,
                   double t0, const char* who) {
  if (!(request.t_end > t0))
    throw std::invalid_argument(
        fmt::format("{}: t_end = {} must exceed t0 = {}", who, request.t_end, t0));
  if (!o.atol_vector.empty() && o.atol_vector.size() != n)
    throw std::invalid_argument(
        fmt::format("{}: atol_vector has {} entries, the system has {} unknowns", who,
                    o.atol_vector.size(), n));
  for (std::size_t k = 1; k < request.output_times.size(); ++k)
    if (request.output_times[k] < request.output_times[k - 1])
      throw std::invalid_argument(fmt::format("{}: output_times must be increasing", who));
}

ErrorComponent dominant_error(std::span<const double> w, bool have_w, std::span<const double> e,
                              bool have_e, std::span<const double> ydot, double h,
                              const std::function<std::string(std::size_t)>& name) {
  ErrorComponent worst;
  double best = -1.0, best_w = -1.0;
  long i_e = -1, i_w = -1;
  for (std::size_t i = 0; i < w.size(); ++i) {
    double we = std::abs(w[i] * e[i]);
    if (std::isnan(we)) we = std::numeric_limits<double>::infinity();  // a blown-up unknown
    if (have_e && we > best) best = we, i_e = static_cast<long>(i);
    if (have_w && w[i] > best_w) best_w = w[i], i_w = static_cast<long>(i);
  }
  long i = best > 0.0 ? i_e : -1;
  worst.basis = "local_error";
  if (i < 0 && have_w) {
    // The estimate can be all zero (e.g. after a rejected step): use the weighted increment
    // of the last step instead, |ewt_i h y'_i|.
    double best_inc = -1.0;
    for (std::size_t k = 0; k < ydot.size() && k < w.size(); ++k) {
      double inc = std::abs(w[k] * h * ydot[k]);
      if (std::isnan(inc)) inc = std::numeric_limits<double>::infinity();
      if (inc > best_inc) best_inc = inc, i = static_cast<long>(k);
    }
    worst.basis = best_inc > 0.0 ? "step_increment" : "error_weight";
    if (!(best_inc > 0.0)) i = i_w;
  }
  if (i >= 0) {
    const auto k = static_cast<std::size_t>(i);
    worst.index = i;
    worst.name = name(k);
    worst.weight = w[k];
    worst.local_error = e[k];
  }
  return worst;
}

void scatter_dense(const model::SparsityPattern& p, std::span<const double> values, SUNMatrix J) {
  SUNMatZero(J);
  const auto cp = p.col_ptr();
  const auto ri = p.row_idx();
  for (model::Index c = 0; c < p.cols(); ++c) {
    realtype* col = SUNDenseMatrix_Column(J, c);
    for (model::Index k = cp[c]; k < cp[c + 1]; ++k) col[ri[k]] = values[k];
  }
}

void restore_sparse_pattern(const model::SparsityPattern& p, SUNMatrix J) {
  std::copy(p.col_ptr().begin(), p.col_ptr().end(), SM_INDEXPTRS_S(J));
  std::copy(p.row_idx().begin(), p.row_idx().end(), SM_INDEXVALS_S(J));
}

namespace {

using Clock = std::chrono::steady_clock;

// One solve: the loop of run() and the bookkeeping it needs, each piece a named step.
class SolveLoop {
 public:
  SolveLoop(SundialsStepper& stepper, CallbackState& callbacks, model::DaeSystem& system,
            const SolveRequest& request, const IntegratorOptions& options, double t0,
            const StartTime& start)
      : stepper_(stepper),
        cb_(callbacks),
        system_(system),
        request_(request),
        o_(options),
        t0_(t0),
        start_(start),
        t_(t0) {}

  SolveResult run() {
    const auto& times = request_.output_times;
    const double tout1 = times.empty() ? request_.t_end : std::max(times.front(), t0_);
    initial_condition(tout1 > t0_ ? tout1 : request_.t_end);
    if (!outputs_at_start()) return finish(StopReason::ObserverRequest);
    while (true) {
      const int flag = step();
      if (!outputs_in_step() ||
          (request_.observe_steps && !observe(t_, stepper_.observed(t_, "step time"))))
        return finish(StopReason::ObserverRequest);
      if (stepper_.is_root_return(flag) && !handle_roots()) return finish(StopReason::Event);
      if (stepper_.is_tstop_return(flag) || t_ >= request_.t_end)
        return finish(StopReason::ReachedEnd);
    }
  }

 private:
  // Consistent initial conditions (if the stepper computes them), then step_completed().
  void initial_condition(double t_next) {
    const int flag = stepper_.initial_condition(t_next);
    if (flag < 0) fail(flag, stepper_.ic_call());
    completed();
  }
  void completed() {
    const StateView s = stepper_.accepted(t_);
    system_.step_completed(t_, s.y, s.yp);
  }
  // One accepted step (or a failure); returns the integrator's flag.
  int step() {
    if (steps_done_ >= o_.max_steps) too_much_work();
    double tret = t_;
    const int flag = stepper_.step(request_.t_end, tret);
    if (flag < 0) fail(flag, stepper_.step_call());
    cb_.guard.rethrow_if_failed();  // should not happen: the integrator stops on -1
    ++steps_done_;
    t_ = tret;
    completed();
    if (request_.step_statistics) request_.step_statistics(statistics());
    return flag;
  }

  bool observe(double t, StateView s) const {
    return !request_.observer || request_.observer(t, s.y, s.yp);
  }
  // Requested outputs at t0 itself (earlier ones are skipped); false: the observer stops.
  bool outputs_at_start() {
    const auto& times = request_.output_times;
    for (; next_out_ < times.size() && times[next_out_] <= t0_; ++next_out_)
      if (times[next_out_] == t0_ && !observe(t0_, stepper_.observed(t0_, "output time")))
        return false;
    return true;
  }
  // Dense output at the requested times the last step passed; false: the observer stops.
  bool outputs_in_step() {
    const auto& times = request_.output_times;
    while (next_out_ < times.size() && times[next_out_] <= t_) {
      const double to = times[next_out_++];
      if (!observe(to, stepper_.dense(to))) return false;
    }
    return true;
  }

  // An event: the model handles it, then the solve goes on, stops (false) or restarts.
  bool handle_roots() {
    std::vector<int> info(system_.num_roots());
    stepper_.root_info(info);
    EventRecord ev;
    ev.t = t_;
    ev.direction = info;
    const auto y = stepper_.event_y(t_);
    ev.action = system_.handle_event(t_, y, stepper_.event_yp(), info);
    result_.events.push_back(ev);
    if (ev.action == model::EventAction::Stop) return false;
    if (ev.action == model::EventAction::Reinitialise) reinitialise();
    if (ev.action == model::EventAction::Restart) {
      base_ += stepper_.counters();
      stepper_.restart(t_, request_.t_end);
    }
    return true;
  }
  void reinitialise() {
    base_ += stepper_.counters();
    stepper_.reinitialise(t_, request_.t_end);
    // The initial-condition step takes its scale from the next output time: skip output times
    // that coincide with the event (within 1e-9 s relative), which IDACalcIC refuses.
    const auto& times = request_.output_times;
    std::size_t k = next_out_;
    while (k < times.size() && times[k] <= t_ + 1e-9 * (1.0 + std::abs(t_))) ++k;
    const double tn = k < times.size() ? times[k] : request_.t_end;
    initial_condition(tn > t_ ? tn : request_.t_end);
  }

  SolverStatistics statistics() const {
    Counters c = base_;
    c += stepper_.counters();
    SolverStatistics s;
    s.steps = c.steps;
    s.residual_evals = c.residuals;
    s.jacobian_evals = c.jacobians;
    s.linear_setups = c.setups;
    s.nonlinear_iters = c.nonlinear_iters;
    s.error_test_fails = c.error_test_fails;
    s.nonlinear_conv_fails = c.conv_fails;
    s.root_evals = c.root_evals;
    s.events = static_cast<long>(result_.events.size());
    stepper_.add_statistics(s);
    s.t = t_;
    s.wall_s = std::chrono::duration<double>(Clock::now() - start_.wall).count();
    s.cpu_s = thread_cpu_now() - start_.cpu;
    return s;
  }
  // A failed call: the model's exception if there was one, a failed root function, or the
  // integrator's flag.
  [[noreturn]] void fail(int flag, const char* call) const {
    cb_.guard.rethrow_if_failed();
    const auto s = statistics();
    if (cb_.root_failed)
      throw IntegrationError(
          fmt::format("{} failed at t = {:.9g} with ROOT_FUNCTION_FAILED: DaeSystem::roots() (or "
                      "the state it needs) failed at t = {:.9g}; {}",
                      call, t_, cb_.root_failed_t, s.to_string()),
          cb_.root_failed_t, "ROOT_FUNCTION_FAILED", s);
    const std::string name = stepper_.flag_name(flag);
    throw IntegrationError(
        fmt::format("{} failed at t = {:.9g} with {}{}{}; {}", call, t_, name,
                    cb_.last_message.empty() ? "" : ": ", cb_.last_message, s.to_string()),
        t_, name, s, stepper_.worst_component());
  }
  [[noreturn]] void too_much_work() const {
    const auto s = statistics();
    throw IntegrationError(
        fmt::format("{} failed at t = {:.9g} with {}: more than max_steps = {} steps; {}",
                    stepper_.step_call(), t_, stepper_.too_much_work(), o_.max_steps,
                    s.to_string()),
        t_, stepper_.too_much_work(), s, stepper_.worst_component());
  }

  SolveResult finish(StopReason reason) {
    result_.reason = reason;
    result_.t = t_;
    const StateView s = stepper_.observed(t_, "the final time");
    result_.y.assign(s.y.begin(), s.y.end());
    result_.yp.assign(s.yp.begin(), s.yp.end());
    result_.stats = statistics();
    return std::move(result_);
  }

  SundialsStepper& stepper_;
  CallbackState& cb_;
  model::DaeSystem& system_;
  const SolveRequest& request_;
  const IntegratorOptions& o_;
  const double t0_;
  const StartTime start_;
  double t_;
  std::size_t next_out_ = 0;
  long steps_done_ = 0;
  Counters base_;  // totals of the integrator's counters before the last re-initialisation
  SolveResult result_;
};

}  // namespace

SolveResult run(SundialsStepper& stepper, CallbackState& callbacks, model::DaeSystem& system,
                const SolveRequest& request, const IntegratorOptions& options, double t0,
                const StartTime& start) {
  return SolveLoop(stepper, callbacks, system, request, options, t0, start).run();
}

}  // namespace railflex::solvers::sundials
