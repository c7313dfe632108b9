#pragma once
// A SUNDIALS linear solver for IDA's iteration matrix of a second-order DAE in the layout
// y = [q, v, s] (DaeSystem::second_order_positions() = m), whose first m residual rows are
// F_q = q' - v. Their rows of J = dF/dy + cj dF/dy' are [cj I, -I, 0], so
//
//   cj dq - dv = b_q                          ->  dq = (b_q + dv) / cj,
//   J_vq dq + J_vv dv + J_vs ds = b_v         ->  (J_vv + J_vq / cj) dv + J_vs ds
//   J_sq dq + J_sv dv + J_ss ds = b_s               = b_v - J_vq b_q / cj   (same for s),
//
// KLU (Davis & Palamadai Natarajan, ACM TOMS 37 (2010) 36) is called directly: pivots are
// chosen afresh when cj has moved by a factor 16 since they were chosen (see factorise()).
//
// and KLU factorises the reduced matrix R = J_{(v,s),(v,s)} + J_{(v,s),q} / cj of order n - m
// instead of J of order n: on the coupled model R has the pattern of the structural matrices
// (M, C, K), with smaller LU factors and half the triangular-solve work (docs/dae.md,
// "Reduced linear solver"). Exact algebra: the solution equals that of J x = b to round-off.
//
// Only solvers/*.cpp include this header (raw SUNDIALS handles).

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstddef>
#include <memory>

#include "model/dae/sparsity.hpp"
#include "solvers/callback_guard.hpp"

namespace railflex::solvers {

class ReducedKlu {
 public:
  // n unknowns, the first m of them positions q with F_q = q' - v (0 < 2m <= n). The setup and
  // solve callbacks keep an exception they meet in `guard` (the integrator's, which rethrows it
  // after the solve; default: guard()).
  ReducedKlu(SUNContext ctx, std::size_t n, std::size_t m, CallbackGuard* guard = nullptr);
  ~ReducedKlu();
  ReducedKlu(const ReducedKlu&) = delete;
  ReducedKlu& operator=(const ReducedKlu&) = delete;

  // True if the first m rows of `pattern` (n x n CSC) hold exactly (i, i) and (i, m + i).
  static bool has_layout(const model::SparsityPattern& pattern, std::size_t m);
  // Builds the reduced pattern and the scatter maps for `pattern` (throws std::logic_error
  // when it lacks the layout) and asks for a new symbolic analysis.
  void set_pattern(const model::SparsityPattern& pattern);

  // The SUNLinearSolver (owned by this object) to hand to IDA; A must be the n x n CSC
  // SUNSparseMatrix on the pattern last given to set_pattern().
  SUNLinearSolver get() const;

  std::size_t reduced_size() const;
  long reduced_nnz() const;  // non-zeros of R
  long factor_nnz() const;   // non-zeros of KLU's L + U (+ off-diagonal blocks), after a setup
  long pivoting_factorisations() const;  // fresh factorisations (pivots chosen anew)
  const CallbackGuard& guard() const;

  struct Impl;  // public so the C callbacks in reduced_klu.cpp can reach it

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace railflex::solvers
