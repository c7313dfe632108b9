// The reduced linear solver (solvers/reduced_klu.hpp): eliminating the rows F_q = q' - v
// from IDA's iteration matrix is exact algebra, so its solutions must equal those of the full
// matrix to round-off, and IDA with it must follow the same trajectory as with the full KLU.
#include "solvers/reduced_klu.hpp"

#include <sunmatrix/sunmatrix_sparse.h>

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "io/run_case.hpp"
#include "io/track_file.hpp"
#include "run/system_factory.hpp"
#include "solvers/ida_integrator.hpp"
#include "solvers/sundials_handles.hpp"
#include "wheelset_on_track.hpp"

namespace solvers = railflex::solvers;
namespace sun = railflex::solvers::sun;
using Catch::Matchers::WithinAbs;
using railflex::model::Index;
using railflex::model::SparsityPattern;

namespace {

// A matrix with IDA's second-order structure: rows i < m are [cj e_i, -e_i, 0]; the other
// rows are random sparse with a dominant diagonal (well conditioned).
struct Structured {
  SparsityPattern pattern;
  std::vector<double> values;
};

Structured make_structured(Index n, Index m, double cj, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<Index> col(0, n - 1);
  std::vector<std::pair<Index, Index>> e;
  for (Index i = 0; i < m; ++i) e.emplace_back(i, i), e.emplace_back(i, m + i);
  for (Index i = m; i < n; ++i) {
    e.emplace_back(i, i);
    if (i < 2 * m) e.emplace_back(i, i - m);  // stiffness on its own position
    for (int k = 0; k < 4; ++k) e.emplace_back(i, col(rng));
  }
  Structured s;
  s.pattern = SparsityPattern::from_entries(n, n, e);
  s.values.assign(static_cast<std::size_t>(s.pattern.nnz()), 0.0);
  const auto cp = s.pattern.col_ptr();
  const auto ri = s.pattern.row_idx();
  for (Index j = 0; j < n; ++j)
    for (Index k = cp[j]; k < cp[j + 1]; ++k) {
      const Index i = ri[k];
      double& v = s.values[static_cast<std::size_t>(k)];
      if (i < m)
        v = i == j ? cj : -1.0;
      else if (i == j)
        v = 10.0 + u(rng);
      else
        v = u(rng);
    }
  return s;
}

}  // namespace

TEST_CASE("the reduced KLU solve equals a dense LU solve of the full matrix") {
  const Index n = 60, m = 25;
  const double cj = 3.7e4;  // ~ 1 / h of IDA at h = 27 us: q rows far larger than the others
  const auto s = make_structured(n, m, cj, 7);
  auto ctx = sun::make_context();
  sun::Matrix a(SUNSparseMatrix(n, n, s.pattern.nnz(), CSC_MAT, ctx));
  std::copy(s.pattern.col_ptr().begin(), s.pattern.col_ptr().end(), SM_INDEXPTRS_S(a.get()));
  std::copy(s.pattern.row_idx().begin(), s.pattern.row_idx().end(), SM_INDEXVALS_S(a.get()));
  std::copy(s.values.begin(), s.values.end(), SM_DATA_S(a.get()));

  solvers::ReducedKlu reduced(ctx, static_cast<std::size_t>(n), static_cast<std::size_t>(m));
  reduced.set_pattern(s.pattern);
  REQUIRE(reduced.reduced_size() == static_cast<std::size_t>(n - m));
  SUNLinearSolver ls = reduced.get();
  REQUIRE(SUNLinSolInitialize(ls) == SUNLS_SUCCESS);
  REQUIRE(SUNLinSolSetup(ls, a.get()) == SUNLS_SUCCESS);

  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (Index j = 0; j < n; ++j)
    for (Index k = s.pattern.col_ptr()[j]; k < s.pattern.col_ptr()[j + 1]; ++k)
      dense(s.pattern.row_idx()[k], j) = s.values[static_cast<std::size_t>(k)];
  Eigen::VectorXd rhs(n);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Index i = 0; i < n; ++i) rhs(i) = u(rng);
  const Eigen::VectorXd expected = dense.partialPivLu().solve(rhs);

  auto x = sun::make_vector(n, ctx), b = sun::make_vector(n, ctx);
  std::copy(rhs.data(), rhs.data() + n, sun::view(b).begin());
  REQUIRE(SUNLinSolSolve(ls, a.get(), x.get(), b.get(), 0.0) == SUNLS_SUCCESS);
  // Both are backward-stable solves of a diagonally dominant system (condition ~ 1e2 after
  // scaling): agreement to 1e-12 relative of max|x| is round-off, a wrong sign or a missing
  // block is O(1).
  const double scale = expected.cwiseAbs().maxCoeff();
  for (Index i = 0; i < n; ++i) CHECK_THAT(sun::view(x)[i], WithinAbs(expected(i), 1e-12 * scale));

  // x and b may be the same vector (in-place solve).
  std::copy(rhs.data(), rhs.data() + n, sun::view(b).begin());
  REQUIRE(SUNLinSolSolve(ls, a.get(), b.get(), b.get(), 0.0) == SUNLS_SUCCESS);
  for (Index i = 0; i < n; ++i) CHECK_THAT(sun::view(b)[i], WithinAbs(expected(i), 1e-12 * scale));

  // A matrix whose q rows break the promise (cj not on the diagonal) is refused.
  SM_DATA_S(a.get())[s.pattern.find(0, 0)] = 0.5 * cj;
  CHECK(SUNLinSolSetup(ls, a.get()) != SUNLS_SUCCESS);
}

TEST_CASE("the reduced layout is recognised only with rows F_q = q' - v") {
  const auto s = make_structured(20, 8, 1.0, 3);
  CHECK(solvers::ReducedKlu::has_layout(s.pattern, 8));
  CHECK_FALSE(solvers::ReducedKlu::has_layout(s.pattern, 9));  // row 8 is a force row
  auto e = std::vector<std::pair<Index, Index>>{};
  for (Index j = 0; j < 20; ++j)
    for (Index k = s.pattern.col_ptr()[j]; k < s.pattern.col_ptr()[j + 1]; ++k)
      e.emplace_back(s.pattern.row_idx()[k], j);
  e.emplace_back(2, 19);  // a q row coupled to another unknown
  CHECK_FALSE(solvers::ReducedKlu::has_layout(SparsityPattern::from_entries(20, 20, e), 8));
}

TEST_CASE("IDA with the reduced solver follows the full-KLU trajectory on the FE track") {
  railflex::testing::WheelsetOnTrackParams p;
  p.track = railflex::io::read_track_file(
      RAILFLEX_SOURCE_DIR "/cases/tracks/zhai-ballasted-0.6.toml",
      {"sleeper.count=10", "ends.damping_zone_length=0", "ends.max_damping=0"});
  p.x0 = 2.9;
  p.x_end = p.x0 + p.speed * 0.005;
  auto run = [&](solvers::LinearSolverKind kind) {
    railflex::testing::WheelsetOnTrack sys(p);
    solvers::IdaIntegrator ida;
    ida.options().linear_solver = kind;
    ida.options().rtol = 1e-8;
    ida.options().atol = 1e-12;
    ida.options().initial_condition = solvers::InitialCondition::None;  // static start
    solvers::SolveRequest req;
    req.t_end = 0.005;
    return ida.solve(sys, req);
  };
  const auto full = run(solvers::LinearSolverKind::Klu);
  const auto red = run(solvers::LinearSolverKind::KluReduced);
  INFO("full: " << full.stats.to_string() << "\nreduced: " << red.stats.to_string());
  const auto n = static_cast<long>(full.y.size());
  CHECK(full.stats.linear_system_size == n);
  CHECK(red.stats.linear_system_size == n - static_cast<long>(full.y.size() / 2));
  CHECK(red.stats.factor_nnz < full.stats.factor_nnz);
  // The solves differ by round-off, but that flips a few step-size decisions (3373 vs 3335
  // steps measured), so the trajectories differ by IDA's global error: measured 3.6e-8 of the
  // largest unknown at rtol 1e-8; 1e-6 leaves a margin of 30 and is still far below the O(1)
  // error of a wrong elimination. A wrong reduced matrix (a bad Newton matrix) would not
  // change the converged states but would cost Newton iterations: at most 10 % more.
  CHECK(static_cast<double>(red.stats.nonlinear_iters) <=
        1.1 * static_cast<double>(full.stats.nonlinear_iters));
  double scale = 0.0;
  for (double v : full.y) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < full.y.size(); ++i)
    CHECK_THAT(red.y[i], WithinAbs(full.y[i], 1e-6 * scale));
}

TEST_CASE("IDA with the reduced solver starts the paper's FE sleeper case like the full solver") {
  // The start from rest is where cj sweeps orders of magnitude (IDA's first step is
  // 1e-3 (t_end - t0) = 3e-4 s for t_end = 0.3 s, then it falls to ~1e-10 s and climbs back):
  // pivots chosen at one cj went stale at another and stalled Newton at t = 1.6 ms before the
  // reduced solver re-pivoted on a cj change. 110 sleepers, 6 m end zones, run to 10 ms.
  const auto c = railflex::io::load_run_case(
      RAILFLEX_SOURCE_DIR "/cases/paper/sleeper-300-model1.toml", {"run.transient=0"}, 0.3);
  auto run = [&](solvers::LinearSolverKind kind, double& force) {
    auto sys = railflex::run::make_system(c);
    auto opts = railflex::run::integrator_options(c.solver, *sys);
    opts.linear_solver = kind;
    solvers::IdaIntegrator ida(opts);
    const auto names = sys->output_names();
    const auto it = std::find_if(names.begin(), names.end(), [](const std::string& s) {
      return s.starts_with("w1l_normal_force");
    });
    REQUIRE(it != names.end());
    std::vector<double> out(names.size());
    solvers::SolveRequest req;
    req.t_end = 0.3;
    // From t0 = 0 like `railflex run`: IDACalcIC's step then also follows from t_end.
    for (int k = 0; k <= 10; ++k) req.output_times.push_back(1e-3 * k);
    req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
      sys->outputs(t, y, yp, out);
      force = out[static_cast<std::size_t>(it - names.begin())];
      return t < 0.01 - 1e-12;  // stop at 10 ms
    };
    return ida.solve(*sys, req);
  };
  double f_full = 0, f_red = 0;
  const auto full = run(solvers::LinearSolverKind::Klu, f_full);
  const auto red = run(solvers::LinearSolverKind::KluReduced, f_red);
  INFO("full: " << full.stats.to_string() << "\nreduced: " << red.stats.to_string());
  CHECK(red.reason == solvers::StopReason::ObserverRequest);  // reached 10 ms
  CHECK(red.t >= 0.01);
  CHECK(red.stats.linear_system_size < full.stats.linear_system_size);
  // Both solve the case at its rtol 1e-5: the wheel load (~69 kN) agrees to a few rtol of it.
  CHECK_THAT(f_red, Catch::Matchers::WithinRel(f_full, 1e-4));
}
