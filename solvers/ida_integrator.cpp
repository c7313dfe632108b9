#include "solvers/ida_integrator.hpp"

#include <fmt/format.h>
#include <idas/idas.h>  // IDAS: IDA plus forward sensitivities (one library for both)
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "model/dae/fd_jacobian.hpp"
#include "solvers/fast_vector_ops.hpp"
#include "solvers/ida_hooks.hpp"
#include "solvers/reduced_klu.hpp"
#include "solvers/sundials_driver.hpp"
#include "solvers/sundials_handles.hpp"

namespace railflex::solvers {

namespace {

std::string flag_name(int flag) {
  const char* name = IDAGetReturnFlagName(flag);
  std::string s = name ? name : fmt::format("IDA flag {}", flag);
  std::free(const_cast<char*>(name));  // IDAGetReturnFlagName mallocs its result
  return s;
}

// Every IDA call and getter goes through check(): a negative flag is reported by name.
void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(fmt::format("{} failed: {}", call, flag_name(flag)));
}

// Everything the C callbacks need, reached through IDA's user_data.
struct CallbackData {
  sundials::CallbackState cb;
  model::DaeSystem* system = nullptr;
  void* mem = nullptr;
  std::size_t n = 0;
  bool dense = false;
  bool analytic = false;
  model::FdJacobian fd;
  std::vector<double> values;  // CSC values (dense solver, FD scratch)
  std::vector<double> floor;   // FD increment floors
  std::uint64_t revision = 0;
  SUNLinearSolver inner_ls = nullptr;  // the KLU/dense solver inside the timing wrapper
  ReducedKlu* reduced = nullptr;       // set when the inner solver is the reduced KLU
  bool first_pattern = true;
  double (*now)() = sundials::tick_now;  // phase clock
  long fd_residuals = 0;
  long symbolic = 0;
  double residual_s = 0, jacobian_s = 0, setup_s = 0, solve_s = 0;
  ida_detail::StepperHooks* hooks = nullptr;  // extension (sensitivities), may be null
};

std::span<const double> cview(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
}

// Adds the seconds spent in its scope to a phase timer.
class PhaseTimer {
 public:
  PhaseTimer(const CallbackData& d, double& total) : now_(d.now), total_(total), t0_(now_()) {}
  ~PhaseTimer() { total_ += now_() - t0_; }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double (*now_)();
  double& total_;
  double t0_;
};

int residual_cb(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  const PhaseTimer timer(*d, d->residual_s);
  return d->cb.guard.run(
      [&] { return d->system->residual(t, cview(yy), cview(yp), sun::view(rr)); });
}

// Copy the model's current pattern into the sparse matrix and ask KLU for a new
// symbolic analysis (SUNLinSol_KLUReInit, full: the matrix is reallocated to nnz).
void install_pattern(CallbackData& d, SUNMatrix J) {
  const auto& p = d.system->jacobian_pattern();
  if (p.rows() != static_cast<model::Index>(d.n) || p.cols() != static_cast<model::Index>(d.n))
    throw std::logic_error("DaeSystem: jacobian_pattern() is not n x n");
  if (!d.analytic) d.fd.rebuild(p);
  d.values.assign(static_cast<std::size_t>(p.nnz()), 0.0);
  if (!d.dense) {
    if (d.reduced) {
      // J itself is not factorised: resize it here, KLU works on the reduced matrix.
      if (SM_NNZ_S(J) != std::max<model::Index>(p.nnz(), 1) &&
          SUNSparseMatrix_Reallocate(J, std::max<model::Index>(p.nnz(), 1)) != 0)
        throw std::runtime_error("SUNSparseMatrix_Reallocate failed");
      d.reduced->set_pattern(p);
    } else if (!d.first_pattern) {
      if (SUNLinSol_KLUReInit(d.inner_ls, J, p.nnz(), SUNKLU_REINIT_FULL) != SUNLS_SUCCESS)
        throw std::runtime_error("SUNLinSol_KLUReInit failed");
    }
    sundials::restore_sparse_pattern(p, J);
    std::fill_n(SM_DATA_S(J), p.nnz(), 0.0);
    ++d.symbolic;
  }
  d.first_pattern = false;
  d.revision = d.system->pattern_revision();
}

// IDA zeroes J before every Jacobian call; SUNMatZero_Sparse clears the index arrays too, which
// then had to be copied back from the pattern (1.5 % of a Model IV profile). The pattern is fixed
// between install_pattern() calls, so the sparse matrices zero their values only.
int zero_values_only(SUNMatrix a) {
  std::fill_n(SM_DATA_S(a), SM_NNZ_S(a), 0.0);
  return SUNMAT_SUCCESS;
}

// J = dF/dy + cj dF/dy' into J: the model's analytic values or coloured finite differences.
bool evaluate_jacobian(CallbackData& d, double t, double cj, N_Vector yy, N_Vector yp, N_Vector rr,
                       SUNMatrix J, N_Vector tmp) {
  d.system->prepare_jacobian(t, cview(yy));
  if (d.system->pattern_revision() != d.revision) install_pattern(d, J);
  const auto& p = d.system->jacobian_pattern();
  // IDA zeroed the values (zero_values_only: the index arrays hold the pattern).
  std::span<double> values =
      d.dense ? std::span<double>(d.values)
              : std::span<double>(SM_DATA_S(J), static_cast<std::size_t>(p.nnz()));
  bool ok;
  if (d.analytic) {
    ok = d.system->jacobian(t, cview(yy), cview(yp), cj, values);
  } else {
    // Increment floor: 1/ewt_j = rtol |y_j| + atol_j, capped at 1 so that unknowns excluded
    // from the error test (atol = 1e10) get a sane increment.
    check(IDAGetErrWeights(d.mem, tmp), "IDAGetErrWeights");
    const double* w = N_VGetArrayPointer(tmp);
    for (std::size_t j = 0; j < d.n; ++j) d.floor[j] = w[j] > 1.0 ? 1.0 / w[j] : 1.0;
    double h = 0.0;
    check(IDAGetCurrentStep(d.mem, &h), "IDAGetCurrentStep");
    ok = d.fd.evaluate(*d.system, t, cview(yy), cview(yp), cview(rr), cj, values, d.floor, h);
    d.fd_residuals += d.fd.num_colours();
  }
  if (ok && d.dense) sundials::scatter_dense(p, values, J);
  return ok;
}

int jacobian_cb(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                void* user, N_Vector tmp1, N_Vector, N_Vector) {
  auto* d = static_cast<CallbackData*>(user);
  const PhaseTimer timer(*d, d->jacobian_s);
  return d->cb.guard.run([&] { return evaluate_jacobian(*d, t, cj, yy, yp, rr, J, tmp1); });
}

int root_cb(realtype t, N_Vector yy, N_Vector yp, realtype* g, void* user) {
  auto* d = static_cast<CallbackData*>(user);
  return d->cb.run_roots(t, [&] {
    return d->system->roots(t, cview(yy), cview(yp), std::span<double>(g, d->system->num_roots()));
  });
}

// A linear solver that forwards to KLU/dense and times setup (factorisation)
// and solve. content = the CallbackData; the inner solver is d->inner_ls.
CallbackData& data_of(SUNLinearSolver s) { return *static_cast<CallbackData*>(s->content); }
SUNLinearSolver_Type timed_gettype(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID timed_getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int timed_initialize(SUNLinearSolver s) {
  auto& d = data_of(s);
  return d.cb.guard.run_status([&] { return SUNLinSolInitialize(d.inner_ls); },
                               SUNLS_PACKAGE_FAIL_UNREC);
}
int timed_setup(SUNLinearSolver s, SUNMatrix A) {
  auto& d = data_of(s);
  const PhaseTimer timer(d, d.setup_s);
  return d.cb.guard.run_status([&] { return SUNLinSolSetup(d.inner_ls, A); },
                               SUNLS_PACKAGE_FAIL_UNREC);
}
int timed_solve(SUNLinearSolver s, SUNMatrix A, N_Vector x, N_Vector b, realtype tol) {
  auto& d = data_of(s);
  const PhaseTimer timer(d, d.solve_s);
  return d.cb.guard.run_status([&] { return SUNLinSolSolve(d.inner_ls, A, x, b, tol); },
                               SUNLS_PACKAGE_FAIL_UNREC);
}
sunindextype timed_lastflag(SUNLinearSolver s) { return SUNLinSolLastFlag(data_of(s).inner_ls); }
int timed_free(SUNLinearSolver s) {
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}

// Owns the IDA memory block.
class IdaMemory {
 public:
  explicit IdaMemory(SUNContext ctx) : mem_(IDACreate(ctx)) {
    if (!mem_) throw std::runtime_error("IDACreate failed");
  }
  IdaMemory(const IdaMemory&) = delete;
  IdaMemory& operator=(const IdaMemory&) = delete;
  ~IdaMemory() { IDAFree(&mem_); }
  void* get() const { return mem_; }

 private:
  void* mem_;
};

// Owns the timing wrapper around the inner solver (which it does not free).
class TimedSolver {
 public:
  TimedSolver(SUNContext ctx, CallbackData* d) : s_(SUNLinSolNewEmpty(ctx)) {
    if (!s_) throw std::runtime_error("SUNLinSolNewEmpty failed");
    s_->content = d;
    s_->ops->gettype = timed_gettype;
    s_->ops->getid = timed_getid;
    s_->ops->initialize = timed_initialize;
    s_->ops->setup = timed_setup;
    s_->ops->solve = timed_solve;
    s_->ops->lastflag = timed_lastflag;
    s_->ops->free = timed_free;
  }
  TimedSolver(const TimedSolver&) = delete;
  TimedSolver& operator=(const TimedSolver&) = delete;
  ~TimedSolver() { SUNLinSolFree(s_); }
  SUNLinearSolver get() const { return s_; }

 private:
  SUNLinearSolver s_;
};

// The linear solver IDA gets: dense, KLU on the model's pattern, or KLU on the reduced matrix
// of the second-order layout (reduced_klu.hpp), inside the timing wrapper. Members are freed in
// reverse order: the wrapper, then the inner solver, then the matrix.
struct LinearSolverSet {
  sun::Matrix A;
  sun::LinearSolver inner;
  std::unique_ptr<ReducedKlu> reduced;
  std::unique_ptr<TimedSolver> timed;
};

// The IDA half of a solve (sundials_driver.hpp). Members are declared in the order SUNDIALS
// objects are created and destroyed in reverse: IDAFree first, then the linear solver, the
// matrix and the vectors, and the SUNContext last.
class IdaStepper final : public sundials::SundialsStepper {
 public:
  IdaStepper(model::DaeSystem& system, const IntegratorOptions& o, double t_end,
             ida_detail::StepperHooks* hooks)
      : system_(system),
        o_(o),
        n_(system.size()),
        sn_(static_cast<sunindextype>(n_)),
        ctx_(sun::make_context()),
        y_(sun::make_vector(sn_, ctx_)),
        yp_(sun::make_vector(sn_, ctx_)),
        yout_(sun::make_vector(sn_, ctx_)),
        ypout_(sun::make_vector(sn_, ctx_)),
        kinds_(n_) {
    system.variable_kinds(kinds_);
    any_algebraic_ = std::any_of(kinds_.begin(), kinds_.end(),
                                 [](auto k) { return k != model::VariableKind::Differential; });
    // IDA clones its work vectors from y: they inherit the faster norms (fast_vector_ops.hpp).
    use_fast_vector_ops(y_);
    use_fast_vector_ops(yp_);
    system.initial_guess(sun::view(y_), sun::view(yp_));
    d_.system = &system;
    d_.n = n_;
    d_.analytic = o.use_model_jacobian && system.has_jacobian();
    d_.dense = o.linear_solver == LinearSolverKind::Dense ||
               (o.linear_solver == LinearSolverKind::Auto && n_ <= o.dense_limit);
    d_.floor.assign(n_, 1.0);
    if (o.cpu_phase_timers) d_.now = sundials::thread_cpu_now;
    make_linear_solver();
    mem_ = std::make_unique<IdaMemory>(ctx_);
    void* mem = mem_->get();
    d_.mem = mem;
    check(IDASetErrHandlerFn(mem, sundials::error_handler, &d_.cb), "IDASetErrHandlerFn");
    check(IDAInit(mem, residual_cb, system.initial_time(), y_, yp_), "IDAInit");
    check(IDASetUserData(mem, &d_), "IDASetUserData");
    set_tolerances();
    check(IDASetMaxOrd(mem, o.max_order), "IDASetMaxOrd");
    if (o.max_step > 0) check(IDASetMaxStep(mem, o.max_step), "IDASetMaxStep");
    if (o.initial_step > 0) check(IDASetInitStep(mem, o.initial_step), "IDASetInitStep");
    check(IDASetStopTime(mem, t_end), "IDASetStopTime");
    check(IDASetLinearSolver(mem, ls_.timed->get(), ls_.A), "IDASetLinearSolver");
    check(IDASetJacFn(mem, jacobian_cb), "IDASetJacFn");
    if (const auto nroots = system.num_roots(); nroots > 0) {
      check(IDARootInit(mem, static_cast<int>(nroots), root_cb), "IDARootInit");
      check(IDASetNoInactiveRootWarn(mem), "IDASetNoInactiveRootWarn");
    }
    d_.hooks = hooks;
    if (hooks) hooks->init(mem, ctx_);
  }

  sundials::CallbackState& callbacks() { return d_.cb; }

  const char* step_call() const override { return "IDASolve"; }
  const char* too_much_work() const override { return "IDA_TOO_MUCH_WORK"; }
  std::string flag_name(int flag) const override { return solvers::flag_name(flag); }
  const char* ic_call() const override { return "IDACalcIC"; }

  int initial_condition(double t_next) override {
    if (o_.initial_condition == InitialCondition::None) return 0;
    void* mem = mem_->get();
    if (o_.initial_condition == InitialCondition::AlgebraicAndDerivatives && !any_algebraic_) {
      // ODE: y' follows from F(t, y, y') = 0 given y; IDA_YA_YDP_INIT does exactly that
      // when every id is 1, but requires IDASetId.
      auto id = sun::make_vector(sn_, ctx_);
      N_VConst(1.0, id);
      check(IDASetId(mem, id), "IDASetId");
    }
    const int icopt = o_.initial_condition == InitialCondition::StatesFromDerivatives
                          ? IDA_Y_INIT
                          : IDA_YA_YDP_INIT;
    const int flag = IDACalcIC(mem, icopt, t_next);
    if (flag < 0) return flag;
    check(IDAGetConsistentIC(mem, y_, yp_), "IDAGetConsistentIC");
    double t0 = 0.0;
    if (d_.hooks) check(IDAGetCurrentTime(mem, &t0), "IDAGetCurrentTime");
    if (d_.hooks) d_.hooks->after_initial_condition(mem, t0);
    return flag;
  }

  int step(double t_end, double& t) override {
    return IDASolve(mem_->get(), t_end, &t, y_, yp_, IDA_ONE_STEP);
  }
  bool is_root_return(int flag) const override { return flag == IDA_ROOT_RETURN; }
  bool is_tstop_return(int flag) const override { return flag == IDA_TSTOP_RETURN; }

  sundials::StateView accepted(double) override { return {cview(y_), cview(yp_)}; }
  sundials::StateView observed(double t, const char*) override {
    if (d_.hooks) d_.hooks->at(mem_->get(), t);
    return {cview(y_), cview(yp_)};
  }
  sundials::StateView dense(double t) override {
    check(IDAGetDky(mem_->get(), t, 0, yout_), "IDAGetDky");
    check(IDAGetDky(mem_->get(), t, 1, ypout_), "IDAGetDky");
    if (d_.hooks) d_.hooks->at(mem_->get(), t);
    return {cview(yout_), cview(ypout_)};
  }
  std::span<double> event_y(double) override { return sun::view(y_); }
  std::span<double> event_yp() override { return sun::view(yp_); }
  void root_info(std::span<int> info) override {
    check(IDAGetRootInfo(mem_->get(), info.data()), "IDAGetRootInfo");
  }
  void reinitialise(double t, double t_end) override {
    if (d_.hooks) d_.hooks->reinitialise(mem_->get(), t);
    check(IDAReInit(mem_->get(), t, y_, yp_), "IDAReInit");
    check(IDASetStopTime(mem_->get(), t_end), "IDASetStopTime");
    check(IDASetInitStep(mem_->get(), o_.initial_step > 0 ? o_.initial_step : 0.0),
          "IDASetInitStep");
  }
  // A restart from a consistent state: IDA starts again at order 1; its first step is half the
  // last one (2 % fewer steps than a thousandth of it on the paper's Model IV sleeper case).
  void restart(double t, double t_end) override {
    double h = 0.0;
    if (IDAGetLastStep(mem_->get(), &h) != IDA_SUCCESS) h = 0.0;
    reinitialise(t, t_end);
    if (h > 0.0 && !(o_.initial_step > 0))
      check(IDASetInitStep(mem_->get(), 0.5 * h), "IDASetInitStep");
  }

  sundials::Counters counters() const override {
    using C = sundials::Counters;
    static constexpr sundials::CounterGetter getters[] = {
        {&C::steps, IDAGetNumSteps, "IDAGetNumSteps"},
        {&C::residuals, IDAGetNumResEvals, "IDAGetNumResEvals"},
        {&C::setups, IDAGetNumLinSolvSetups, "IDAGetNumLinSolvSetups"},
        {&C::error_test_fails, IDAGetNumErrTestFails, "IDAGetNumErrTestFails"},
        {&C::nonlinear_iters, IDAGetNumNonlinSolvIters, "IDAGetNumNonlinSolvIters"},
        {&C::conv_fails, IDAGetNumNonlinSolvConvFails, "IDAGetNumNonlinSolvConvFails"},
        {&C::jacobians, IDAGetNumJacEvals, "IDAGetNumJacEvals"},
        {&C::root_evals, IDAGetNumGEvals, "IDAGetNumGEvals"}};
    return sundials::read_counters(mem_->get(), getters, solvers::flag_name);
  }
  void add_statistics(SolverStatistics& s) const override {
    s.fd_residual_evals = d_.fd_residuals;
    s.symbolic_factorisations = d_.symbolic;
    s.linear_system_size = static_cast<long>(ls_.reduced ? ls_.reduced->reduced_size() : n_);
    if (ls_.reduced) {
      s.factor_nnz = ls_.reduced->factor_nnz();
      s.pivoting_factorisations = ls_.reduced->pivoting_factorisations();
    } else if (!d_.dense) {
      const auto* num = static_cast<const sun_klu_numeric*>(SUNLinSol_KLUGetNumeric(ls_.inner));
      if (num) s.factor_nnz = static_cast<long>(num->lnz + num->unz + num->nzoff);
    }
    check(IDAGetLastStep(mem_->get(), &s.last_step), "IDAGetLastStep");
    check(IDAGetLastOrder(mem_->get(), &s.last_order), "IDAGetLastOrder");
    s.residual_s = d_.residual_s;
    s.jacobian_s = d_.jacobian_s;
    s.setup_s = d_.setup_s;
    s.solve_s = d_.solve_s;
  }
  // Dominant component of the weighted local error (IDAGetErrWeights, IDAGetEstLocalErrors).
  ErrorComponent worst_component() const override {
    auto ewt = sun::make_vector(sn_, ctx_), ele = sun::make_vector(sn_, ctx_);
    N_VConst(0.0, ewt);
    N_VConst(0.0, ele);
    const bool have_w = IDAGetErrWeights(mem_->get(), ewt) == IDA_SUCCESS;
    const bool have_e = IDAGetEstLocalErrors(mem_->get(), ele) == IDA_SUCCESS;
    double h = 0.0;
    if (IDAGetLastStep(mem_->get(), &h) != IDA_SUCCESS) h = 0.0;
    return sundials::dominant_error(sun::view(ewt), have_w, sun::view(ele), have_e, cview(yp_), h,
                                    [&](std::size_t i) { return system_.variable_name(i); });
  }

 private:
  // Tolerances: scalar, or a vector when given or when index-2 unknowns are excluded; the
  // differential/algebraic ids.
  void set_tolerances() {
    void* mem = mem_->get();
    bool vector_atol = !o_.atol_vector.empty();
    std::vector<double> atol(n_, o_.atol);
    if (vector_atol) atol = o_.atol_vector;
    if (o_.error_control == ErrorControl::ExcludeIndex2)
      for (std::size_t i = 0; i < n_; ++i)
        if (kinds_[i] == model::VariableKind::AlgebraicIndex2) {
          atol[i] = o_.excluded_atol;
          vector_atol = true;
        }
    if (vector_atol) {
      auto av = sun::make_vector(sn_, ctx_);  // IDA keeps a copy
      std::copy(atol.begin(), atol.end(), sun::view(av).begin());
      check(IDASVtolerances(mem, o_.rtol, av), "IDASVtolerances");
    } else {
      check(IDASStolerances(mem, o_.rtol, o_.atol), "IDASStolerances");
    }
    if (any_algebraic_) {
      auto id = sun::make_vector(sn_, ctx_);  // IDA keeps a copy
      auto idv = sun::view(id);
      for (std::size_t i = 0; i < n_; ++i)
        idv[i] = kinds_[i] == model::VariableKind::Differential ? 1.0 : 0.0;
      check(IDASetId(mem, id), "IDASetId");
      if (o_.error_control == ErrorControl::ExcludeAlgebraic)
        check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
    }
  }

  void make_linear_solver() {
    const auto& pattern = system_.jacobian_pattern();
    const std::size_t m2 = o_.second_order_positions > 0 ? o_.second_order_positions
                                                         : system_.second_order_positions();
    // Needs the exact values cj and -1 of the F_q rows: the model's analytic Jacobian.
    const bool reducible =
        !d_.dense && d_.analytic && m2 > 0 && ReducedKlu::has_layout(pattern, m2);
    if (o_.linear_solver == LinearSolverKind::KluReduced && !reducible)
      throw std::invalid_argument(fmt::format(
          "IdaIntegrator: linear solver klu-reduced needs the layout y = [q, v, s] with rows "
          "F_q = q' - v (second_order_positions() = {}) and the model's analytic Jacobian; use "
          "klu",
          m2));
    const bool use_reduced = reducible && (o_.linear_solver == LinearSolverKind::KluReduced ||
                                           o_.linear_solver == LinearSolverKind::Auto);
    const auto nnz = std::max<sunindextype>(pattern.nnz(), 1);
    auto sparse_matrix = [&] {
      sun::Matrix a(SUNSparseMatrix(sn_, sn_, nnz, CSC_MAT, ctx_));
      if (!a) throw std::runtime_error("SUNSparseMatrix failed");
      a.get()->ops->zero = zero_values_only;
      return a;
    };
    if (use_reduced) {
      ls_.A = sparse_matrix();
      ls_.reduced = std::make_unique<ReducedKlu>(ctx_, n_, m2, &d_.cb.guard);
      d_.reduced = ls_.reduced.get();
    } else if (d_.dense) {
      ls_.A = sun::Matrix(SUNDenseMatrix(sn_, sn_, ctx_));
      if (!ls_.A) throw std::runtime_error("SUNDenseMatrix failed");
      ls_.inner = sun::LinearSolver(SUNLinSol_Dense(y_, ls_.A, ctx_));
    } else {
      ls_.A = sparse_matrix();
      ls_.inner = sun::LinearSolver(SUNLinSol_KLU(y_, ls_.A, ctx_));
      // AMD on A + A^T suits IDA's structurally near-symmetric iteration matrix: measured 2.0
      // vs 2.8 ms per solve (COLAMD, the default) on the 17k-unknown paper sleeper case.
      if (ls_.inner && SUNLinSol_KLUSetOrdering(ls_.inner, 0) != SUNLS_SUCCESS)
        throw std::runtime_error("SUNLinSol_KLUSetOrdering failed");
    }
    if (!ls_.inner && !ls_.reduced) throw std::runtime_error("creating the linear solver failed");
    install_pattern(d_, ls_.A);
    d_.inner_ls = ls_.reduced ? ls_.reduced->get() : ls_.inner.get();
    ls_.timed = std::make_unique<TimedSolver>(ctx_, &d_);
  }

  model::DaeSystem& system_;
  const IntegratorOptions& o_;
  std::size_t n_;
  sunindextype sn_;
  bool any_algebraic_ = false;
  sun::Context ctx_;
  sun::Vector y_, yp_, yout_, ypout_;
  std::vector<model::VariableKind> kinds_;
  CallbackData d_;
  LinearSolverSet ls_;
  std::unique_ptr<IdaMemory> mem_;  // declared last: IDAFree runs first
};

}  // namespace

namespace ida_detail {

SolveResult solve_ida(model::DaeSystem& system, const SolveRequest& request,
                      const IntegratorOptions& options, StepperHooks* hooks) {
  const sundials::StartTime start;
  if (system.size() == 0) throw std::invalid_argument("IdaIntegrator: empty system");
  const double t0 = system.initial_time();
  sundials::check_request(request, options, system.size(), t0, "IdaIntegrator");
  IdaStepper stepper(system, options, request.t_end, hooks);
  return sundials::run(stepper, stepper.callbacks(), system, request, options, t0, start);
}

StepperHooks* hooks_of(void* user_data) { return static_cast<CallbackData*>(user_data)->hooks; }

}  // namespace ida_detail

SolveResult IdaIntegrator::solve(model::DaeSystem& system, const SolveRequest& request) {
  return ida_detail::solve_ida(system, request, options_, nullptr);
}

}  // namespace railflex::solvers
