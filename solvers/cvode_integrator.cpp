#include "solvers/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>

#include "model/common/errors.hpp"
#include "solvers/explicit_form.hpp"
#include "solvers/fixed_step_support.hpp"
#include "solvers/sundials_handles.hpp"

namespace railflex::solvers {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::span<const double> cview(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
}

struct CallbackData {
  ExplicitForm* form = nullptr;
  void* mem = nullptr;
  bool dense = false;
  std::vector<double> values, floor, yfull, ypfull;
  SUNLinearSolver ls = nullptr;
  long symbolic = 0;
  std::exception_ptr error;
  std::string last_message;
};

int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    return d->form->rhs(t, cview(y), sun::view(ydot)) ? 0 : 1;
  } catch (...) {
    if (!d->error) d->error = std::current_exception();
    return -1;
  }
}

void install_pattern(CallbackData& d, SUNMatrix J, bool reinit) {
  const auto& p = d.form->pattern();
  d.values.assign(static_cast<std::size_t>(p.nnz()), 0.0);
  if (d.dense) return;
  if (reinit && SUNLinSol_KLUReInit(d.ls, J, p.nnz(), SUNKLU_REINIT_FULL) != SUNLS_SUCCESS)
    throw std::runtime_error("SUNLinSol_KLUReInit failed");
  std::copy(p.col_ptr().begin(), p.col_ptr().end(), SM_INDEXPTRS_S(J));
  std::copy(p.row_idx().begin(), p.row_idx().end(), SM_INDEXVALS_S(J));
  std::fill_n(SM_DATA_S(J), p.nnz(), 0.0);
  ++d.symbolic;
}

int jac_cb(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1, N_Vector,
           N_Vector) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    if (d->form->refresh_pattern(t)) install_pattern(*d, J, true);
    const auto& p = d->form->pattern();
    if (!d->dense) {  // SUNMatZero_Sparse cleared the index arrays: restore them
      std::copy(p.col_ptr().begin(), p.col_ptr().end(), SM_INDEXPTRS_S(J));
      std::copy(p.row_idx().begin(), p.row_idx().end(), SM_INDEXVALS_S(J));
    }
    std::span<double> values =
        d->dense ? std::span<double>(d->values)
                 : std::span<double>(SM_DATA_S(J), static_cast<std::size_t>(p.nnz()));
    // FD increment floor 1/ewt_j = rtol |y_j| + atol_j.
    CVodeGetErrWeights(d->mem, tmp1);
    const double* w = N_VGetArrayPointer(tmp1);
    for (std::size_t j = 0; j < d->floor.size(); ++j) d->floor[j] = w[j] > 0 ? 1.0 / w[j] : 1.0;
    const bool ok = d->form->jacobian(t, cview(y), cview(fy), values, d->floor);
    if (ok && d->dense) {
      SUNMatZero(J);
      const auto cp = p.col_ptr();
      const auto ri = p.row_idx();
      for (model::Index c = 0; c < p.cols(); ++c) {
        realtype* col = SUNDenseMatrix_Column(J, c);
        for (model::Index k = cp[c]; k < cp[c + 1]; ++k) col[ri[k]] = values[k];
      }
    }
    return ok ? 0 : 1;
  } catch (...) {
    if (!d->error) d->error = std::current_exception();
    return -1;
  }
}

int root_cb(realtype t, N_Vector y, realtype* g, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  try {
    auto& sys = d->form->system();
    if (!d->form->full_state(t, cview(y), d->yfull, d->ypfull) ||
        !sys.roots(t, d->yfull, d->ypfull, std::span<double>(g, sys.num_roots())))
      throw ModelError("DaeSystem::roots (or the nested solve before it) reported a failure");
    return 0;
  } catch (...) {
    if (!d->error) d->error = std::current_exception();
    return -1;
  }
}

void error_handler(int code, const char* module, const char* function, char* msg, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  if (code == CV_WARNING) return;
  d->last_message =
      fmt::format("{}: {}: {}", module ? module : "", function ? function : "", msg ? msg : "");
}

class CvodeMemory {
 public:
  explicit CvodeMemory(SUNContext ctx) : mem_(CVodeCreate(CV_BDF, ctx)) {
    if (!mem_) throw std::runtime_error("CVodeCreate failed");
  }
  CvodeMemory(const CvodeMemory&) = delete;
  CvodeMemory& operator=(const CvodeMemory&) = delete;
  ~CvodeMemory() { CVodeFree(&mem_); }
  void* get() const { return mem_; }

 private:
  void* mem_;
};

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : fmt::format("CVODE flag {}", flag);
  std::free(name);  // CVodeGetReturnFlagName mallocs its result
  return s;
}

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(fmt::format("{} failed: {}", call, flag_name(flag)));
}

struct Counters {
  long steps = 0, rhs = 0, setups = 0, etf = 0, nni = 0, ncf = 0, jac = 0, gev = 0;
};
Counters read_counters(void* mem) {
  Counters c;
  CVodeGetNumSteps(mem, &c.steps);
  CVodeGetNumRhsEvals(mem, &c.rhs);
  CVodeGetNumLinSolvSetups(mem, &c.setups);
  CVodeGetNumErrTestFails(mem, &c.etf);
  CVodeGetNumNonlinSolvIters(mem, &c.nni);
  CVodeGetNumNonlinSolvConvFails(mem, &c.ncf);
  CVodeGetNumJacEvals(mem, &c.jac);
  CVodeGetNumGEvals(mem, &c.gev);
  return c;
}

}  // namespace

SolveResult CvodeIntegrator::solve(model::DaeSystem& system, const SolveRequest& request) {
  const auto wall0 = Clock::now();
  const double cpu0 = detail::thread_cpu_now();
  const IntegratorOptions& o = options_;
  ExplicitForm form(system);
  const std::size_t n = system.size(), nd = form.size();
  if (nd == 0) throw std::invalid_argument("CvodeIntegrator: no differential unknowns");
  const auto sn = static_cast<sunindextype>(nd);
  const double t0 = system.initial_time();
  if (!(request.t_end > t0))
    throw std::invalid_argument(
        fmt::format("CvodeIntegrator: t_end = {} must exceed t0 = {}", request.t_end, t0));
  if (!o.atol_vector.empty() && o.atol_vector.size() != n)
    throw std::invalid_argument(
        fmt::format("CvodeIntegrator: atol_vector has {} entries, the system has {} unknowns",
                    o.atol_vector.size(), n));

  auto ctx = sun::make_context();
  auto y = sun::make_vector(sn, ctx);
  auto yout = sun::make_vector(sn, ctx);
  form.initial_state(sun::view(y));

  CallbackData d;
  d.form = &form;
  d.dense = o.linear_solver == LinearSolverKind::Dense ||
            (o.linear_solver == LinearSolverKind::Auto && nd <= o.dense_limit);
  d.floor.assign(nd, 1.0);
  d.yfull.assign(n, 0.0);
  d.ypfull.assign(n, 0.0);

  CvodeMemory cv(ctx);
  void* mem = cv.get();
  d.mem = mem;
  check(CVodeSetErrHandlerFn(mem, error_handler, &d), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, rhs_cb, t0, y), "CVodeInit");
  check(CVodeSetUserData(mem, &d), "CVodeSetUserData");
  if (!o.atol_vector.empty()) {
    auto av = sun::make_vector(sn, ctx);
    auto a = sun::view(av);
    for (std::size_t k = 0; k < nd; ++k) a[k] = o.atol_vector[form.differential()[k]];
    check(CVodeSVtolerances(mem, o.rtol, av), "CVodeSVtolerances");
  } else {
    check(CVodeSStolerances(mem, o.rtol, o.atol), "CVodeSStolerances");
  }
  check(CVodeSetMaxOrd(mem, std::clamp(o.max_order, 1, 5)), "CVodeSetMaxOrd");
  if (o.max_step > 0) check(CVodeSetMaxStep(mem, o.max_step), "CVodeSetMaxStep");
  if (o.initial_step > 0) check(CVodeSetInitStep(mem, o.initial_step), "CVodeSetInitStep");
  check(CVodeSetMaxNumSteps(mem, -1), "CVodeSetMaxNumSteps");  // max_steps is checked here
  check(CVodeSetStopTime(mem, request.t_end), "CVodeSetStopTime");

  const auto& pattern = form.pattern();
  sun::Matrix A;
  sun::LinearSolver ls;
  if (d.dense) {
    A = sun::Matrix(SUNDenseMatrix(sn, sn, ctx));
    if (!A) throw std::runtime_error("SUNDenseMatrix failed");
    ls = sun::LinearSolver(SUNLinSol_Dense(y, A, ctx));
  } else {
    A = sun::Matrix(SUNSparseMatrix(sn, sn, pattern.nnz(), CSC_MAT, ctx));
    if (!A) throw std::runtime_error("SUNSparseMatrix failed");
    ls = sun::LinearSolver(SUNLinSol_KLU(y, A, ctx));
  }
  if (!ls) throw std::runtime_error("creating the linear solver failed");
  d.ls = ls;
  install_pattern(d, A, false);
  check(CVodeSetLinearSolver(mem, ls, A), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(mem, jac_cb), "CVodeSetJacFn");

  const std::size_t nroots = system.num_roots();
  std::vector<int> root_info(nroots);
  if (nroots > 0) {
    check(CVodeRootInit(mem, static_cast<int>(nroots), root_cb), "CVodeRootInit");
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }

  SolveResult result;
  Counters base;
  double t = t0;
  auto statistics = [&]() {
    const Counters c = read_counters(mem);
    SolverStatistics s;
    s.steps = base.steps + c.steps;
    s.residual_evals = base.rhs + c.rhs;
    s.fd_residual_evals = form.fd_rhs_evals;
    s.jacobian_evals = base.jac + c.jac;
    s.linear_setups = base.setups + c.setups;
    s.nonlinear_iters = base.nni + c.nni;
    s.error_test_fails = base.etf + c.etf;
    s.nonlinear_conv_fails = base.ncf + c.ncf;
    s.root_evals = base.gev + c.gev;
    s.events = static_cast<long>(result.events.size());
    s.symbolic_factorisations = d.symbolic;
    CVodeGetLastStep(mem, &s.last_step);
    CVodeGetLastOrder(mem, &s.last_order);
    s.t = t;
    s.wall_s = seconds_since(wall0);
    s.cpu_s = detail::thread_cpu_now() - cpu0;
    s.residual_s = form.rhs_s;
    s.jacobian_s = form.jac_s;
    return s;
  };
  auto fail = [&](int flag, const char* call) {
    if (d.error) std::rethrow_exception(d.error);
    const std::string name = flag_name(flag);
    throw IntegrationError(
        fmt::format("{} failed at t = {:.9g} with {}{}{}; {}", call, t, name,
                    d.last_message.empty() ? "" : ": ", d.last_message, statistics().to_string()),
        t, name, statistics());
  };

  std::vector<double> yf(n), ypf(n);
  auto observe = [&](double tt, N_Vector yy) {
    if (!request.observer) return true;
    if (!form.full_state(tt, cview(yy), yf, ypf))
      throw ModelError(fmt::format("nested solve failed at output time {:.9g}", tt));
    return request.observer(tt, yf, ypf);
  };
  std::size_t next_out = 0;
  while (next_out < request.output_times.size() && request.output_times[next_out] <= t0) {
    if (request.output_times[next_out] == t0 && !observe(t0, y)) {
      result.reason = StopReason::ObserverRequest;
      next_out = request.output_times.size();
      break;
    }
    ++next_out;
  }
  bool stop = result.reason == StopReason::ObserverRequest;
  long steps_done = 0;
  while (!stop) {
    if (steps_done >= o.max_steps) {
      const auto s = statistics();
      throw IntegrationError(fmt::format("CVode failed at t = {:.9g} with CV_TOO_MUCH_WORK: more "
                                         "than max_steps = {} steps; {}",
                                         t, o.max_steps, s.to_string()),
                             t, "CV_TOO_MUCH_WORK", s);
    }
    double tret = t;
    const int flag = CVode(mem, request.t_end, y, &tret, CV_ONE_STEP);
    if (flag < 0) fail(flag, "CVode");
    if (d.error) std::rethrow_exception(d.error);
    ++steps_done;
    t = tret;
    while (next_out < request.output_times.size() && request.output_times[next_out] <= t) {
      const double to = request.output_times[next_out++];
      check(CVodeGetDky(mem, to, 0, yout), "CVodeGetDky");
      if (!observe(to, yout)) {
        result.reason = StopReason::ObserverRequest;
        stop = true;
        break;
      }
    }
    if (stop) break;
    if (request.observe_steps && !observe(t, y)) {
      result.reason = StopReason::ObserverRequest;
      break;
    }
    if (flag == CV_ROOT_RETURN) {
      check(CVodeGetRootInfo(mem, root_info.data()), "CVodeGetRootInfo");
      if (!form.full_state(t, cview(y), yf, ypf))
        throw ModelError(fmt::format("nested solve failed at event time {:.9g}", t));
      EventRecord ev;
      ev.t = t;
      ev.direction = root_info;
      ev.action = system.handle_event(t, yf, ypf, root_info);
      result.events.push_back(ev);
      if (ev.action == model::EventAction::Stop) {
        result.reason = StopReason::Event;
        break;
      }
      if (ev.action == model::EventAction::Reinitialise) {
        const Counters c = read_counters(mem);
        base.steps += c.steps;
        base.rhs += c.rhs;
        base.setups += c.setups;
        base.etf += c.etf;
        base.nni += c.nni;
        base.ncf += c.ncf;
        base.jac += c.jac;
        base.gev += c.gev;
        form.reset_from_full(yf, sun::view(y));
        check(CVodeReInit(mem, t, y), "CVodeReInit");
        check(CVodeSetStopTime(mem, request.t_end), "CVodeSetStopTime");
      }
    }
    if (flag == CV_TSTOP_RETURN || t >= request.t_end) break;
  }

  result.t = t;
  result.y.assign(n, 0.0);
  result.yp.assign(n, 0.0);
  if (!form.full_state(t, cview(y), result.y, result.yp))
    throw ModelError(fmt::format("nested solve failed at the final time {:.9g}", t));
  result.stats = statistics();
  return result;
}

}  // namespace railflex::solvers
