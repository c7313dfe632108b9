// `railflex compare`: work–precision study of several solvers on one model
// (study/work_precision.hpp, docs/solver-comparison.md).
//
//   railflex compare --problem oscillator|chain|wheel-on-wavy-rail|bari-wheelset
//       [--solvers ida,cvode,dopri5,zhai,genalpha] [--tolerances 1e-3,1e-4,...]
//       [--steps 1e-3,5e-4,...] [--reference ida:1e-10] [--channel NAME]
//       [--t-end S] [--outputs N] [--masses N] [--rho-inf R] [--out DIR] [--no-cache]
//
//   railflex compare <case.toml> [--set key=value ...] [--t-end T] [--transient T]
//       [--solvers ...] [--tolerances ...] [--steps ...] [--reference ida:1e-10]
//       [--channel w1l_normal_force] [--out DIR] [--no-cache] [--max-cpu S]
//
// Writes DIR/compare.csv (atomically) and caches the reference in DIR/cache/.
// A case file is loaded and built exactly as `railflex run` does (io/run_case.hpp,
// run/system_factory.hpp); the common output grid is the case's run.sample_rate
// over (t0 + transient, t_end].

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/command.hpp"
#include "cli/interrupt.hpp"
#include "io/atomic_file.hpp"
#include "io/case_file.hpp"
#include "io/output_lock.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"
#include "model/dae/benchmarks/bari_wheelset.hpp"
#include "model/dae/benchmarks/mass_spring_chain.hpp"
#include "model/dae/benchmarks/wheel_on_wavy_rail.hpp"
#include "run/system_factory.hpp"
#include "solvers/integrator_factory.hpp"
#include "study/work_precision.hpp"

namespace {

using railflex::InputError;
namespace solvers = railflex::solvers;
namespace study = railflex::study;
namespace bm = railflex::model::benchmarks;

struct Options {
  std::string case_file;
  std::vector<std::string> set;
  double transient = -1.0;  // < 0: the case's run.transient when shorter than half the run
  std::string problem;
  std::string solvers = "ida,cvode,dopri5,rk4,zhai,genalpha";
  std::string tolerances = "1e-3,1e-4,1e-5,1e-6,1e-7,1e-8";
  std::string steps;
  std::string reference;  // default ida:1e-12 (problems), ida:1e-10 (case files)
  std::string channel;
  double t_end = 0.0;
  int outputs = 200;
  int masses = 20;
  double rho_inf = 0.9;
  std::string out = "compare-out";
  bool no_cache = false;
  double max_cpu = 120.0;
  bool no_resume = false;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) v.push_back(item);
  return v;
}

std::vector<double> positive_list(const std::string& s, const char* option) {
  std::vector<double> v;
  for (const auto& item : split(s)) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(x > 0.0) || !std::isfinite(x))
      throw InputError(fmt::format(
          "option {}: '{}' is not a positive number (expected a comma-separated list such as "
          "1e-3,1e-4)",
          option, item));
    v.push_back(x);
  }
  return v;
}

// Alias "wheel<k>.<quantity>" (wheels 1..8 = w1l, w1r, ..., w4r) ->
// "w<j><l|r>_<quantity>".
std::string channel_alias(const std::string& name) {
  if (name.rfind("wheel", 0) != 0) return name;
  const auto dot = name.find('.');
  if (dot == std::string::npos || dot == 5) return name;
  int k = 0;
  for (std::size_t i = 5; i < dot; ++i) {
    if (name[i] < '0' || name[i] > '9') return name;
    k = 10 * k + (name[i] - '0');
  }
  if (k < 1 || k > 8) return name;
  return fmt::format("w{}{}_{}", (k + 1) / 2, k % 2 == 1 ? 'l' : 'r', name.substr(dot + 1));
}

int run(const Options& o) {
  study::CompareSpec spec;
  double t_end = 0.0;
  std::string channel;
  double t0 = 0.0, transient = 0.0;
  int outputs = o.outputs;
  std::string reference = o.reference.empty() ? "ida:1e-12" : o.reference;
  if (!o.case_file.empty() && !o.problem.empty())
    throw InputError("railflex compare: give either a case file or --problem, not both");
  if (o.case_file.empty() && !o.set.empty())
    throw InputError("option --set: applies to a case file only (railflex compare CASE --set ...)");
  if (!o.case_file.empty()) {
    std::optional<double> case_t_end;
    if (o.t_end != 0.0) {
      if (!(o.t_end > 0) || !std::isfinite(o.t_end))
        throw InputError(
            fmt::format("option --t-end: expected a positive number, got {}", o.t_end));
      case_t_end = o.t_end;
    }
    // The error skips the case's transient when it is at most half the run (else none).
    double case_transient = 0.0, run_length = 0.0;
    {
      // run.transient and run.t_end as written (with --set), before the full check, which
      // needs the transient shortened for a short --t-end.
      auto raw = railflex::io::CaseFile::load(o.case_file);
      raw.apply_overrides(o.set);
      if (const auto r = raw.root().optional_table("run")) {
        case_transient = r->number_or("transient", 0.0);
        run_length = r->number_or("t_end", 0.0);
      }
    }
    if (case_t_end) run_length = *case_t_end;
    transient = o.transient >= 0.0                   ? o.transient
                : case_transient <= 0.5 * run_length ? case_transient
                                                     : 0.0;
    if (run_length > 0.0 && !(transient < run_length))
      throw InputError(fmt::format("option --transient: {} s must be shorter than the run ({} s)",
                                   transient, run_length));
    auto set = o.set;
    set.push_back(fmt::format("run.transient={:.17g}", transient));
    const auto c = railflex::io::load_run_case(o.case_file, set, case_t_end);
    const auto maker = railflex::run::system_maker(c);
    spec.make_system_for = maker;
    spec.make_system = [maker] { return maker("ida"); };
    const auto probe = maker("ida");
    t0 = probe->initial_time();
    t_end = t0 + c.run.t_end;
    outputs = static_cast<int>(std::floor((c.run.t_end - transient) * c.run.sample_rate + 1e-9));
    channel = "w1l_normal_force";
    // The resolved case's content only (its comments name the case's path and origins); the
    // reference cache is keyed on its SHA-256 (study::reference_key).
    spec.case_text =
        "case=" + railflex::io::CaseFile::parse(c.resolved_toml, "resolved").resolved_text();
    spec.base_options = railflex::run::integrator_options(c.solver);
    spec.base_options.max_step = 0.0;  // the setting alone controls the step
    spec.atol_ratio = c.solver.atol / c.solver.rtol;
    // Per-unknown atol of the case (velocities: solver.atol_velocity), scaled with the setting.
    for (double a : railflex::run::integrator_options(c.solver, *probe).atol_vector)
      spec.atol_scale.push_back(a / c.solver.rtol);
    if (o.reference.empty()) reference = "ida:1e-10";
  } else if (o.problem == "oscillator") {
    spec.make_system = [] { return std::make_unique<bm::MassSpringChain>(1); };
    t_end = 3.0;
    channel = "x1";
  } else if (o.problem == "chain") {
    if (o.masses < 1 || o.masses > 100000)
      throw InputError(fmt::format("option --masses: expected 1..100000, got {}", o.masses));
    const auto n = static_cast<std::size_t>(o.masses);
    spec.make_system = [n] { return std::make_unique<bm::MassSpringChain>(n); };
    t_end = 2.0;
    channel = "xN";
  } else if (o.problem == "wheel-on-wavy-rail") {
    spec.make_system = [] { return std::make_unique<bm::WheelOnWavyRail>(); };
    t_end = 0.05;
    channel = "N";
  } else if (o.problem == "bari-wheelset") {
    spec.make_system = [] { return std::make_unique<bm::BariWheelset>(); };
    t_end = bm::BariWheelset::kEndTime;
    channel = "";
  } else {
    throw InputError(fmt::format(
        "option --problem: unknown problem '{}': expected oscillator, chain, wheel-on-wavy-rail "
        "or bari-wheelset, or give a case file",
        o.problem));
  }
  if (o.case_file.empty() && o.t_end != 0.0) t_end = o.t_end;
  if (!(t_end > t0) || !std::isfinite(t_end))
    throw InputError(fmt::format("option --t-end: expected a positive number, got {}", o.t_end));
  if (outputs < 2 || outputs > 10'000'000)
    throw InputError(fmt::format("option --outputs: expected 2..1e7, got {}", outputs));
  if (!(o.rho_inf >= 0 && o.rho_inf <= 1))
    throw InputError(fmt::format("option --rho-inf: expected 0 <= rho <= 1, got {}", o.rho_inf));
  if (o.case_file.empty())
    spec.case_text = fmt::format("problem={};masses={}", o.problem, o.masses);
  spec.channel = o.channel.empty() ? channel : channel_alias(o.channel);
  if (spec.channel.empty()) {
    const auto names = spec.make_system()->output_names();
    if (names.empty()) throw InputError("option --channel: the problem has no output channels");
    spec.channel = names.front();
  }
  study::find_channel(*spec.make_system(), spec.channel);  // validates the name
  spec.t_end = t_end;
  const double t_first = t0 + transient;
  for (int k = 1; k <= outputs; ++k)
    spec.output_times.push_back(t_first + (t_end - t_first) * static_cast<double>(k) / outputs);
  spec.solvers = split(o.solvers);
  if (spec.solvers.empty()) throw InputError("option --solvers: expected at least one solver");
  for (const auto& s : spec.solvers)
    if (!solvers::is_integrator_name(s))
      throw InputError(fmt::format("option --solvers: unknown solver '{}': expected one of {}", s,
                                   fmt::join(solvers::integrator_names(), ", ")));
  spec.tolerances = positive_list(o.tolerances, "--tolerances");
  spec.steps = positive_list(o.steps, "--steps");
  if (o.steps.empty()) {
    // Default steps: t_end / 100 ... t_end / 12800.
    for (int k = 0; k < 8; ++k) spec.steps.push_back((t_end - t0) / (100.0 * std::pow(2.0, k)));
  }
  const auto colon = reference.find(':');
  const bool solver_reference =
      colon != std::string::npos && solvers::is_integrator_name(reference.substr(0, colon));
  const bool stored_reference = !solver_reference && std::filesystem::exists(reference);
  if (!solver_reference && !stored_reference)
    throw InputError(fmt::format(
        "option --reference: expected SOLVER:TOL such as ida:1e-10, or a reference.json (or its "
        "directory) written by railflex reference, got '{}'",
        reference));
  if (solver_reference) {
    if (positive_list(reference.substr(colon + 1), "--reference").size() != 1)
      throw InputError(fmt::format(
          "option --reference: expected SOLVER:TOL such as ida:1e-10, got '{}'", reference));
    spec.reference_solver = reference.substr(0, colon);
    spec.reference_tol = positive_list(reference.substr(colon + 1), "--reference").at(0);
  }
  spec.base_options.rho_inf = o.rho_inf;
  if (!(o.max_cpu >= 0.0) || !std::isfinite(o.max_cpu))
    throw InputError(fmt::format("option --max-cpu: expected seconds >= 0, got {}", o.max_cpu));
  spec.max_cpu_s = o.max_cpu;
  spec.base_options.max_steps = 5'000'000;
  const std::filesystem::path out(o.out);
  railflex::io::prepare_output_dir(out, "--out");
  railflex::io::OutputLock lock(out, "compare.lock", "compare");
  if (!o.no_cache) spec.cache_dir = out / "cache";
  railflex::cli::install_interrupt_handlers();
  spec.stop_requested = railflex::cli::interrupt_poll();
  spec.progress = &std::cerr;

  try {
    const auto ref = stored_reference ? study::load_stored_reference(spec, reference, t_first)
                                      : study::compute_reference(spec);
    if (stored_reference)
      fmt::print(
          "reference: {}, channel '{}', {} outputs on ({:g}, {:g}] s, its error bar {:.3e} RMS, "
          "{:.3e} max [channel unit]\n",
          ref.file.string(), spec.channel, spec.output_times.size(), t_first, spec.t_end,
          ref.error_rms, ref.error_max);
    else
      fmt::print(
          "reference: {} at {:g}, channel '{}', {} outputs on ({:g}, {:g}] s ({}; no error bar: "
          "railflex reference gives one)\n",
          spec.reference_solver, spec.reference_tol, spec.channel, spec.output_times.size(),
          t_first, spec.t_end,
          ref.from_cache ? fmt::format("cached {}", ref.file.string())
                         : fmt::format("computed in {:.3f} s", ref.cpu_s));
    fmt::print("{:<12} {:>10} {:<9} {:>9} {:>9} {:>10} {:>8} {:>11} {:>11} {:>11} {:>11}\n",
               "solver", "setting", "status", "cpu_s", "steps", "rhs_evals", "jac", "error_rms",
               "err_rms_dyn", "err_rms_abs", "error_max");
    std::fflush(stdout);
    study::CompareCsv csv(out / "compare.csv", study::reference_key(spec), !o.no_resume,
                          ref.error_rms);
    if (!csv.resumed().empty())
      fmt::print("resuming: {} settings from {}\n", csv.resumed().size(),
                 (out / "compare.csv").string());
    const auto rows = study::run_compare_resumable(
        spec, ref, csv.resumed(), [&](const study::CompareRow& r, bool resumed) {
          if (!resumed) csv.append(r);
          fmt::print(
              "{:<12} {:>10.3g} {:<9} {:>9.4f} {:>9} {:>10} {:>8} {:>11.3e} {:>11.3e} "
              "{:>11.3e} {:>11.3e}{}{}\n",
              r.solver, r.setting, r.status, r.cpu_s, r.steps, r.rhs_evals, r.jac_evals,
              r.error_rms, r.error_rms_dynamic, r.error_rms_abs, r.error_max,
              r.below_reference_error ? "  (within the reference's error bar)" : "",
              resumed ? "  (resumed)" : "");
          if (r.status != "ok" && !resumed)
            fmt::print("    {}: {}\n", r.status, r.message.substr(0, 300));
          std::fflush(stdout);
        });
    study::write_compare_csv(out / "compare.csv", rows, ref.error_rms);  // the settings' order
  } catch (const study::StopRequested& e) {
    std::fflush(stdout);
    throw railflex::cli::Interrupted(
        fmt::format("compare: {}; the finished settings are in {} (run again to resume)", e.what(),
                    (out / "compare.csv").string()));
  }
  fmt::print("wrote {}\n", (out / "compare.csv").string());
  return 0;
}

const bool registered = railflex::cli::register_command(
    "compare", "Work-precision comparison of integrators (compare.csv)", [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.add_option("case", o->case_file, "coupled vehicle-track case file (as railflex run)");
      app.add_option("--set", o->set, "override a case key: key=value (repeatable)")
          ->allow_extra_args(false);
      app.add_option("--transient", o->transient,
                     "start excluded from the error [s] (case files; default: the case's "
                     "run.transient if at most half the run, else 0)");
      app.add_option("--problem", o->problem,
                     "built-in problem: oscillator, chain, wheel-on-wavy-rail, bari-wheelset");
      app.add_option("--solvers", o->solvers, "comma-separated solver names")
          ->capture_default_str();
      app.add_option("--tolerances", o->tolerances, "settings of adaptive solvers (rtol = atol)")
          ->capture_default_str();
      app.add_option("--steps", o->steps, "settings of fixed-step solvers [s]");
      app.add_option("--reference", o->reference,
                     "reference SOLVER:TOL (default ida:1e-12; case files ida:1e-10), or a "
                     "reference.json of railflex reference (or its directory)");
      app.add_option("--channel", o->channel, "output channel compared");
      app.add_option("--t-end", o->t_end,
                     "simulated time [s] (default: the problem's; case files: run.t_end)");
      app.add_option("--outputs", o->outputs, "number of common output times")
          ->capture_default_str();
      app.add_option("--masses", o->masses, "masses of the chain problem")->capture_default_str();
      app.add_option("--rho-inf", o->rho_inf, "generalized-alpha rho_inf")->capture_default_str();
      app.add_option("--out", o->out, "output directory")->capture_default_str();
      app.add_flag("--no-cache", o->no_cache, "recompute the reference");
      app.add_option("--max-cpu", o->max_cpu,
                     "CPU budget per run [s]; a run past it is stopped and recorded as failed "
                     "(0: none)")
          ->capture_default_str();
      app.add_flag("--no-resume", o->no_resume,
                   "recompute every setting (default: keep the rows of an earlier comparison "
                   "of the same case and reference in DIR/compare.csv)");
      return [o] { return run(*o); };
    });

}  // namespace
