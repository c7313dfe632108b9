#include "solvers/ida_sensitivity.hpp"

#include <fmt/format.h>
#include <idas/idas.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "solvers/callback_guard.hpp"
#include "solvers/ida_hooks.hpp"
#include "solvers/sundials_handles.hpp"

namespace railflex::solvers {

namespace {

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(fmt::format("{} failed: flag {}", call, flag));
}

std::span<const double> cview(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
}

// Owns an array of N_Vectors (N_VCloneVectorArray).
class VectorArray {
 public:
  VectorArray(int count, N_Vector like) : count_(count), v_(N_VCloneVectorArray(count, like)) {
    if (!v_) throw std::runtime_error("N_VCloneVectorArray failed");
  }
  VectorArray(const VectorArray&) = delete;
  VectorArray& operator=(const VectorArray&) = delete;
  ~VectorArray() { N_VDestroyVectorArray(v_, count_); }
  N_Vector* get() const { return v_; }
  N_Vector operator[](std::size_t j) const { return v_[j]; }

 private:
  int count_;
  N_Vector* v_;
};

// The sensitivity half of the solve: IDASensInit, the sensitivity residual, the sensitivities
// at the output times for the observer.
class Sensitivities final : public ida_detail::StepperHooks {
 public:
  Sensitivities(model::ParametricDae& dae, const IntegratorOptions& o)
      : dae_(dae), o_(o), n_(dae.system().size()), p_(dae.num_parameters()) {
    if (!dae.system().has_jacobian())
      throw SensitivityUnavailable("forward sensitivities need the model's analytic Jacobian");
    ftheta_.resize(n_);
  }

  void init(void* mem, SUNContext ctx) override {
    template_ = sun::make_vector(static_cast<sunindextype>(n_), ctx);
    ys_ = std::make_unique<VectorArray>(static_cast<int>(p_), template_);
    yps_ = std::make_unique<VectorArray>(static_cast<int>(p_), template_);
    for (std::size_t j = 0; j < p_; ++j) {
      const auto s = sun::view((*ys_)[j]), sp = sun::view((*yps_)[j]);
      std::fill(s.begin(), s.end(), 0.0);
      std::fill(sp.begin(), sp.end(), 0.0);
      dae_.initial_sensitivity(j, s, sp);
    }
    check(
        IDASensInit(mem, static_cast<int>(p_), IDA_STAGGERED, residual_cb, ys_->get(), yps_->get()),
        "IDASensInit");
    pbar_.resize(p_);
    for (std::size_t j = 0; j < p_; ++j) pbar_[j] = std::abs(dae_.parameter_scale(j));
    check(IDASetSensParams(mem, nullptr, pbar_.data(), nullptr), "IDASetSensParams");
    check(IDASensEEtolerances(mem), "IDASensEEtolerances");
    check(IDASetSensErrCon(mem, SUNTRUE), "IDASetSensErrCon");
    mem_ = mem;
    s_views_.resize(p_);
    sp_views_.resize(p_);
  }

  void after_initial_condition(void* mem, double) override {
    check(IDAGetSensConsistentIC(mem, ys_->get(), yps_->get()), "IDAGetSensConsistentIC");
  }

  void at(void* mem, double t) override {
    for (std::size_t j = 0; j < p_; ++j) {
      check(IDAGetSensDky1(mem, t, 0, static_cast<int>(j), (*ys_)[j]), "IDAGetSensDky1");
      check(IDAGetSensDky1(mem, t, 1, static_cast<int>(j), (*yps_)[j]), "IDAGetSensDky1");
      s_views_[j] = cview((*ys_)[j]);
      sp_views_[j] = cview((*yps_)[j]);
    }
  }

  void reinitialise(void*, double t) override {
    throw SensitivityUnavailable(fmt::format(
        "an event at t = {:.9g} s (a contact switch or a window shift): the sensitivities' jump "
        "conditions are not carried",
        t));
  }

  std::span<const std::span<const double>> s() const { return s_views_; }
  std::span<const std::span<const double>> sp() const { return sp_views_; }
  CallbackGuard& guard() { return guard_; }

 private:
  // resS_j = (F(y + d s_j, y' + d s_j') - F(y, y')) / d + F_theta_j (ida_sensitivity.hpp).
  static int residual_cb(int ns, realtype t, N_Vector yy, N_Vector yp, N_Vector rr, N_Vector* ys,
                         N_Vector* yps, N_Vector* rrs, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Sensitivities*>(ida_detail::hooks_of(user));
    return self->guard_.run([&] {
      for (int j = 0; j < ns; ++j)
        if (!self->residual(t, cview(yy), cview(yp), cview(rr), static_cast<std::size_t>(j),
                            cview(ys[j]), cview(yps[j]), sun::view(rrs[j])))
          return false;
      return true;
    });
  }

  bool residual(double t, std::span<const double> y, std::span<const double> yp,
                std::span<const double> res, std::size_t j, std::span<const double> s,
                std::span<const double> sp, std::span<double> out) {
    if (!dae_.parameter_residual(j, t, y, yp, res, ftheta_)) return false;
    // F_y s + F_y' s' = J(0) s + (J(1) - J(0)) s': J(cj) = F_y + cj F_y' is linear in cj.
    if (!jacobians_at(t, y, yp)) return false;
    const auto& p = dae_.system().jacobian_pattern();
    const auto cp = p.col_ptr();
    const auto ri = p.row_idx();
    std::copy(ftheta_.begin(), ftheta_.end(), out.begin());
    for (model::Index c = 0; c < p.cols(); ++c)
      for (model::Index k = cp[c]; k < cp[c + 1]; ++k) out[ri[k]] += j0_[k] * s[c] + j1_[k] * sp[c];
    return true;
  }

  // J(0) and J(1) at (t, y, y'), evaluated once for the sensitivity iterations of a step (the
  // staggered corrector keeps the state fixed while it solves for the sensitivities).
  bool jacobians_at(double t, std::span<const double> y, std::span<const double> yp) {
    if (have_j_ && t == jt_ && std::equal(y.begin(), y.end(), jy_.begin()) &&
        std::equal(yp.begin(), yp.end(), jyp_.begin()))
      return true;
    auto& sys = dae_.system();
    sys.prepare_jacobian(t, y);
    const auto revision = sys.pattern_revision();
    const auto nnz = static_cast<std::size_t>(sys.jacobian_pattern().nnz());
    have_j_ = false;
    j0_.resize(nnz);
    if (!sys.jacobian(t, y, yp, 0.0, j0_)) return false;
    // F_y' = J(1) - J(0): once per pattern when the model declares it constant.
    if (!dae_.constant_derivative_jacobian() || !have_fyp_ || revision != fyp_revision_) {
      j1_.resize(nnz);
      if (!sys.jacobian(t, y, yp, 1.0, j1_)) return false;
      for (std::size_t k = 0; k < nnz; ++k) j1_[k] -= j0_[k];
      have_fyp_ = true;
      fyp_revision_ = revision;
    }
    jt_ = t;
    jy_.assign(y.begin(), y.end());
    jyp_.assign(yp.begin(), yp.end());
    have_j_ = true;
    return true;
  }

  model::ParametricDae& dae_;
  const IntegratorOptions& o_;
  std::size_t n_, p_;
  void* mem_ = nullptr;
  sun::Vector template_;
  std::unique_ptr<VectorArray> ys_, yps_;
  std::vector<double> pbar_, ftheta_;
  std::vector<double> j0_, j1_, jy_, jyp_;  // J(0) and F_y' = J(1) - J(0) at (jt_, jy_, jyp_)
  double jt_ = 0.0;
  bool have_j_ = false, have_fyp_ = false;
  std::uint64_t fyp_revision_ = 0;
  std::vector<std::span<const double>> s_views_, sp_views_;
  CallbackGuard guard_;
};

}  // namespace

SolveResult solve_with_sensitivities(model::ParametricDae& dae, const SensitivityRequest& request,
                                     const IntegratorOptions& options) {
  Sensitivities sens(dae, options);
  SolveRequest r;
  r.t_end = request.t_end;
  r.output_times = request.output_times;
  if (request.observer)
    r.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
      return request.observer(t, y, yp, sens.s(), sens.sp());
    };
  try {
    return ida_detail::solve_ida(dae.system(), r, options, &sens);
  } catch (const SensitivityUnavailable&) {
    throw;
  } catch (...) {
    sens.guard().rethrow_if_failed();  // the sensitivity residual's own exception first
    throw;
  }
}

}  // namespace railflex::solvers
