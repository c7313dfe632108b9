// `railflex identify`: fit case parameters to measured records, in the time domain or by
// spectra, jointly over several runs (identification/, docs/identification.md).
//
//   railflex identify <case.toml> --measured FILE.csv[;key=value...] [--measured ...]
//       --channel ab1l_acc_z [--channel ...] --param track.pad.kz=5e7[:1e7:3e8] [--param ...]
//       [--prior NAME=MEAN:SIGMA] [--set key=value ...] [--residual time|psd|third-octave]
//       [--f-min F --f-max F --band-hz B --segment S --overlap O] [--noise-floor S|R%]
//       [--t-begin T] [--t-end T] [--sigma S] [--rtol R] [--atol A] [--jobs N] [--max-iterations N]
//       [--out DIR]
//
// Writes DIR/fit.json, DIR/fit_timeseries.csv or DIR/fit_spectra.csv (measured against fitted)
// and DIR/case.resolved.toml at the estimate (one per measured run), each atomically.
#include <fmt/format.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli/command.hpp"
#include "cli/noise_level.hpp"
#include "identification/case_simulator.hpp"
#include "identification/fit.hpp"
#include "identification/residuals.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/measurement_file.hpp"
#include "io/run_info.hpp"
#include "model/common/errors.hpp"

namespace {

using railflex::InputError;
namespace id = railflex::identification;
namespace fs = std::filesystem;

struct Options {
  std::string case_file, out = "identify-out", residual = "time", noise_floor;
  std::vector<std::string> measured, channels, params, priors, set;
  double t_begin = 0.0, t_end = 0.0, sigma = 0.0, rtol = 1e-7, atol = 1e-10;
  bool sigma_given = false, solver_check = true, model_scatter = true, sensitivities = false;
  int max_iterations = 30, jobs = 1;
  double f_min = 20.0, f_max = 2000.0, band_hz = 20.0, segment = 0.1, overlap = 0.5;
  double step_tolerance = 0.02;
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
    throw InputError(fmt::format("{}: \"{}\" is not a number", what, s));
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) parts.push_back(item);
  return parts;
}

// NAME=INITIAL[:LOWER:UPPER]; log scaling when INITIAL > 0 and LOWER >= 0.
id::FitParameter parse_param(const std::string& spec) {
  const auto eq = spec.find('=');
  const auto parts =
      eq == std::string::npos ? std::vector<std::string>{} : split(spec.substr(eq + 1), ':');
  if (eq == 0 || (parts.size() != 1 && parts.size() != 3))
    throw InputError(
        fmt::format("--param \"{}\": expected NAME=INITIAL or NAME=INITIAL:LOWER:UPPER, e.g. "
                    "track.pad.kz=5e7:1e7:3e8",
                    spec));
  id::FitParameter p;
  p.name = spec.substr(0, eq);
  id::check_parameter_key(p.name);
  const std::string what = "--param " + p.name;
  p.initial = parse_number(parts[0], what);
  if (parts.size() == 3) {
    p.lower = parse_number(parts[1], what);
    p.upper = parse_number(parts[2], what);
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

// --prior NAME=MEAN:SIGMA (SIGMA of ln theta for a log-scaled parameter, else in theta's unit).
void parse_prior(const std::string& spec, std::vector<id::FitParameter>& params) {
  const auto eq = spec.find('=');
  const auto parts =
      eq == std::string::npos ? std::vector<std::string>{} : split(spec.substr(eq + 1), ':');
  if (parts.size() != 2)
    throw InputError(
        fmt::format("--prior \"{}\": expected NAME=MEAN:SIGMA, e.g. track.pad.kz=6e7:0.3", spec));
  const std::string name = spec.substr(0, eq);
  auto it =
      std::find_if(params.begin(), params.end(), [&](const auto& p) { return p.name == name; });
  if (it == params.end())
    throw InputError(
        fmt::format("--prior {}: not a fitted parameter (give it with --param)", name));
  const double mean = parse_number(parts[0], "--prior " + name);
  const double sigma = parse_number(parts[1], "--prior " + name);
  if (!(sigma > 0.0) || (it->log_scale && !(mean > 0.0)))
    throw InputError(fmt::format(
        "--prior {}: SIGMA must be > 0 (and MEAN > 0 for a log-scaled parameter)", name));
  it->prior_mean = mean;
  it->prior_sigma = it->log_scale ? sigma : sigma / std::abs(it->initial);
}

id::ResidualKind residual_kind(const std::string& s) {
  if (s == "time") return id::ResidualKind::kTime;
  if (s == "psd") return id::ResidualKind::kLogPsd;
  if (s == "third-octave") return id::ResidualKind::kThirdOctave;
  throw InputError(fmt::format("--residual {}: expected time, psd or third-octave", s));
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

// Every input check that needs no simulation.
void check_options(const Options& o) {
  if (o.channels.empty()) throw InputError("railflex identify: give at least one --channel");
  if (o.params.empty()) throw InputError("railflex identify: give at least one --param");
  if (o.measured.empty()) throw InputError("railflex identify: give at least one --measured");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0))
    throw InputError(fmt::format("--rtol {} and --atol {} must be > 0", o.rtol, o.atol));
  if (o.sigma_given && !(o.sigma > 0.0 && std::isfinite(o.sigma)))
    throw InputError(fmt::format("--sigma {}: the noise standard deviation must be > 0", o.sigma));
  if (!o.noise_floor.empty()) {
    (void)railflex::cli::parse_noise_level(o.noise_floor, "--noise-floor");
    if (o.residual == "time")
      throw InputError(
          "--noise-floor applies to spectral residuals (--residual psd or third-octave); a time "
          "series carries its noise in --sigma");
  }
  if (o.max_iterations < 1)
    throw InputError(fmt::format("--max-iterations {} must be >= 1", o.max_iterations));
  if (o.jobs < 1) throw InputError(fmt::format("--jobs {} must be >= 1", o.jobs));
  if (!(o.step_tolerance > 0.0))
    throw InputError(fmt::format("--step-tolerance {} must be > 0", o.step_tolerance));
  if (!std::isfinite(o.t_begin) || !std::isfinite(o.t_end))
    throw InputError(
        fmt::format("--t-begin {} / --t-end {}: expected finite times in s", o.t_begin, o.t_end));
  for (std::size_t i = 0; i < o.channels.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o.channels[i] == o.channels[j])
        throw InputError(fmt::format("--channel {} is given twice", o.channels[i]));
}

// The experiments: one per --measured FILE[;key=value...], its record read and checked.
std::vector<id::Experiment> read_experiments(const Options& o,
                                             const std::vector<id::FitParameter>& params) {
  std::vector<id::Experiment> out;
  for (const auto& m : o.measured) {
    const auto parts = split(m, ';');
    id::Experiment e;
    e.label = parts.at(0);
    e.channels = o.channels;
    e.spec.case_file = o.case_file;
    e.spec.sets = o.set;
    e.spec.sets.insert(e.spec.sets.end(), parts.begin() + 1, parts.end());
    for (const auto& p : params) e.spec.parameter_names.push_back(p.name);
    e.spec.rtol = o.rtol;
    e.spec.atol = o.atol;
    const auto series = railflex::io::read_measurement_csv(
        e.label, o.channels, std::max(o.t_begin, 1e-300), o.t_end > 0.0 ? o.t_end : 1e300);
    if (series.times.empty())
      throw InputError(fmt::format("{}: no samples in the chosen time range", e.label));
    for (std::size_t k = 0; k < o.channels.size(); ++k)
      for (std::size_t i = 0; i < series.times.size(); ++i)
        if (!std::isfinite(series.columns[k][i]))
          throw InputError(fmt::format("{}: channel {} at t = {} s: {} is not a finite value",
                                       e.label, o.channels[k], series.times[i],
                                       series.columns[k][i]));
    e.times = series.times;
    e.measured = series.columns;
    for (std::size_t k = 0; k < o.channels.size(); ++k) {
      // No --sigma: weight each channel by its RMS (relative errors); the uncertainties are
      // then the chi-square-scaled ones.
      const double s = o.sigma_given ? o.sigma : rms(e.measured[k]);
      if (!(s > 0.0))
        throw InputError(fmt::format("{}: channel {} is identically zero: give --sigma", e.label,
                                     o.channels[k]));
      e.sigma.push_back(s);
    }
    if (!o.noise_floor.empty()) {
      const auto floor = railflex::cli::parse_noise_level(o.noise_floor, "--noise-floor");
      for (const auto& ch : e.measured) e.noise_floor.push_back(floor.sigma(ch));
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::unique_ptr<id::JointResiduals> make_model(const std::vector<id::Experiment>& experiments,
                                               id::ResidualKind kind,
                                               const id::SpectralOptions& spectral,
                                               std::span<const double> theta, double tol_factor) {
  std::vector<std::unique_ptr<id::ExperimentResiduals>> parts;
  for (auto e : experiments) {
    *e.spec.rtol *= tol_factor;
    *e.spec.atol *= tol_factor;
    parts.push_back(std::make_unique<id::ExperimentResiduals>(std::move(e), kind, spectral, theta));
  }
  return std::make_unique<id::JointResiduals>(std::move(parts));
}

std::string seconds_text(double s) {
  if (!std::isfinite(s)) return "?";
  return s < 120 ? fmt::format("{:.0f} s", s) : fmt::format("{:.1f} min", s / 60);
}

// Measured against fitted at the estimate: fit_timeseries.csv or fit_spectra.csv. Returns the
// file name, or "" when the simulation failed.
std::string write_comparison(const Options& o, const id::JointResiduals& model,
                             id::ResidualKind kind, std::span<const double> theta) {
  const bool time = kind == id::ResidualKind::kTime;
  const std::string name = time ? "fit_timeseries.csv" : "fit_spectra.csv";
  railflex::io::AtomicFile f(fs::path(o.out) / name);
  std::vector<std::string> cols;
  if (time) {
    cols = {"experiment", "t"};
    for (const auto& ch : o.channels)
      cols.push_back(ch + "_measured"), cols.push_back(ch + "_fitted");
  } else {
    cols = {"experiment", "channel", "f_lo", "f_hi", "f_centre", "measured", "fitted", "sigma"};
  }
  railflex::io::write_csv_header(f.stream(), cols);
  f.stream().precision(17);
  for (std::size_t e = 0; e < model.parts().size(); ++e) {
    std::vector<id::ResidualRow> rows;
    try {
      rows = model.parts()[e]->rows(theta);
    } catch (const std::exception& err) {
      fmt::print(stderr, "identify: the simulation at the estimate failed ({}): no {}\n",
                 err.what(), name);
      return "";
    }
    if (time) {
      const std::size_t n = model.parts()[e]->experiment().times.size();
      std::vector<double> row(cols.size());
      for (std::size_t i = 0; i < n; ++i) {
        row[0] = static_cast<double>(e + 1);
        row[1] = rows[i].x;
        for (std::size_t k = 0; k < o.channels.size(); ++k)
          row[2 + 2 * k] = rows[k * n + i].measured, row[3 + 2 * k] = rows[k * n + i].fitted;
        railflex::io::write_csv_row(f.stream(), row);
      }
    } else {
      for (const auto& r : rows)
        f.stream() << e + 1 << ',' << o.channels[r.channel] << ',' << r.f_lo << ',' << r.f_hi << ','
                   << r.x << ',' << r.measured << ',' << r.fitted << ',' << r.sigma << '\n';
    }
  }
  f.commit();
  return name;
}

nlohmann::json solver_check_json(const id::SolverCheck& c, double rtol, double atol) {
  nlohmann::json j;
  j["done"] = c.done;
  j["rtol"] = rtol;
  j["atol"] = atol;
  if (!c.done) {
    j["failure"] = c.failure;
    return j;
  }
  j["cost"] = c.cost;
  j["cost_tight"] = c.cost_tight;
  j["gradient_tight_u"] = c.gradient_tight;
  j["shift"] = c.shift;
  j["shift_sigma"] = c.shift_sigma;
  j["max_shift_sigma"] = c.max_shift_sigma;
  j["threshold_sigma"] = c.threshold_sigma;
  j["warning"] = c.warning;
  return j;
}

int run(const Options& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  // Ceres' own log lines (glog warnings, e.g. from the covariance) are not for the user: the
  // fit's outcome is reported below and in fit.json.
  FLAGS_minloglevel = google::GLOG_ERROR;
  check_options(o);
  const auto kind = residual_kind(o.residual);
  std::vector<id::FitParameter> params;
  std::set<std::string> names;
  for (const auto& s : o.params) {
    params.push_back(parse_param(s));
    if (!names.insert(id::parameter_case_key(params.back().name)).second)
      throw InputError(
          fmt::format("--param {}: the same parameter is given twice", params.back().name));
  }
  for (const auto& s : o.priors) parse_prior(s, params);
  const auto experiments = read_experiments(o, params);
  id::SpectralOptions spectral;
  spectral.welch = {o.segment, o.overlap};
  spectral.f_min = o.f_min;
  spectral.f_max = o.f_max;
  spectral.band_hz = o.band_hz;
  spectral.model_scatter = o.model_scatter;
  std::vector<double> initial;
  for (const auto& p : params) initial.push_back(p.initial);
  const auto model = make_model(experiments, kind, spectral, initial, 1.0);  // checks the case

  std::size_t samples = 0;
  for (const auto& e : experiments) samples += e.times.size();
  fmt::print(stderr,
             "identify: {} parameters, {} runs x {} channels ({} samples), {} residuals ({}), "
             "rtol {:g} atol {:g}, {} jobs\n",
             params.size(), experiments.size(), o.channels.size(), samples, model->size(),
             id::residual_kind_name(kind), o.rtol, o.atol, o.jobs);
  id::FitOptions fo;
  fo.max_iterations = o.max_iterations;
  fo.jobs = o.jobs;
  fo.step_tolerance_sigma = o.step_tolerance;
  fo.sensitivities = o.sensitivities;
  // Spectral residuals carry their own noise model; time series need --sigma for it.
  fo.sigma_known = o.sigma_given || kind != id::ResidualKind::kTime;
  fo.progress = [](const id::FitProgress& p) {
    fmt::print(stderr,
               "identify: iteration {:2d}  cost {:.6g}  runs {}  step {} sigma  {}  ETA {}\n",
               p.iteration, p.cost, p.evaluations,
               std::isfinite(p.step_sigma) ? fmt::format("{:.3g}", p.step_sigma) : "?",
               seconds_text(p.elapsed_s), seconds_text(p.eta_s));
  };
  id::FitResult r;
  try {
    r = id::fit(params, *model, fo);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("railflex identify: {}", e.what()));
  }

  id::SolverCheck check;
  const double rt = o.rtol / 10, at = o.atol / 10;
  if (o.solver_check && r.covariance_ok) {
    fmt::print(stderr, "identify: solver-error check at rtol {:g} atol {:g}\n", rt, at);
    const auto tight = make_model(experiments, kind, spectral, r.estimate, 0.1);
    check = id::check_solver_error(params, r, *tight, fo);
  } else {
    check.failure = o.solver_check ? "no covariance at the estimate" : "not requested";
  }

  fs::create_directories(o.out);
  const std::string comparison = write_comparison(o, *model, kind, r.estimate);
  for (std::size_t e = 0; e < model->parts().size(); ++e)
    railflex::io::write_file_atomically(
        fs::path(o.out) / (e == 0 ? std::string("case.resolved.toml")
                                  : fmt::format("case.resolved.{}.toml", e + 1)),
        model->parts()[e]->simulator().resolved_case(r.estimate));

  const auto& sim0 = model->parts().front()->simulator();
  nlohmann::json j;
  j["case"] = o.case_file;
  j["measured"] = o.measured;
  j["channels"] = o.channels;
  j["set"] = o.set;
  j["residual"] = id::residual_kind_name(kind);
  if (kind != id::ResidualKind::kTime) {
    const auto& bands = model->parts().front()->bands();
    j["spectral"] = {{"window", "hann"},
                     {"segment_s", o.segment},
                     {"overlap", o.overlap},
                     {"f_min_hz", o.f_min},
                     {"f_max_hz", o.f_max},
                     {"band_hz", o.band_hz},
                     {"bands", bands.size()},
                     {"model_scatter", o.model_scatter},
                     {"band_dof_min", bands.empty() ? 0.0 : bands.front().dof}};
  }
  j["samples"] = samples;
  j["t_begin_s"] = experiments.front().times.front();
  j["t_end_s"] = experiments.front().times.back();
  j["sigma"] = o.sigma_given                     ? nlohmann::json(o.sigma)
               : kind == id::ResidualKind::kTime ? nlohmann::json("rms of each channel")
                                                 : nlohmann::json("chi-square model of the bands");
  if (!o.noise_floor.empty()) j["noise_floor"] = o.noise_floor;
  j["rtol"] = sim0.rtol();
  j["atol"] = sim0.atol();
  j["atol_velocity"] = sim0.atol_velocity();
  j["jobs"] = o.jobs;
  auto& jp = j["parameters"];
  for (std::size_t i = 0; i < params.size(); ++i) {
    nlohmann::json e;
    e["name"] = params[i].name;
    e["initial"] = params[i].initial;
    e["lower"] = params[i].lower;
    e["upper"] = params[i].upper;
    e["log_scale"] = params[i].log_scale;
    if (params[i].prior_mean)
      e["prior"] = {{"mean", *params[i].prior_mean}, {"sigma_u", params[i].prior_sigma}};
    e["estimate"] = r.estimate[i];
    // Uncertainty to quote: from the given sigma, else chi-square scaled.
    e["std_error"] = fo.sigma_known ? r.std_error[i] : r.std_error_scaled[i];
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
  j["identifiability"] = {{"singular_values", r.identifiability.singular_values},
                          {"condition_number", r.identifiability.condition_number},
                          {"weakest_combination_u", r.identifiability.weakest},
                          {"weakest_std_error", r.identifiability.weakest_std_error},
                          {"poorly_determined", r.identifiability.poorly_determined},
                          {"message", r.identifiability.message}};
  j["solver_check"] = solver_check_json(check, rt, at);
  j["initial_cost"] = r.initial_cost;
  j["final_cost"] = r.final_cost;
  j["reduced_chi2"] = r.reduced_chi2;
  j["num_residuals"] = r.num_residuals;
  j["num_prior_residuals"] = r.num_prior_residuals;
  j["iterations"] = r.iterations;
  auto& jh = j["cost_history"];
  jh = nlohmann::json::array();
  for (const auto& h : r.cost_history)
    jh.push_back({{"iteration", h.iteration},
                  {"cost", h.cost},
                  {"runs", h.evaluations},
                  {"elapsed_s", h.elapsed_s},
                  {"step_successful", h.step_successful}});
  j["simulations"] = r.simulations;
  j["jacobians"] = {{"sensitivities", r.jacobian_sensitivity},
                    {"central_differences", r.jacobian_differences}};
  std::string note;
  for (const auto& part : model->parts())
    if (note.empty()) note = part->simulator().sensitivity_note();
  j["sensitivity_note"] = note.empty() ? nlohmann::json(nullptr) : nlohmann::json(note);
  j["time_s"] = {{"sensitivity_runs", r.sensitivity_s}, {"plain_runs", r.plain_s}};
  j["failed_simulations"] = r.failed_simulations;
  j["fitted_simulation_failure"] = comparison.empty()
                                       ? nlohmann::json("the simulation at the estimate failed")
                                       : nlohmann::json(nullptr);
  // By kind ("integration:<flag>", "model", "input", ...), with the first message of each.
  auto& jf = j["failures"];
  jf = nlohmann::json::object();
  for (const auto& [k, f] : r.failures) jf[k] = {{"count", f.count}, {"message", f.message}};
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  auto& jv = j["versions"];
  for (const auto& [n, version] : railflex::io::library_versions()) jv[n] = version;
  railflex::io::write_file_atomically(fs::path(o.out) / "fit.json", j.dump(2) + "\n");

  fmt::print(
      "{} after {} iterations, {} simulations ({} failed), {:.1f} s; Jacobians: {} from "
      "sensitivities ({:.1f} s), {} by central differences (plain runs {:.1f} s)\n",
      r.converged ? "converged" : "NOT converged", r.iterations, r.simulations,
      r.failed_simulations, r.wall_s, r.jacobian_sensitivity, r.sensitivity_s,
      r.jacobian_differences, r.plain_s);
  if (!note.empty()) fmt::print("  sensitivities not used: {}\n", note);
  for (const auto& [k, f] : r.failures)
    fmt::print("  failed simulations, {}: {} (first: {})\n", k, f.count, f.message.substr(0, 200));
  for (std::size_t i = 0; i < params.size(); ++i) {
    const double se = fo.sigma_known ? r.std_error[i] : r.std_error_scaled[i];
    fmt::print("  {} = {:.6g} {}  (initial {:.6g})\n", params[i].name, r.estimate[i],
               std::isfinite(se) ? fmt::format("+- {:.3g}", se)
                                 : std::string("(standard error undetermined: the residuals do "
                                               "not constrain it)"),
               params[i].initial);
  }
  fmt::print("  reduced chi-square {:.4g} ({} residuals)\n", r.reduced_chi2, r.num_residuals);
  if (!r.identifiability.message.empty()) fmt::print("  {}\n", r.identifiability.message);
  if (check.done)
    fmt::print(
        "  solver-error check (rtol {:g}, atol {:g}): the estimate would shift by {:.3g} "
        "standard errors{}\n",
        rt, at, check.max_shift_sigma, check.warning ? "" : " (below 0.1: fine)");
  if (check.warning)
    fmt::print(stderr,
               "identify: WARNING: the integration error moves the estimate by {:.3g} standard "
               "errors (> {:g}): tighten --rtol/--atol and fit again\n",
               check.max_shift_sigma, check.threshold_sigma);
  fmt::print(
      "outputs in {}: fit.json, {}case.resolved.toml (figure: /usr/bin/python3 "
      "scripts/plot_identify.py {} {}/fit.png)\n",
      o.out, comparison.empty() ? "" : comparison + ", ", o.out, o.out);
  return r.converged ? 0 : 4;
}

const bool registered = railflex::cli::register_command(
    "identify", "Fit case parameters to measured records (time series or spectra, Ceres)",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<Options>();
      app.add_option("case", o->case_file, "Run case (TOML)")->required();
      app.add_option("--measured", o->measured,
                     "CSV: t, then channel columns; FILE;key=value;... adds overrides for this "
                     "run (repeatable: a joint fit)");
      app.add_option("--channel", o->channels, "Channel to fit (repeatable), e.g. ab1l_acc_z");
      app.add_option("--param", o->params,
                     "NAME=INITIAL[:LOWER:UPPER] (repeatable), e.g. track.pad.kz=5e7:1e7:3e8");
      app.add_option("--prior", o->priors,
                     "NAME=MEAN:SIGMA Gaussian prior (SIGMA of ln NAME when log-scaled)");
      app.add_option("--set", o->set, "Fixed override key=value (repeatable)");
      app.add_option("--residual", o->residual, "time | psd (log-PSD bands) | third-octave")
          ->default_val("time");
      app.add_option("--f-min", o->f_min, "Spectra: lowest frequency [Hz]")->default_val(20.0);
      app.add_option("--f-max", o->f_max, "Spectra: highest frequency [Hz]")->default_val(2000.0);
      app.add_option("--band-hz", o->band_hz, "psd: band width [Hz]")->default_val(20.0);
      app.add_option("--segment", o->segment, "Spectra: Welch segment [s]")->default_val(0.1);
      app.add_option("--overlap", o->overlap, "Spectra: Welch overlap [0, 1)")->default_val(0.5);
      app.add_option("--model-scatter", o->model_scatter,
                     "Spectra: the simulated spectrum scatters like the measured one")
          ->default_val(true);
      app.add_option("--t-begin", o->t_begin, "First measured time used [s]");
      app.add_option("--t-end", o->t_end, "Last measured time used [s] (default: all)");
      app.add_option("--noise-floor", o->noise_floor,
                     "Spectra: the record's white sensor noise, SIGMA in the channel's unit or R% "
                     "of each channel's RMS; its floor 2 SIGMA^2 / f_s is added to the simulated "
                     "PSD (default: none)");
      auto* sigma = app.add_option("--sigma", o->sigma,
                                   "Noise standard deviation of every channel (default: weight "
                                   "by RMS)");
      app.add_option("--rtol", o->rtol, "Relative tolerance of the simulations")->default_val(1e-7);
      app.add_option("--atol", o->atol, "Absolute tolerance of the simulations [m]")
          ->default_val(1e-10);
      app.add_option("--jobs", o->jobs, "Parallel simulations (central differences)")
          ->default_val(1);
      app.add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations")
          ->default_val(30);
      app.add_option("--step-tolerance", o->step_tolerance,
                     "Converged when the Gauss-Newton step is below this many standard errors")
          ->default_val(0.02);
      app.add_option("--sensitivities", o->sensitivities,
                     "Jacobians from IDAS forward sensitivities where they apply (time residuals, "
                     "no events)")
          ->default_val(false);
      app.add_option("--solver-check", o->solver_check,
                     "Re-evaluate at 10x tighter tolerances at the estimate")
          ->default_val(true);
      app.add_option("--out", o->out, "Output directory")->default_val("identify-out");
      return [o, sigma] {
        o->sigma_given = sigma->count() > 0;
        return run(*o);
      };
    });

}  // namespace
