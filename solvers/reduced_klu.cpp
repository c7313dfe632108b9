#include "solvers/reduced_klu.hpp"

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "solvers/sundials_handles.hpp"

namespace railflex::solvers {

using model::Index;

struct ReducedKlu::Impl {
  SUNContext ctx = nullptr;
  Index n = 0, m = 0, nr = 0;
  sun::Vector xr, br;
  std::vector<double> bq;  // copy of b_q (x and b may alias)
  sun::Matrix r;           // reduced matrix R (CSC, nr x nr)
  sun::LinearSolver klu;   // KLU on R
  SUNLinearSolver shell = nullptr;
  // Scatter maps from the values of J to those of R: R[direct_dst] += J[direct_src],
  // R[scaled_dst] += J[scaled_src] / cj (the q columns, row scaled_row of R, column scaled_col).
  std::vector<Index> direct_src, direct_dst, scaled_src, scaled_dst, scaled_row, scaled_col;
  std::vector<Index> diag_k, minus_k;  // positions of (i, i) and (i, m + i), i < m
  double inv_cj = 0.0;                 // 1 / cj of the last setup

  int setup(SUNMatrix a_mat) {
    const double* a = SM_DATA_S(a_mat);
    const double cj = a[diag_k[0]];
    if (!(cj > 0.0) || !std::isfinite(cj)) return SUNLS_ILL_INPUT;
    // The layout promise: rows F_q = q' - v give exactly cj on (i, i) and -1 on (i, m + i).
    for (Index i = 0; i < m; ++i)
      if (a[diag_k[i]] != cj || a[minus_k[i]] != -1.0) return SUNLS_ILL_INPUT;
    inv_cj = 1.0 / cj;
    double* rv = SM_DATA_S(r.get());
    std::fill_n(rv, SM_NNZ_S(r.get()), 0.0);
    for (std::size_t k = 0; k < direct_src.size(); ++k) rv[direct_dst[k]] += a[direct_src[k]];
    for (std::size_t k = 0; k < scaled_src.size(); ++k)
      rv[scaled_dst[k]] += a[scaled_src[k]] * inv_cj;
    return SUNLinSolSetup(klu.get(), r.get());
  }

  int solve(SUNMatrix a_mat, N_Vector x_vec, N_Vector b_vec, double tol) {
    const double* a = SM_DATA_S(a_mat);
    const double* b = N_VGetArrayPointer(b_vec);
    double* x = N_VGetArrayPointer(x_vec);
    double* rb = N_VGetArrayPointer(br.get());
    std::copy_n(b, m, bq.data());
    std::copy_n(b + m, nr, rb);
    for (std::size_t k = 0; k < scaled_src.size(); ++k)
      rb[scaled_row[k]] -= a[scaled_src[k]] * bq[static_cast<std::size_t>(scaled_col[k])] * inv_cj;
    const int rc = SUNLinSolSolve(klu.get(), r.get(), xr.get(), br.get(), tol);
    if (rc != SUNLS_SUCCESS) return rc;
    const double* rx = N_VGetArrayPointer(xr.get());
    std::copy_n(rx, nr, x + m);
    for (Index i = 0; i < m; ++i) x[i] = (bq[static_cast<std::size_t>(i)] + rx[i]) * inv_cj;
    return SUNLS_SUCCESS;
  }
};

namespace {

ReducedKlu::Impl* impl_of(SUNLinearSolver s) { return static_cast<ReducedKlu::Impl*>(s->content); }
SUNLinearSolver_Type reduced_gettype(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID reduced_getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int reduced_initialize(SUNLinearSolver s) { return SUNLinSolInitialize(impl_of(s)->klu.get()); }
int reduced_setup(SUNLinearSolver s, SUNMatrix a) { return impl_of(s)->setup(a); }
int reduced_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype tol) {
  return impl_of(s)->solve(a, x, b, tol);
}
sunindextype reduced_lastflag(SUNLinearSolver s) {
  return SUNLinSolLastFlag(impl_of(s)->klu.get());
}
int reduced_free(SUNLinearSolver) { return 0; }  // owned by ReducedKlu

}  // namespace

ReducedKlu::ReducedKlu(SUNContext ctx, std::size_t n, std::size_t m) : impl_(new Impl) {
  if (m == 0 || 2 * m > n)
    throw std::invalid_argument("ReducedKlu: need 0 < 2 m <= n (layout y = [q, v, s])");
  auto& d = *impl_;
  d.ctx = ctx;
  d.n = static_cast<Index>(n);
  d.m = static_cast<Index>(m);
  d.nr = d.n - d.m;
  d.xr = sun::make_vector(d.nr, ctx);
  d.br = sun::make_vector(d.nr, ctx);
  d.bq.assign(m, 0.0);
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
long ReducedKlu::reduced_nnz() const { return impl_->r ? SM_NNZ_S(impl_->r.get()) : 0; }
long ReducedKlu::factor_nnz() const {
  if (!impl_->klu) return 0;
  const auto* num = static_cast<const sun_klu_numeric*>(SUNLinSol_KLUGetNumeric(impl_->klu.get()));
  return num ? static_cast<long>(num->lnz + num->unz + num->nzoff) : 0;
}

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
        "F_q = q' - v (declared by num_positions())");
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
  const Index nnz = std::max<Index>(rp.nnz(), 1);
  if (!d.r) {
    d.r = sun::Matrix(SUNSparseMatrix(d.nr, d.nr, nnz, CSC_MAT, d.ctx));
    if (!d.r) throw std::runtime_error("SUNSparseMatrix failed");
  } else if (SUNLinSol_KLUReInit(d.klu.get(), d.r.get(), nnz, SUNKLU_REINIT_FULL) !=
             SUNLS_SUCCESS) {
    throw std::runtime_error("SUNLinSol_KLUReInit failed");
  }
  std::copy(rp.col_ptr().begin(), rp.col_ptr().end(), SM_INDEXPTRS_S(d.r.get()));
  std::copy(rp.row_idx().begin(), rp.row_idx().end(), SM_INDEXVALS_S(d.r.get()));
  std::fill_n(SM_DATA_S(d.r.get()), nnz, 0.0);
  if (!d.klu) {
    d.klu = sun::LinearSolver(SUNLinSol_KLU(d.xr.get(), d.r.get(), d.ctx));
    if (!d.klu) throw std::runtime_error("SUNLinSol_KLU failed");
    // AMD on R + R^T: R is structurally symmetric on the coupled model (M, C, K).
    if (SUNLinSol_KLUSetOrdering(d.klu.get(), 0) != SUNLS_SUCCESS)
      throw std::runtime_error("SUNLinSol_KLUSetOrdering failed");
  }
}

}  // namespace railflex::solvers
