// Wall seconds per simulated second of the coupled model on the paper's sleeper
// case (cases/paper/sleeper-300-model{1,4}.toml: CRH380A-type vehicle, 300 km/h, IDA at the
// case's tolerances) on the FE ballasted track as the case runs it (the moving track window,
// docs/track-window.md), and on rigid rails, with the breakdown residual / Jacobian /
// factorisation / linear solve / rest from SolverStatistics. The first 10 ms (start transient)
// are excluded from the rate. Usage: railflex_bench_coupled_model [t_end=0.05] [--compare]
// (--compare adds Model IV on a fixed track of 320 sleepers, 192.6 m, long enough for 1 s at
// 300 km/h, and Model IV on the window with the full, unreduced KLU solve).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/run_case.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "run/system_factory.hpp"
#include "solvers/ida_integrator.hpp"

using namespace railflex;

// One run to t_end; `at_skip` receives the statistics at the first step reaching t_skip, so that
// the rate over [t_skip, t_end] is a difference within one step sequence.
static solvers::SolverStatistics solve(const io::RunCase& c, double t_skip, double t_end,
                                       solvers::SolverStatistics& at_skip, std::size_t& n,
                                       int& track_dofs, int& moves, long& shifts, bool reduced) {
  auto sys = run::make_system(c);
  const auto* vts = dynamic_cast<const model::VehicleTrackSystem*>(sys.get());
  auto opts = run::integrator_options(c.solver, *sys);
  // Phase timers on the default clock (the time-stamp counter: wall time, a few ns per
  // reading); the run's own CPU time is read once. Measure on a quiet machine.
  opts.cpu_phase_timers = false;
  opts.linear_solver = reduced ? solvers::LinearSolverKind::Auto : solvers::LinearSolverKind::Klu;
  solvers::IdaIntegrator ida(opts);
  solvers::SolveRequest req;
  req.t_end = t_end;
  bool skipped = false;
  req.step_statistics = [&](const solvers::SolverStatistics& s) {
    if (!skipped && s.t >= t_skip) at_skip = s, skipped = true;
  };
  const auto res = ida.solve(*sys, req);
  n = sys->size();
  track_dofs = vts ? vts->num_q() - vts->track_offset() : 0;
  moves = vts ? vts->window_moves() : 0;
  shifts = vts ? vts->track_shifts() : 0;
  return res.stats;
}

// Extra `--set key=value` overrides from the command line, applied to every case.
static std::vector<std::string> g_extra_sets;

static void bench_case(const char* label, const char* file, double t_end, bool reduced,
                       bool fixed_track = false) {
  const double t_skip = 0.01;
  // The benchmark track: long enough for 1 s at 300 km/h (83 m of travel + the vehicle's
  // 20 m + two 20 m end zones + margins): 320 sleepers, 192.6 m of rail.
  std::vector<std::string> sets{"run.transient=0.001"};
  if (fixed_track)
    sets.push_back("track.window=\"fixed\""), sets.push_back("track.sleeper.count=320");
  sets.insert(sets.end(), g_extra_sets.begin(), g_extra_sets.end());
  const auto c =
      io::load_run_case(std::string(RAILFLEX_SOURCE_DIR) + "/cases/" + file, sets, t_end);
  std::size_t n = 0;
  int nt = 0, moves = 0;
  long shifts = 0;
  // The rate over [t_skip, t_end] of one run: its statistics at t_end minus those at the first
  // step reaching t_skip. (Two runs to t_skip and t_end take different step sequences from
  // the start, IDA scaling its first steps with the end time: their difference could be
  // negative.)
  solvers::SolverStatistics a;
  const auto b = solve(c, t_skip, t_end, a, n, nt, moves, shifts, reduced);
  const double span = b.t - a.t, wall = b.wall_s - a.wall_s, cpu = b.cpu_s - a.cpu_s;
  const long steps = b.steps - a.steps;
  const double res = b.residual_s - a.residual_s, jac = b.jacobian_s - a.jacobian_s,
               fac = b.setup_s - a.setup_s, sol = b.solve_s - a.solve_s;
  std::printf(
      "%s, %s linear solver: n = %zu (track DOFs %d), simulated %.3f..%.3f s: CPU %.2f s -> "
      "%.1f CPU s per simulated s (wall %.1f; %.2f ms CPU per step, mean step %.2f us)\n",
      label, reduced ? "reduced" : "full", n, nt, a.t, b.t, cpu, cpu / span, wall / span,
      1e3 * cpu / static_cast<double>(steps), 1e6 * span / static_cast<double>(steps));
  std::printf("  factorised matrix: order %ld, LU factors %ld non-zeros\n", b.linear_system_size,
              b.factor_nnz);
  std::printf(
      "  steps %ld, residuals %ld, Jacobians %ld, factorisations %ld (with pivoting %ld), "
      "Newton iterations %ld, convergence failures %ld, error-test failures %ld\n  whole run: "
      "contact coupling-window moves %d, track window shifts %ld\n",
      steps, b.residual_evals - a.residual_evals, b.jacobian_evals - a.jacobian_evals,
      b.linear_setups - a.linear_setups, b.pivoting_factorisations - a.pivoting_factorisations,
      b.nonlinear_iters - a.nonlinear_iters, b.nonlinear_conv_fails - a.nonlinear_conv_fails,
      b.error_test_fails - a.error_test_fails, moves, shifts);
  std::printf(
      "  whole run 0..%.3f s: steps %ld, residuals %ld, Jacobians %ld, factorisations %ld\n", b.t,
      b.steps, b.residual_evals, b.jacobian_evals, b.linear_setups);
  std::printf(
      "  breakdown [CPU s]: residual %.2f, Jacobian %.2f, factorisation %.2f, linear solve "
      "%.2f, IDA vector work + roots %.2f\n",
      res, jac, fac, sol, cpu - res - jac - fac - sol);
}

int main(int argc, char** argv) {
  const double t_end = argc > 1 ? std::atof(argv[1]) : 0.05;
  std::printf("coupled model benchmark: paper sleeper case, 300 km/h, IDA rtol 1e-5\n");
  bool compare = false, only_model4 = false;
  for (int k = 2; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--compare")
      compare = true;
    else if (a == "--model4")
      only_model4 = true;
    else if (a == "--set" && k + 1 < argc)
      g_extra_sets.emplace_back(argv[++k]);
    else {
      std::fprintf(stderr, "usage: %s [T_END] [--compare] [--model4] [--set key=value]...\n",
                   argv[0]);
      return 2;
    }
  }
  for (const auto& s : g_extra_sets) std::printf("  with --set %s\n", s.c_str());
  if (only_model4) {
    bench_case("FE track, Model IV", "paper/sleeper-300-model4.toml", t_end, true);
    return 0;
  }
  bench_case("FE track, Model I", "paper/sleeper-300-model1.toml", t_end, true);
  bench_case("FE track, Model IV", "paper/sleeper-300-model4.toml", t_end, true);
  if (compare) {
    bench_case("fixed FE track (320 sleepers), Model IV", "paper/sleeper-300-model4.toml", t_end,
               true, true);
    bench_case("FE track, Model IV", "paper/sleeper-300-model4.toml", t_end, false);
  }
  bench_case("rigid rails, Model IV, IRR-I", "examples/rigid-irr1-300-model4.toml", t_end, true);
  return 0;
}
