// `railflex run <case.toml> [--out DIR] [--set key=value ...] [--t-end T] [--solver NAME]
// [--check] [--resolve]`: the coupled vehicle-track simulation of a run case (docs/run.md).
#include <fmt/format.h>

#include <cstring>
#include <iostream>
#include <memory>

#include "cli/command.hpp"
#include "cli/interrupt.hpp"
#include "io/atomic_file.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"
#include "run/run_driver.hpp"
#include "run/system_factory.hpp"
#include "solvers/integrator_factory.hpp"

namespace {

struct RunOptions {
  std::string case_file;
  std::string out = "out/run";
  std::vector<std::string> set;
  std::optional<double> t_end;
  std::string solver;  // --solver NAME = --set solver.name=NAME
  bool check = false;
  bool resolve = false;
  bool quiet = false;
  double max_output = 4e9;
};

void print_case(const railflex::io::RunCase& c) {
  const auto& s = c.system;
  fmt::print("case {}: OK\n", c.file.string());
  fmt::print("  vehicle {}  speed {:.4g} m/s ({:.4g} km/h)  t_end {:.4g} s  x_start {:.4g} m\n",
             s.vehicle.name, s.speed, s.speed * 3.6, c.run.t_end, s.start_position);
  std::vector<int> modes;  // 1-based, as in the case
  for (int k : s.wheelset.modes) modes.push_back(k + 1);
  fmt::print("  track {} ({:.4g} m)  wheelset {}{}  irregularities {}\n",
             s.track.kind == railflex::model::TrackKind::kRigid ? "rigid" : s.track.params.name,
             c.track.length,
             s.wheelset.model == railflex::model::WheelsetModel::kExplicit
                 ? std::string("modes")
                 : fmt::format("model {}", static_cast<int>(s.wheelset.model)),
             modes.empty() ? "" : fmt::format(" {}", fmt::join(modes, ",")),
             c.irregularity ? c.irregularity->size() : 0);
  fmt::print("  output {:.6g} Hz, transient {:.4g} s -> spectral resolution {:.3g} Hz\n",
             c.run.sample_rate, c.run.transient, 1.0 / (c.run.t_end - c.run.transient));
}

void print_summary(const railflex::run::RunReport& r) {
  using railflex::run::ChannelStatistics;
  auto find = [&](const std::string& name) -> const ChannelStatistics* {
    for (std::size_t i = 0; i < r.channels.size(); ++i)
      if (r.channels[i] == name) return &r.channel_stats[i];
    return nullptr;
  };
  fmt::print("simulated {:.4g} s in {:.1f} s wall ({} steps)\n", r.t_reached - r.t0, r.wall_s,
             r.stats.steps);
  for (const char* w : {"w1l", "w1r", "w2l", "w2r", "w3l", "w3r", "w4l", "w4r"}) {
    const auto* n = find(std::string(w) + "_normal_force");
    const auto* l = find(std::string(w) + "_lateral_force");
    if (!n) continue;
    fmt::print("{}: static load {:.1f} N  normal max {:.1f} min {:.1f} N", w, n->initial, n->max,
               n->min);
    if (l) fmt::print("  lateral max {:.1f} min {:.1f} N", l->max, l->min);
    fmt::print("\n");
  }
  for (const auto& p : r.peaks) {
    fmt::print("{} spectral peaks (resolution {:.3g} Hz):", p.channel, r.spectral_resolution);
    for (const auto& q : p.peaks) fmt::print("  {:.1f} Hz ({:.3g})", q.frequency, q.amplitude);
    fmt::print("\n");
  }
}

int run(const RunOptions& o) {
  namespace rr = railflex::run;
  auto set = o.set;
  if (!o.solver.empty()) set.push_back("solver.name=" + o.solver);
  const auto c = railflex::io::load_run_case(o.case_file, set, o.t_end);
  if (o.resolve) {
    std::cout << c.resolved_toml;
    return 0;
  }
  if (o.check) {
    print_case(c);
    return 0;
  }
  railflex::io::check_output_dir(o.out, "--out");
  std::unique_ptr<railflex::model::DaeSystem> system;
  try {
    system = rr::for_integrator(rr::make_system(c), c.solver.name);
  } catch (const railflex::ModelError& e) {
    // Name the case: the model's own message knows no file.
    throw railflex::ModelError(fmt::format(
        "{}: the model of the case cannot be built or brought to its static equilibrium: {}",
        o.case_file, e.what()));
  }
  auto integrator =
      railflex::solvers::make_integrator(c.solver.name, rr::integrator_options(c.solver, *system));
  auto d = rr::driver_options(c, *system, o.out);
  d.progress = o.quiet ? nullptr : &std::cerr;
  if (!(o.max_output >= 0.0))
    throw railflex::InputError(fmt::format(
        "option --max-output: expected bytes >= 0 (0: no limit), got {}", o.max_output));
  d.max_output_bytes = o.max_output;
  // From here on SIGINT/SIGTERM stop the run at its next step (before: their default action).
  railflex::cli::install_interrupt_handlers();
  d.stop_requested = railflex::cli::interrupt_poll();
  const auto r = rr::run_simulation(*system, *integrator, d);
  if (r.interrupted_by != 0) {
    std::cerr << fmt::format(
        "railflex run: interrupted by {} at t = {:.9g} s; time histories up to t = {:.6g} s kept "
        "in {}; statistics in {}\n",
        strsignal(r.interrupted_by), r.stats.t, r.t_reached,
        (d.out_dir / "timeseries.csv.partial").string(), (d.out_dir / "failure.json").string());
    return 128 + r.interrupted_by;
  }
  if (!r.ok) {
    std::cerr << fmt::format("railflex run: solver failure at t = {:.9g} s ({}): {}\n", r.stats.t,
                             r.failure_flag, r.failure);
    if (r.worst.index >= 0) {
      // Worded by what picked the component (solvers::ErrorComponent::basis).
      const char* what = r.worst.basis == "local_error"      ? "largest weighted local error"
                         : r.worst.basis == "step_increment" ? "largest weighted step increment "
                                                               "(IDA's local errors were all zero)"
                                                             : "largest error weight";
      std::cerr << fmt::format(
          "  {}: unknown {} ({}), error weight {:.3g}, estimated local error {:.3g}\n", what,
          r.worst.index, r.worst.name, r.worst.weight, r.worst.local_error);
    }
    std::cerr << fmt::format("  time histories up to t = {:.6g} s kept in {}; diagnostic in {}\n",
                             r.t_reached, (d.out_dir / "timeseries.csv.partial").string(),
                             (d.out_dir / "failure.json").string());
    return railflex::cli::kExitSolverFailure;
  }
  print_summary(r);
  // A loaded contact point displaced by a fourth minimum (more than 3 per wheel) is a model
  // limit, not a silent loss: say so (summary.json: model.contact.dropped_loaded_contacts).
  for (const auto& f : system->model_figures())
    if (f.name == "contact.dropped_loaded_contacts" && f.value > 0)
      std::cerr << fmt::format(
          "railflex run: warning: {} loaded contact point(s) were dropped for a closer "
          "candidate (more than 3 simultaneous points on a wheel; docs/coupled-model.md)\n",
          f.value);
  fmt::print("outputs in {}: timeseries.csv, summary.json, case.resolved.toml\n", o.out);
  return 0;
}

const bool registered = railflex::cli::register_command(
    "run", "Simulate a coupled vehicle-track run case (cases/paper/*.toml)",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<RunOptions>();
      app.add_option("case", o->case_file, "run case TOML file")->required();
      app.add_option("--out", o->out, "output directory")->capture_default_str();
      app.add_option("--set", o->set, "override a case key: key=value (repeatable)")
          ->allow_extra_args(false);
      app.add_option("--t-end", o->t_end, "simulated time [s] (replaces run.t_end)");
      app.add_option("--solver", o->solver,
                     "integrator (= --set solver.name=NAME): ida, cvode, dopri5, rk4, "
                     "rosenbrock4, zhai, genalpha, newmark; fixed-step ones need "
                     "--set solver.step=H");
      app.add_flag("--check", o->check, "validate the case and exit without simulating");
      app.add_flag("--resolve", o->resolve,
                   "validate the case and print its self-contained resolved form (as "
                   "DIR/case.resolved.toml) to stdout, without simulating");
      app.add_flag("--quiet", o->quiet, "no progress line");
      app.add_option("--max-output", o->max_output,
                     "refuse a run whose time series would exceed this many bytes (0: no limit)")
          ->capture_default_str();
      return [o] { return run(*o); };
    });

}  // namespace
