#pragma once
// The solve loop that IDA (solvers/ida_integrator.cpp) and CVODE (solvers/cvode_integrator.cpp)
// share: one step at a time (ONE_STEP mode), then
//   - DaeSystem::step_completed() with the accepted state (also after the initial-condition
//     computation and after each re-initialisation),
//   - dense output at the requested times the step passed, the observer, observe_steps,
//   - events: root information, DaeSystem::handle_event(), EventRecord, stop or
//     re-initialisation (the integrator's counters restart there: totals are kept here),
//   - max_steps, statistics, and failure diagnostics (IntegrationError with t, the flag's name,
//     the statistics and the dominant error component).
// What differs between the two integrators is behind SundialsStepper.
//
// Only solvers/*.cpp include this header (raw SUNDIALS handles).

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <chrono>
#include <functional>
#include <span>
#include <string>

#include "solvers/callback_guard.hpp"
#include "solvers/integrator.hpp"
#include "solvers/sundials_handles.hpp"

namespace railflex::solvers::sundials {

// Counters of one integrator memory; IDA and CVODE restart them at a re-initialisation.
struct Counters {
  long steps = 0, residuals = 0, setups = 0, error_test_fails = 0, nonlinear_iters = 0,
       conv_fails = 0, jacobians = 0, root_evals = 0;
  Counters& operator+=(const Counters& c);
};

// A counter getter of an integrator (IDAGetNumSteps, CVodeGetNumSteps, ...) and the field of
// Counters it fills.
struct CounterGetter {
  long Counters::*field;
  int (*get)(void* mem, long* value);
  const char* name;
};
// Reads every counter; a getter's failure throws std::runtime_error naming the getter and the
// flag (flag_name).
Counters read_counters(void* mem, std::span<const CounterGetter> getters,
                       std::string (*flag_name)(int));

// What the C callbacks report besides their return value: the first exception (guard), the last
// message of SUNDIALS' error handler, and a failed root function (DaeSystem::roots() false).
struct CallbackState {
  CallbackGuard guard;
  std::string last_message;
  bool root_failed = false;
  double root_failed_t = 0.0;
  // Root callback body: roots() false is fatal (dae_system.hpp): returns -1 and records it.
  template <class Body>
  int run_roots(double t, Body&& body) noexcept {
    const int rc = guard.run(std::forward<Body>(body));
    if (rc == CallbackGuard::kRecoverable && !root_failed) root_failed = true, root_failed_t = t;
    return rc == CallbackGuard::kOk ? 0 : CallbackGuard::kFatal;
  }
};
// SUNDIALS error handler (IDASetErrHandlerFn, CVodeSetErrHandlerFn); user = CallbackState*.
// Warnings (code > 0) are ignored.
void error_handler(int code, const char* module, const char* function, char* msg, void* user);

// Full state (length n of the DaeSystem) handed to the model and the observer.
struct StateView {
  std::span<const double> y, yp;
};

// The integrator-specific half of a solve.
class SundialsStepper {
 public:
  virtual ~SundialsStepper() = default;
  virtual const char* step_call() const = 0;      // "IDASolve", "CVode"
  virtual const char* too_much_work() const = 0;  // flag name of max_steps exceeded
  virtual std::string flag_name(int flag) const = 0;
  // Consistent initial conditions at the current time towards t_next (IDACalcIC); returns the
  // flag (< 0: failure of the call named by ic_call()). Default: nothing to compute.
  virtual int initial_condition(double /*t_next*/) { return 0; }
  virtual const char* ic_call() const { return ""; }

  // One step towards t_end; t <- the time reached; returns the integrator's flag.
  virtual int step(double t_end, double& t) = 0;
  virtual bool is_root_return(int flag) const = 0;
  virtual bool is_tstop_return(int flag) const = 0;

  // State at the accepted step for step_completed() (must not disturb the integration).
  virtual StateView accepted(double t) = 0;
  // State at the accepted step for the observer and the result.
  virtual StateView observed(double t, const char* what) = 0;
  // Dense output inside the last step.
  virtual StateView dense(double t) = 0;
  // Modifiable state at an event (handed to DaeSystem::handle_event()).
  virtual std::span<double> event_y(double t) = 0;
  virtual std::span<double> event_yp() = 0;
  virtual void root_info(std::span<int> info) = 0;
  // Restart from the (event-modified) state at t; the counters restart.
  virtual void reinitialise(double t, double t_end) = 0;
  // After a Restart event (a consistent state, no initial-condition computation).
  virtual void restart(double t, double t_end) { reinitialise(t, t_end); }

  virtual Counters counters() const = 0;
  // The integrator-specific statistics: last step and order, FD residuals, KLU figures,
  // phase timers.
  virtual void add_statistics(SolverStatistics& s) const = 0;
  virtual ErrorComponent worst_component() const = 0;
};

// CPU seconds of this thread, and wall seconds since the epoch.
double thread_cpu_now();
double wall_now();
// Wall seconds from the CPU's time-stamp counter (x86-64; elsewhere wall_now()): the default
// phase clock. A few ns per reading where clock_gettime may be a system call (~1.5 us on
// virtual machines whose clock source has no vDSO path, e.g. kvm-clock without a stable TSC
// page), and the phases are read ~10 times per IDA step.
double tick_now();

// When a solve started (SolverStatistics::wall_s, cpu_s include the set-up).
struct StartTime {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = thread_cpu_now();
};

// Runs the shared solve loop from the stepper's initial state at t0.
SolveResult run(SundialsStepper& stepper, CallbackState& callbacks, model::DaeSystem& system,
                const SolveRequest& request, const IntegratorOptions& options, double t0,
                const StartTime& start);

// Input checks shared by IDA and CVODE (who: the integrator's class name, for messages).
void check_request(const SolveRequest& request, const IntegratorOptions& options, std::size_t n,
                   double t0, const char* who);

// The dominant component of the weighted local error (ErrorComponent in integrator.hpp) from
// the error weights ewt, the estimated local errors ele and, as a fall-back, the weighted
// increment of the last step h ydot (ydot may be empty). name(i) names unknown i.
ErrorComponent dominant_error(std::span<const double> ewt, bool have_w, std::span<const double> ele,
                              bool have_e, std::span<const double> ydot, double h,
                              const std::function<std::string(std::size_t)>& name);

// Copy of CSC values on pattern p into a dense SUNMatrix (zeroed first).
void scatter_dense(const model::SparsityPattern& p, std::span<const double> values, SUNMatrix J);
// Restores the index arrays of a sparse SUNMatrix (SUNMatZero_Sparse clears them).
void restore_sparse_pattern(const model::SparsityPattern& p, SUNMatrix J);

}  // namespace railflex::solvers::sundials
