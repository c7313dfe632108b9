#include "solvers/reduced_klu.hpp"

#include <fmt/format.h>
#include <klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace railflex::solvers {

using model::Index;

static_assert(std::is_same_v<Index, SuiteSparse_long>, "KLU's index type is model::Index");

struct ReducedKlu::Impl {
  Index n = 0, m = 0, nr = 0;
  std::vector<double> bq;  // copy of b_q (x and b may alias)
  std::vector<double> rb;  // reduced right-hand side, solved in place by KLU
  // Reduced matrix R (CSC, nr x nr) and its KLU factorisation.
  std::vector<Index> r_col, r_row;
  std::vector<double> r_val;
  klu_l_common common{};
  klu_l_symbolic* symbolic = nullptr;
  klu_l_numeric* numeric = nullptr;
  SUNLinearSolver shell = nullptr;
  CallbackGuard own_guard;
  CallbackGuard* guard = &own_guard;
  // Scatter maps from the values of J to those of R: R[direct_dst] += J[direct_src],
  // R[scaled_dst] += J[scaled_src] / cj (the q columns, row scaled_row of R, column scaled_col).
  std::vector<Index> direct_src, direct_dst, scaled_src, scaled_dst, scaled_row, scaled_col;
  // The q-column entries again, by row of R (in their CSC order within a row), for the
  // right-hand side correction of the solve: rows q_row_ptr, q columns q_col (32-bit: half
  // the index traffic of the solve's one pass), the values of J there divided by cj (set at
  // setup: J does not change between a setup and its solves).
  std::vector<Index> q_row_ptr, q_src;
  std::vector<std::int32_t> q_col;
  std::vector<double> q_val;
  std::vector<Index> diag_k, minus_k;  // positions of (i, i) and (i, m + i), i < m
  double inv_cj = 0.0;                 // 1 / cj of the last setup
  double cj_pivots = 0.0;              // cj at the last factorisation with pivoting
  long pivoting_factorisations = 0;

  ~Impl() { free_factors(); }
  void free_factors() {
    if (numeric) klu_l_free_numeric(&numeric, &common);
    if (symbolic) klu_l_free_symbolic(&symbolic, &common);
  }

  // Numeric factorisation. R = cj M + C + K / cj changes character with cj (mass- or
  // stiffness-dominated), so pivots chosen at one cj can be poor at another: KLU's refactor
  // (same pivots) is used while cj stays within a factor kPivotRatio of the cj of the last
  // pivoting factorisation and KLU's cheap reciprocal condition estimate (min/max |U_ii|) stays
  // above eps^(2/3); otherwise R is factorised afresh with pivoting. Measured on the paper's
  // sleeper case started from rest: SUNDIALS' policy (re-pivot only if condest also exceeds
  // eps^(-2/3)) kept pivots that stalled Newton at t = 1.6 ms (tests/solvers/reduced_klu_test);
  // a factor 16 instead of 2 re-pivots 6 instead of 203 times per 0.49 s of the Model IV
  // sleeper case (1.4 % more Newton iterations, 11 % less CPU time; docs/track-window.md).
  static constexpr double kPivotRatio = 16.0;
  int factorise(double cj) {
    const double ratio = cj_pivots > 0.0 ? cj / cj_pivots : 0.0;
    if (numeric && ratio > 1.0 / kPivotRatio && ratio < kPivotRatio) {
      if (klu_l_refactor(r_col.data(), r_row.data(), r_val.data(), symbolic, numeric, &common) &&
          klu_l_rcond(symbolic, numeric, &common) && common.rcond > kMinRcond)
        return SUNLS_SUCCESS;
    }
    if (numeric) klu_l_free_numeric(&numeric, &common);
    numeric = klu_l_factor(r_col.data(), r_row.data(), r_val.data(), symbolic, &common);
    ++pivoting_factorisations;
    if (!numeric) return SUNLS_PACKAGE_FAIL_REC;  // singular: IDA retries with a smaller step
    cj_pivots = cj;
    return SUNLS_SUCCESS;
  }
  static constexpr double kMinRcond = 3.7e-11;  // eps^(2/3)

  int setup(SUNMatrix a_mat) {
    const double* a = SM_DATA_S(a_mat);
    const double cj = a[diag_k[0]];
    if (!(cj > 0.0) || !std::isfinite(cj)) return SUNLS_ILL_INPUT;
    // The layout promise: rows F_q = q' - v give exactly cj on (i, i) and -1 on (i, m + i).
    for (Index i = 0; i < m; ++i)
      if (a[diag_k[i]] != cj || a[minus_k[i]] != -1.0) return SUNLS_ILL_INPUT;
    inv_cj = 1.0 / cj;
    std::fill(r_val.begin(), r_val.end(), 0.0);
    for (std::size_t k = 0; k < direct_src.size(); ++k) r_val[direct_dst[k]] += a[direct_src[k]];
    for (std::size_t k = 0; k < scaled_src.size(); ++k)
      r_val[scaled_dst[k]] += a[scaled_src[k]] * inv_cj;
    for (std::size_t k = 0; k < q_src.size(); ++k) q_val[k] = a[q_src[k]] * inv_cj;
    return factorise(cj);
  }

  int solve(SUNMatrix a_mat, N_Vector x_vec, N_Vector b_vec) {
    if (!numeric) return SUNLS_PACKAGE_FAIL_UNREC;
    (void)a_mat;  // its values were taken at setup
    const double* b = N_VGetArrayPointer(b_vec);
    double* x = N_VGetArrayPointer(x_vec);
    std::copy_n(b, m, bq.data());
    std::copy_n(b + m, nr, rb.data());
    // rb -= (J_vq / cj) b_q, row by row (each row's terms in the order of its columns), one
    // pass over contiguous arrays.
    const double* qv = q_val.data();
    const std::int32_t* qc = q_col.data();
    const double* bqd = bq.data();
    for (Index r = 0; r < nr; ++r) {
      double acc = rb[static_cast<std::size_t>(r)];
      const Index end = q_row_ptr[static_cast<std::size_t>(r) + 1];
      for (Index k = q_row_ptr[static_cast<std::size_t>(r)]; k < end; ++k)
        acc -= qv[k] * bqd[qc[k]];
      rb[static_cast<std::size_t>(r)] = acc;
    }
    if (!klu_l_solve(symbolic, numeric, nr, 1, rb.data(), &common)) return SUNLS_PACKAGE_FAIL_REC;
    std::copy_n(rb.data(), nr, x + m);
    for (Index i = 0; i < m; ++i)
      x[i] = (bq[static_cast<std::size_t>(i)] + rb[static_cast<std::size_t>(i)]) * inv_cj;
    return SUNLS_SUCCESS;
  }
};

namespace {

ReducedKlu::Impl* impl_of(SUNLinearSolver s) { return static_cast<ReducedKlu::Impl*>(s->content); }
SUNLinearSolver_Type reduced_gettype(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID reduced_getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int reduced_initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
int reduced_setup(SUNLinearSolver s, SUNMatrix a) {
  auto* d = impl_of(s);
  return d->guard->run_status([&] { return d->setup(a); }, SUNLS_PACKAGE_FAIL_UNREC);
}
int reduced_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype) {
  auto* d = impl_of(s);
  return d->guard->run_status([&] { return d->solve(a, x, b); }, SUNLS_PACKAGE_FAIL_UNREC);
}
sunindextype reduced_lastflag(SUNLinearSolver) { return 0; }
int reduced_free(SUNLinearSolver) { return 0; }  // owned by ReducedKlu

}  // namespace

ReducedKlu::ReducedKlu(SUNContext ctx, std::size_t n, std::size_t m, CallbackGuard* guard)
    : impl_(new Impl) {
  if (m == 0 || 2 * m > n)
    throw std::invalid_argument("ReducedKlu: need 0 < 2 m <= n (layout y = [q, v, s])");
  if (m > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("ReducedKlu: more than 2^31 - 1 positions");
  auto& d = *impl_;
  if (guard) d.guard = guard;
  d.n = static_cast<Index>(n);
  d.m = static_cast<Index>(m);
  d.nr = d.n - d.m;
  d.bq.assign(m, 0.0);
  d.rb.assign(static_cast<std::size_t>(d.nr), 0.0);
  klu_l_defaults(&d.common);
  d.common.ordering = 0;  // AMD on R + R^T: R is structurally symmetric on the coupled model
  d.shell = SUNLinSolNewEmpty(ctx);
  if (!d.shell) throw std::runtime_error("SUNLinSolNewEmpty failed");
  d.shell->content = impl_.get();
  d.shell->ops->gettype = reduced_gettype;
  d.shell->ops->getid = reduced_getid;
  d.shell->ops->initialize = reduced_initialize;
  d.shell->ops->setup = reduced_setup;
  d.shell->ops->solve = reduced_solve;
  d.shell->ops->lastflag = reduced_lastflag;
  d.shell->ops->free = reduced_free;
}

ReducedKlu::~ReducedKlu() {
  impl_->shell->content = nullptr;
  SUNLinSolFreeEmpty(impl_->shell);
}

SUNLinearSolver ReducedKlu::get() const { return impl_->shell; }
std::size_t ReducedKlu::reduced_size() const { return static_cast<std::size_t>(impl_->nr); }
long ReducedKlu::reduced_nnz() const { return static_cast<long>(impl_->r_row.size()); }
long ReducedKlu::factor_nnz() const {
  const auto* num = impl_->numeric;
  return num ? static_cast<long>(num->lnz + num->unz + num->nzoff) : 0;
}
long ReducedKlu::pivoting_factorisations() const { return impl_->pivoting_factorisations; }
const CallbackGuard& ReducedKlu::guard() const { return *impl_->guard; }

bool ReducedKlu::has_layout(const model::SparsityPattern& p, std::size_t m_in) {
  const auto m = static_cast<Index>(m_in);
  if (p.rows() != p.cols() || m <= 0 || 2 * m > p.rows()) return false;
  std::vector<int> seen(m_in, 0);
  const auto cp = p.col_ptr();
  const auto ri = p.row_idx();
  for (Index j = 0; j < p.cols(); ++j)
    for (Index k = cp[j]; k < cp[j + 1]; ++k) {
      const Index i = ri[k];
      if (i >= m) continue;
      if (j != i && j != m + i) return false;
      ++seen[static_cast<std::size_t>(i)];
    }
  return std::all_of(seen.begin(), seen.end(), [](int s) { return s == 2; });
}

void ReducedKlu::set_pattern(const model::SparsityPattern& p) {
  auto& d = *impl_;
  if (p.rows() != d.n || !has_layout(p, static_cast<std::size_t>(d.m)))
    throw std::logic_error(
        "ReducedKlu: the Jacobian pattern lacks the layout y = [q, v, s] with rows "
        "F_q = q' - v (declared by second_order_positions())");
  d.direct_src.clear(), d.direct_dst.clear();
  d.scaled_src.clear(), d.scaled_dst.clear(), d.scaled_row.clear(), d.scaled_col.clear();
  d.diag_k.assign(static_cast<std::size_t>(d.m), -1);
  d.minus_k.assign(static_cast<std::size_t>(d.m), -1);
  std::vector<std::pair<Index, Index>> entries;
  entries.reserve(static_cast<std::size_t>(p.nnz()));
  const auto cp = p.col_ptr();
  const auto ri = p.row_idx();
  for (Index j = 0; j < p.cols(); ++j)
    for (Index k = cp[j]; k < cp[j + 1]; ++k) {
      const Index i = ri[k];
      if (i < d.m) {
        (j == i ? d.diag_k : d.minus_k)[static_cast<std::size_t>(i)] = k;
        continue;
      }
      // Column j of q maps onto column j of v in R (dq = (b_q + dv) / cj).
      entries.emplace_back(i - d.m, j < d.m ? j : j - d.m);
    }
  const auto rp = model::SparsityPattern::from_entries(d.nr, d.nr, std::move(entries));
  for (Index j = 0; j < p.cols(); ++j)
    for (Index k = cp[j]; k < cp[j + 1]; ++k) {
      const Index i = ri[k];
      if (i < d.m) continue;
      const Index rc = j < d.m ? j : j - d.m;
      const Index dst = rp.find(i - d.m, rc);
      if (j < d.m) {
        d.scaled_src.push_back(k), d.scaled_dst.push_back(dst);
        d.scaled_row.push_back(i - d.m), d.scaled_col.push_back(j);
      } else {
        d.direct_src.push_back(k), d.direct_dst.push_back(dst);
      }
    }
  // The q-column entries by row of R, stable in their CSC order.
  d.q_row_ptr.assign(static_cast<std::size_t>(d.nr) + 1, 0);
  for (Index r : d.scaled_row) ++d.q_row_ptr[static_cast<std::size_t>(r) + 1];
  for (Index r = 0; r < d.nr; ++r)
    d.q_row_ptr[static_cast<std::size_t>(r) + 1] += d.q_row_ptr[static_cast<std::size_t>(r)];
  d.q_col.assign(d.scaled_src.size(), 0), d.q_src.assign(d.scaled_src.size(), 0);
  {
    std::vector<Index> next(d.q_row_ptr.begin(), d.q_row_ptr.end() - 1);
    for (std::size_t k = 0; k < d.scaled_src.size(); ++k) {
      const auto at = static_cast<std::size_t>(next[static_cast<std::size_t>(d.scaled_row[k])]++);
      d.q_col[at] = static_cast<std::int32_t>(d.scaled_col[k]), d.q_src[at] = d.scaled_src[k];
    }
  }
  d.q_val.assign(d.q_src.size(), 0.0);
  d.r_col.assign(rp.col_ptr().begin(), rp.col_ptr().end());
  d.r_row.assign(rp.row_idx().begin(), rp.row_idx().end());
  d.r_val.assign(d.r_row.size(), 0.0);
  d.free_factors();
  d.cj_pivots = 0.0;
  d.symbolic = klu_l_analyze(d.nr, d.r_col.data(), d.r_row.data(), &d.common);
  if (!d.symbolic)
    throw std::runtime_error(
        fmt::format("ReducedKlu: KLU symbolic analysis failed (status {})", d.common.status));
}

}  // namespace railflex::solvers
