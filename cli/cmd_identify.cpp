// `railflex identify`: fit case parameters to measured time series (identification/fit.hpp,
// docs/identification.md).
//
//   railflex identify <case.toml> --measured FILE.csv --channel ab1l_acc_z [--channel ...]
//       --param track.pad.kz=5e7[:1e7:3e8] [--param ...] [--set key=value ...]
//       [--t-begin T] [--t-end T] [--sigma S] [--rtol R] [--max-iterations N] [--out DIR]
//
// Writes DIR/fit.json (estimates, standard errors, correlation, chi-square, solver counts,
// versions), DIR/fit_timeseries.csv (measured and fitted channels) and DIR/case.resolved.toml
// at the estimate, each atomically.
#include <fmt/format.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cli/command.hpp"
#include "identification/case_simulator.hpp"
#include "identification/fit.hpp"
#include "io/atomic_file.hpp"
#include "io/case_keys.hpp"
#include "io/csv.hpp"
#include "io/measurement_file.hpp"
#include "io/run_info.hpp"
#include "model/common/errors.hpp"

namespace {

using railflex::InputError;
namespace id = railflex::identification;

struct Options {
  std::string case_file, measured, out = "identify-out";
  std::vector<std::string> channels, params, set;
  double t_begin = 0.0, t_end = 0.0, rtol = 1e-7;
  std::optional<double> sigma;  // absent: weight each channel by its RMS
  int max_iterations = 30;
};

double parse_number(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(v))
    throw InputError(fmt::format("--param {}: \"{}\" is not a number", what, s));
  return v;
}

// NAME=INITIAL[:LOWER:UPPER]; log scaling when INITIAL > 0 and LOWER >= 0.
id::FitParameter parse_param(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(
        fmt::format("--param \"{}\": expected NAME=INITIAL or NAME=INITIAL:LOWER:UPPER, e.g. "
                    "track.pad.kz=5e7:1e7:3e8",
                    spec));
  id::FitParameter p;
  p.name = spec.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream in(spec.substr(eq + 1));
  std::string item;
  while (std::getline(in, item, ':')) parts.push_back(item);
  if (parts.size() != 1 && parts.size() != 3)
    throw InputError(
        fmt::format("--param \"{}\": expected NAME=INITIAL or NAME=INITIAL:LOWER:UPPER", spec));
  p.initial = parse_number(parts[0], p.name);
  if (parts.size() == 3) {
    p.lower = parse_number(parts[1], p.name);
    p.upper = parse_number(parts[2], p.name);
  } else if (p.initial > 0.0) {
    p.lower = 0.0;
  }
  if (!(p.lower <= p.initial && p.initial <= p.upper))
    throw InputError(fmt::format("--param {}: initial value {} outside [{}, {}]", p.name, p.initial,
                                 p.lower, p.upper));
  p.log_scale = p.initial > 0.0 && p.lower >= 0.0;
  if (!p.log_scale && p.initial == 0.0)
    throw InputError(fmt::format(
        "--param {}: an initial value of 0 needs bounds with lower >= 0 (log scaling) or a "
        "non-zero start",
        p.name));
  return p;
}

// "a.segments[2].radius" -> "a.segments[].radius", "irregularity.irr1.x" ->
// "irregularity.<name>.x": the key table's notation.
std::string key_notation(const std::string& key) {
  std::string k;
  for (std::size_t i = 0; i < key.size(); ++i) {
    k += key[i];
    if (key[i] == '[')
      while (i + 1 < key.size() && key[i + 1] != ']') ++i;
  }
  if (k.rfind("irregularity.", 0) == 0) {
    const auto dot = k.find('.', 13);
    if (dot != std::string::npos) k = "irregularity.<name>" + k.substr(dot);
  }
  return k;
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

int run(const Options& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  // Ceres' own log lines (glog warnings, e.g. from the covariance) are not for the user: the
  // fit's outcome is reported below and in fit.json.
  FLAGS_minloglevel = google::GLOG_ERROR;
  if (o.channels.empty()) throw InputError("railflex identify: give at least one --channel");
  if (o.params.empty()) throw InputError("railflex identify: give at least one --param");
  if (!(o.rtol > 0.0)) throw InputError("--rtol must be > 0");
  // Input checks of the options (docs/bad-inputs.md).
  if (o.sigma && !(*o.sigma > 0.0 && std::isfinite(*o.sigma)))
    throw InputError(fmt::format(
        "--sigma {}: the noise standard deviation must be a finite number > 0 (omit --sigma to "
        "weight each channel by its RMS)",
        *o.sigma));
  if (o.max_iterations < 1)
    throw InputError(
        fmt::format("--max-iterations {}: expected an integer >= 1", o.max_iterations));
  if (!std::isfinite(o.t_begin) || !std::isfinite(o.t_end))
    throw InputError(
        fmt::format("--t-begin {} / --t-end {}: expected finite times in s", o.t_begin, o.t_end));
  for (std::size_t i = 0; i < o.channels.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.channels[i] == o.channels[j])
        throw InputError(fmt::format("--channel {} is given twice", o.channels[i]));
  std::vector<id::FitParameter> params;
  for (const auto& s : o.params) {
    params.push_back(parse_param(s));
    for (std::size_t j = 0; j + 1 < params.size(); ++j)
      if (params[j].name == params.back().name)
        throw InputError(fmt::format("--param {} is given twice", params.back().name));
    if (const auto* k = railflex::io::find_case_key(key_notation(params.back().name));
        k && (k->kind == railflex::io::KeyKind::kInteger ||
              k->kind == railflex::io::KeyKind::kIntegerArray))
      throw InputError(fmt::format(
          "--param {}: an integer key cannot be fitted (the fit varies real numbers); set it "
          "with --set",
          params.back().name));
  }
  const double t_end = o.t_end > 0.0 ? o.t_end : 1e300;
  const auto m = railflex::io::read_measurement_csv(o.measured, o.channels,
                                                    std::max(o.t_begin, 1e-300), t_end);
  std::vector<id::Observation> obs;
  for (std::size_t k = 0; k < o.channels.size(); ++k) {
    id::Observation ob{o.channels[k], m.times, m.columns[k], 1.0};
    // No --sigma: weight each channel by its RMS (relative errors); the uncertainties are then
    // the chi-square-scaled ones.
    ob.sigma = o.sigma ? *o.sigma : rms(ob.values);
    if (!(ob.sigma > 0.0))
      throw InputError(fmt::format("{}: channel {} is identically zero: give --sigma", o.measured,
                                   o.channels[k]));
    obs.push_back(std::move(ob));
  }
  id::CaseSimulatorSpec spec;
  spec.case_file = o.case_file;
  spec.sets = o.set;
  spec.rtol = o.rtol;
  std::vector<double> initial;
  for (const auto& p : params) spec.parameter_names.push_back(p.name), initial.push_back(p.initial);
  const id::CaseSimulator sim(spec, initial, obs);  // checks keys and channels

  fmt::print(stderr, "identify: {} parameters, {} channels x {} samples ({:.4g}..{:.4g} s)\n",
             params.size(), obs.size(), m.times.size(), m.times.front(), m.times.back());
  id::FitOptions fo;
  fo.max_iterations = o.max_iterations;
  const auto r = id::fit(params, obs, sim.simulator(), fo);
  const bool sigma_known = o.sigma.has_value();

  std::vector<std::vector<double>> fitted;
  const bool have_fitted = sim(r.estimate, fitted);
  std::filesystem::create_directories(o.out);
  if (have_fitted) {
    railflex::io::AtomicFile f(std::filesystem::path(o.out) / "fit_timeseries.csv");
    std::vector<std::string> cols{"t"};
    for (const auto& ch : o.channels)
      cols.push_back(ch + "_measured"), cols.push_back(ch + "_fitted");
    railflex::io::write_csv_header(f.stream(), cols);
    f.stream().precision(17);
    std::vector<double> row(cols.size());
    for (std::size_t i = 0; i < m.times.size(); ++i) {
      row[0] = m.times[i];
      for (std::size_t k = 0; k < obs.size(); ++k)
        row[1 + 2 * k] = obs[k].values[i], row[2 + 2 * k] = fitted[k][i];
      railflex::io::write_csv_row(f.stream(), row);
    }
    f.commit();
  } else {
    fmt::print(stderr,
               "identify: the simulation at the estimate failed ({}): no fit_timeseries.csv\n",
               sim.last_failure());
  }
  railflex::io::write_file_atomically(std::filesystem::path(o.out) / "case.resolved.toml",
                                      sim.resolved_case(r.estimate));

  nlohmann::json j;
  j["case"] = o.case_file;
  j["measured"] = o.measured;
  j["channels"] = o.channels;
  j["set"] = o.set;
  j["samples_per_channel"] = m.times.size();
  j["t_begin_s"] = m.times.front();
  j["t_end_s"] = m.times.back();
  j["sigma"] = sigma_known ? nlohmann::json(*o.sigma) : nlohmann::json("rms of each channel");
  j["rtol"] = o.rtol;
  auto& jp = j["parameters"];
  for (std::size_t i = 0; i < params.size(); ++i) {
    nlohmann::json e;
    e["name"] = params[i].name;
    e["initial"] = params[i].initial;
    e["lower"] = params[i].lower;
    e["upper"] = params[i].upper;
    e["log_scale"] = params[i].log_scale;
    e["estimate"] = r.estimate[i];
    // Uncertainty to quote: from the given sigma, else chi-square scaled.
    e["std_error"] = sigma_known ? r.std_error[i] : r.std_error_scaled[i];
    e["std_error_given_sigma"] = r.std_error[i];
    e["std_error_scaled"] = r.std_error_scaled[i];
    jp.push_back(e);
  }
  if (r.covariance_ok) {
    std::vector<std::vector<double>> c(params.size());
    for (std::size_t i = 0; i < params.size(); ++i)
      for (std::size_t k = 0; k < params.size(); ++k)
        c[i].push_back(r.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)));
    j["correlation"] = c;
  } else {
    j["correlation"] = nullptr;
  }
  j["covariance_ok"] = r.covariance_ok;
  j["initial_cost"] = r.initial_cost;
  j["final_cost"] = r.final_cost;
  j["reduced_chi2"] = r.reduced_chi2;
  j["num_residuals"] = r.num_residuals;
  j["iterations"] = r.iterations;
  j["simulations"] = r.simulations;
  j["failed_simulations"] = r.failed_simulations;
  j["fitted_simulation_failure"] =
      have_fitted ? nlohmann::json(nullptr) : nlohmann::json(sim.last_failure());
  // By kind ("integration:<flag>", "model", "input", ...), with the first message of each.
  auto& jf = j["failures"];
  jf = nlohmann::json::object();
  for (const auto& [kind, f] : r.failures) jf[kind] = {{"count", f.count}, {"message", f.message}};
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  auto& jv = j["versions"];
  for (const auto& [name, version] : railflex::io::library_versions()) jv[name] = version;
  railflex::io::write_file_atomically(std::filesystem::path(o.out) / "fit.json", j.dump(2) + "\n");

  fmt::print("{} after {} iterations, {} simulations ({} failed), {:.1f} s\n",
             r.converged ? "converged" : "NOT converged", r.iterations, r.simulations,
             r.failed_simulations, r.wall_s);
  for (const auto& [kind, f] : r.failures)
    fmt::print("  failed simulations, {}: {} (first: {})\n", kind, f.count,
               f.message.substr(0, 200));
  for (std::size_t i = 0; i < params.size(); ++i) {
    const double se = sigma_known ? r.std_error[i] : r.std_error_scaled[i];
    fmt::print("  {} = {:.6g} {}  (initial {:.6g})\n", params[i].name, r.estimate[i],
               std::isfinite(se) ? fmt::format("+- {:.3g}", se)
                                 : std::string("(standard error undetermined: the residuals do "
                                               "not constrain it)"),
               params[i].initial);
  }
  fmt::print("  reduced chi-square {:.4g} ({} residuals)\n", r.reduced_chi2, r.num_residuals);
  fmt::print("outputs in {}: fit.json, fit_timeseries.csv, case.resolved.toml\n", o.out);
  return r.converged ? 0 : 4;
}

const bool registered = railflex::cli::register_command(
    "identify", "Fit case parameters to measured time series (Ceres, with uncertainties)",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<Options>();
      app.add_option("case", o->case_file, "Run case (TOML)")->required();
      app.add_option("--measured", o->measured, "CSV: t, then channel columns")->required();
      app.add_option("--channel", o->channels, "Channel to fit (repeatable), e.g. ab1l_acc_z");
      app.add_option("--param", o->params,
                     "NAME=INITIAL[:LOWER:UPPER] (repeatable), e.g. track.pad.kz=5e7:1e7:3e8");
      app.add_option("--set", o->set, "Fixed override key=value (repeatable)");
      app.add_option("--t-begin", o->t_begin, "First measured time used [s]");
      app.add_option("--t-end", o->t_end, "Last measured time used [s] (default: all)");
      app.add_option("--sigma", o->sigma,
                     "Noise standard deviation of every channel (default: weight by RMS)");
      app.add_option("--rtol", o->rtol, "IDA relative tolerance of the simulations")
          ->default_val(1e-7);
      app.add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations")
          ->default_val(30);
      app.add_option("--out", o->out, "Output directory")->default_val("identify-out");
      return [o] { return run(*o); };
    });

}  // namespace
