// `railflex reference`: a reference solution with certified accuracy (study/reference_case.hpp,
// docs/reference-solutions.md).
//
//   railflex reference <case.toml> [--set key=value ...] [--t-end T] [--transient T]
//       [--channels a,b,c] [--tolerances 1e-6,1e-7,...] [--refine "name:key=v1,v2,v3"]
//       [--no-refine] [--target REL] [--max-cpu S] [--dry-run] [--out DIR]
//
// Writes DIR/reference.csv, DIR/reference.json and DIR/ladder.csv.

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <sstream>

#include "cli/command.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"
#include "study/reference_case.hpp"

namespace {

using railflex::InputError;
namespace study = railflex::study;

struct Options {
  std::string case_file;
  std::vector<std::string> set;
  double t_end = 0.0;
  double transient = -1.0;
  std::string channels, tolerances;
  std::vector<std::string> refine;
  bool no_refine = false;
  double target = 1e-3;
  double max_cpu = 0.0;
  bool dry_run = false;
  std::string out = "reference-out";
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

double parse_number(const std::string& text, const std::string& option) {
  try {
    std::size_t pos = 0;
    const double v = std::stod(text, &pos);
    if (pos == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(fmt::format("option {}: '{}' is not a number", option, text));
}

// "name:key=v1,v2,v3" -> a refinement with h = v1 / v_k (a finer level has a larger value).
study::Refinement parse_refinement(const std::string& spec) {
  const auto colon = spec.find(':'), eq = spec.find('=');
  if (colon == std::string::npos || eq == std::string::npos || eq < colon)
    throw InputError(
        fmt::format("option --refine '{}': expected name:key=v1,v2,v3 (e.g. "
                    "\"rail elements:track.rail.elements_per_bay=3,6,12\")",
                    spec));
  study::Refinement r;
  r.name = spec.substr(0, colon);
  const std::string key = spec.substr(colon + 1, eq - colon - 1);
  const auto values = split(spec.substr(eq + 1), ',');
  if (values.size() < 3)
    throw InputError(fmt::format("option --refine '{}': give at least three values", spec));
  const double v0 = parse_number(values.front(), "--refine");
  for (const auto& v : values) {
    const double x = parse_number(v, "--refine");
    if (!(x > 0.0)) throw InputError(fmt::format("option --refine '{}': values must be > 0", spec));
    r.sets.push_back({key + "=" + v});
    r.h.push_back(v0 / x);
  }
  for (std::size_t k = 1; k < r.h.size(); ++k)
    if (!(r.h[k] < r.h[k - 1]))
      throw InputError(
          fmt::format("option --refine '{}': the values must increase (each level refines)", spec));
  return r;
}

int run_reference(const Options& o) {
  std::vector<std::string> set = o.set;
  if (o.transient >= 0.0) set.push_back(fmt::format("run.transient={}", o.transient));
  const std::optional<double> t_end = o.t_end > 0.0 ? std::optional<double>(o.t_end) : std::nullopt;
  const railflex::io::RunCase c = railflex::io::load_run_case(o.case_file, set, t_end);
  study::ReferencePlan plan = study::default_plan(c);
  if (!o.channels.empty()) plan.channels = split(o.channels, ',');
  if (!o.tolerances.empty()) {
    plan.tolerances.clear();
    for (const auto& t : split(o.tolerances, ','))
      plan.tolerances.push_back(parse_number(t, "--tolerances"));
    for (std::size_t k = 1; k < plan.tolerances.size(); ++k)
      if (!(plan.tolerances[k] < plan.tolerances[k - 1]))
        throw InputError("option --tolerances: the tolerances must decrease");
  }
  if (plan.tolerances.size() < 3)
    throw InputError("option --tolerances: give at least three tolerances (the order is observed)");
  if (o.no_refine) plan.refinements.clear();
  if (!o.refine.empty()) {
    plan.refinements.clear();
    for (const auto& r : o.refine) plan.refinements.push_back(parse_refinement(r));
  }
  if (!(o.target > 0.0)) throw InputError("option --target must be > 0");
  plan.target = o.target;
  plan.max_cpu_s = o.max_cpu;
  if (o.dry_run) {
    for (const auto& line : study::describe_plan(o.case_file, set, plan, c.run.t_end))
      fmt::print("{}\n", line);
    return 0;
  }
  const auto ref = study::compute_reference_solution(
      o.case_file, set, plan, c.run.t_end, [](const std::string& ladder, const study::LevelRun& r) {
        std::cerr << fmt::format("reference: {}: {} {} ({} steps, {}){}\n", ladder, r.label,
                                 r.ok ? "ok" : "FAILED", r.steps,
                                 r.reused ? "the same case as an earlier level: reused"
                                          : fmt::format("{:.1f} CPU s", r.cpu_s),
                                 r.ok ? "" : ": " + r.message);
      });
  study::write_reference(o.out, ref, plan, c);
  fmt::print("reference ({}): {}\n", ref.finest_label, ref.converged ? "converged" : ref.message);
  for (const auto& e : ref.errors) {
    std::string parts;
    for (const auto& p : e.discretisation) parts += fmt::format(", {} {:.3g}", p.refinement, p.rms);
    fmt::print("  {}: error (RMS) {:.3g} {} = {:.3g} of its dynamic part (time {:.3g}{}){}\n",
               e.channel, e.total_rms, e.unit, e.scale > 0 ? e.total_rms / e.scale : 0.0,
               e.time_rms, parts, e.converged ? "" : "  NOT CONVERGED");
  }
  fmt::print("outputs in {}: reference.csv, reference.json, ladder.csv ({:.0f} CPU s)\n", o.out,
             ref.cpu_s);
  return ref.converged ? 0 : 4;
}

const bool registered = railflex::cli::register_command(
    "reference", "Reference solution of a case with error bars from convergence ladders",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<Options>();
      app.add_option("case", o->case_file, "run case file (cases/paper/*.toml)")->required();
      app.add_option("--set", o->set, "override a case key: key=value (repeatable)");
      app.add_option("--t-end", o->t_end, "simulated time [s] (default: the case's run.t_end)");
      app.add_option("--transient", o->transient,
                     "start of the error window [s] (default: the case's run.transient)");
      app.add_option("--channels", o->channels,
                     "channels (default w1l_normal_force,w1l_lateral_force,ab1l_acc_z)");
      app.add_option("--tolerances", o->tolerances,
                     "tolerance ladder, decreasing (default 1e-6,1e-7,1e-8,1e-9)");
      app.add_option("--refine", o->refine,
                     "a discretisation ladder \"name:key=v1,v2,v3\" (repeatable; replaces the "
                     "defaults)");
      app.add_flag("--no-refine", o->no_refine, "the tolerance ladder only");
      app.add_option("--target", o->target,
                     "error over each channel's dynamic part that counts as converged (1e-3)");
      app.add_option("--max-cpu", o->max_cpu, "CPU budget of the whole computation [s]");
      app.add_flag("--dry-run", o->dry_run, "list the runs with an estimated cost");
      app.add_option("--out", o->out, "output directory");
      return [o] { return run_reference(*o); };
    });

}  // namespace
