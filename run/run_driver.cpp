#include "run/run_driver.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/output_lock.hpp"
#include "io/run_info.hpp"
#include "model/common/errors.hpp"

namespace railflex::run {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

RunningStatistics::RunningStatistics(std::size_t channels)
    : max_(channels, -std::numeric_limits<double>::infinity()),
      min_(channels, std::numeric_limits<double>::infinity()),
      sum_(channels, 0.0),
      sum2_(channels, 0.0),
      n_(channels, 0) {}

void RunningStatistics::add(std::span<const double> values) {
  for (std::size_t i = 0; i < values.size() && i < n_.size(); ++i) {
    const double v = values[i];
    if (std::isnan(v)) continue;
    max_[i] = std::max(max_[i], v);
    min_[i] = std::min(min_[i], v);
    sum_[i] += v;
    sum2_[i] += v * v;
    ++n_[i];
  }
}

std::vector<ChannelStatistics> RunningStatistics::result() const {
  std::vector<ChannelStatistics> out(n_.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n_.size(); ++i) {
    auto& s = out[i];
    s.count = n_[i];
    if (n_[i] == 0) {
      s.max = s.min = s.mean = s.rms = nan;
      continue;
    }
    const double n = static_cast<double>(n_[i]);
    s.max = max_[i];
    s.min = min_[i];
    s.mean = sum_[i] / n;
    s.rms = std::sqrt(sum2_[i] / n);
  }
  return out;
}

double estimated_output_bytes(double samples, std::size_t channels) {
  return samples * 19.0 * static_cast<double>(channels + 1);
}

std::pair<std::string, std::string> split_channel_name(const std::string& name) {
  const auto open = name.rfind(" [");
  if (open == std::string::npos || name.back() != ']') return {name, ""};
  return {name.substr(0, open), name.substr(open + 2, name.size() - open - 3)};
}

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// JSON number, or null for NaN/inf (JSON has neither).
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json stats_json(const solvers::SolverStatistics& s) {
  return {{"steps", s.steps},
          {"residual_evals", s.residual_evals},
          {"fd_residual_evals", s.fd_residual_evals},
          {"jacobian_evals", s.jacobian_evals},
          {"linear_setups", s.linear_setups},
          {"nonlinear_iters", s.nonlinear_iters},
          {"error_test_fails", s.error_test_fails},
          {"nonlinear_conv_fails", s.nonlinear_conv_fails},
          {"root_evals", s.root_evals},
          {"events", s.events},
          {"symbolic_factorisations", s.symbolic_factorisations},
          {"last_step_s", num(s.last_step)},
          {"last_order", s.last_order},
          {"t_reached_s", num(s.t)},
          {"wall_s", num(s.wall_s)},
          {"cpu_s", num(s.cpu_s)},
          {"residual_s", num(s.residual_s)},
          {"jacobian_s", num(s.jacobian_s)},
          {"setup_s", num(s.setup_s)},
          {"solve_s", num(s.solve_s)}};
}

nlohmann::json case_json(const std::string& toml_text) {
  if (toml_text.empty()) return nullptr;
  try {
    const toml::table t = toml::parse(toml_text);
    std::ostringstream os;
    os << toml::json_formatter{t};
    return nlohmann::json::parse(os.str());
  } catch (const std::exception&) {
    return toml_text;  // keep it as text rather than lose it
  }
}

nlohmann::json model_json(const std::vector<ModelFigure>& figures) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& f : figures) {
    nlohmann::json* at = &m;
    std::size_t start = 0;
    for (std::size_t dot; (dot = f.name.find('.', start)) != std::string::npos; start = dot + 1)
      at = &(*at)[f.name.substr(start, dot - start)];
    (*at)[f.name.substr(start)] =
        f.integer ? nlohmann::json(static_cast<long long>(f.value)) : num(f.value);
  }
  return m;
}

nlohmann::json inputs_json(const std::vector<io::InputFile>& inputs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& in : inputs)
    a.push_back({{"role", in.role}, {"path", in.path.string()}, {"sha256", in.sha256}});
  return a;
}

nlohmann::json versions_json() {
  nlohmann::json v = nlohmann::json::object();
  for (const auto& [name, version] : io::library_versions()) v[name] = version;
  return v;
}

}  // namespace

RunReport run_simulation(model::DaeSystem& system, solvers::Integrator& integrator,
                         const DriverOptions& o) {
  if (!(o.sample_rate > 0.0))
    throw InputError(fmt::format("run.sample_rate must be > 0 Hz (got {})", o.sample_rate));
  const double t0 = system.initial_time();
  if (!(o.t_end > t0))
    throw InputError(
        fmt::format("run.t_end ({} s) must be after the initial time {} s", o.t_end, t0));
  if (o.transient < 0.0 || !(t0 + o.transient < o.t_end))
    throw InputError(
        fmt::format("run.transient ({} s) must be >= 0 and shorter than the simulated time ({} s)",
                    o.transient, o.t_end - t0));

  RunReport rep;
  rep.t0 = t0;
  rep.t_reached = t0;
  rep.solver_name = o.solver_name.empty() ? integrator.name() : o.solver_name;
  const auto names = system.output_names();
  for (const auto& n : names) rep.channels.push_back(split_channel_name(n).first);
  rep.units = system.output_units();
  const std::size_t nc = names.size();
  if (rep.units.size() != nc)
    throw std::logic_error(fmt::format("{} output units for {} channels", rep.units.size(), nc));

  // Size of the outputs before anything is allocated or written.
  const double samples_expected = std::floor((o.t_end - t0) * o.sample_rate * (1.0 + 1e-12)) + 1.0;
  const double bytes = estimated_output_bytes(samples_expected, nc);
  if (o.max_output_bytes > 0.0 && bytes > o.max_output_bytes)
    throw InputError(fmt::format(
        "the run would write about {:.3g} GB of time series ({:.4g} samples of {} channels at "
        "run.sample_rate = {} Hz over {} s), above the limit of {:.3g} GB: lower run.sample_rate "
        "or run.t_end, or raise the limit with --max-output BYTES (0: none)",
        bytes * 1e-9, samples_expected, nc, o.sample_rate, o.t_end - t0,
        o.max_output_bytes * 1e-9));
  // Kept in memory: the output times and the post-transient samples of the spectrum channels.
  const double memory =
      samples_expected * 8.0 * (1.0 + static_cast<double>(o.spectrum_channels.size()));
  if (memory > 8e9)
    throw InputError(fmt::format(
        "the run would keep about {:.3g} GB in memory for {:.4g} output samples (output times "
        "and spectra), above the limit of 8 GB: lower run.sample_rate or run.t_end",
        memory * 1e-9, samples_expected));

  // DIR holds one run's files at a time: locked for the whole run, earlier results removed
  // (the completion markers first), this run's files staged in DIR/incomplete and moved in
  // together at the end.
  io::prepare_output_dir(o.out_dir, "--out");
  io::OutputLock lock(o.out_dir, "run.lock", "run");
  for (const char* f : {"summary.json", "failure.json", "timeseries.csv", "timeseries.csv.partial",
                        "case.resolved.toml"}) {
    io::check_output_file(o.out_dir / f, "output file");
    fs::remove(o.out_dir / f);
  }
  const fs::path staging = o.out_dir / "incomplete";
  if (fs::is_symlink(staging) || (fs::exists(staging) && !fs::is_directory(staging)))
    throw InputError(
        fmt::format("'{}' is not a directory of railflex run: remove it", staging.string()));
  fs::remove_all(staging);
  fs::create_directory(staging);
  if (!o.resolved_case_toml.empty())
    io::write_file_atomically(staging / "case.resolved.toml", o.resolved_case_toml);

  // Output times t0 + k / fs (k integer: no accumulated round-off), up to t_end.
  const double dt = 1.0 / o.sample_rate;
  solvers::SolveRequest req;
  req.t_end = o.t_end;
  req.output_times.reserve(static_cast<std::size_t>(samples_expected));
  for (long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    if (t > o.t_end * (1.0 + 1e-12)) break;
    req.output_times.push_back(std::min(t, o.t_end));
  }
  req.observe_steps = true;  // to count steps for the progress line, and to poll stop_requested

  // Spectrum channels: indices and their post-transient samples.
  std::vector<std::size_t> spec_idx;
  for (const auto& c : o.spectrum_channels)
    for (std::size_t i = 0; i < nc; ++i)
      if (rep.channels[i] == c) spec_idx.push_back(i);
  std::vector<std::vector<double>> spec(spec_idx.size());

  const fs::path partial = staging / "timeseries.csv.partial";
  std::ofstream out(partial, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out) throw io::OutputError(fmt::format("cannot create '{}'", partial.string()));
  out << std::setprecision(12);
  {
    std::vector<std::string> header{"t"};
    header.insert(header.end(), rep.channels.begin(), rep.channels.end());
    io::write_csv_header(out, header);
  }

  io::CsvRowBuffer rows(out);
  RunningStatistics running(nc);
  std::vector<double> channels(nc), row(nc + 1),
      initial(nc, std::numeric_limits<double>::quiet_NaN());
  std::size_t next_out = 0;
  long steps = 0;
  const auto wall0 = Clock::now();
  auto last_flush = wall0, last_progress = wall0;
  int calls_since_clock = 0;
  const double t_stat = t0 + o.transient * (1.0 - 1e-12);

  auto progress_line = [&](double t, bool final_line) {
    if (!o.progress) return;
    const double wall = seconds_since(wall0);
    const double frac = (t - t0) / (o.t_end - t0);
    const std::string eta =
        frac > 0.0 && !final_line ? fmt::format("{:.0f} s", wall * (1.0 - frac) / frac) : "-";
    *o.progress << fmt::format("\rrun: t = {:.4f} / {:.4f} s  steps {}  wall {:.1f} s  ETA {}   ",
                               t, o.t_end, steps, wall, eta)
                << (final_line ? "\n" : "") << std::flush;
  };

  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    const bool is_output = next_out < req.output_times.size() && t == req.output_times[next_out];
    if (!is_output) {
      ++steps;
    } else {
      ++next_out;
      system.outputs(t, y, yp, channels);
      if (rep.samples == 0) initial = channels;
      row[0] = t;
      std::copy(channels.begin(), channels.end(), row.begin() + 1);
      rows.add(row);
      if (o.on_sample) o.on_sample(t, channels);
      ++rep.samples;
      rep.t_reached = t;
      if (t >= t_stat) {
        running.add(channels);
        for (std::size_t j = 0; j < spec_idx.size(); ++j) spec[j].push_back(channels[spec_idx[j]]);
      }
    }
    if (o.stop_requested) {
      if (const int sig = o.stop_requested(); sig != 0) {
        rep.interrupted_by = sig;
        return false;
      }
    }
    // The clock every 64 calls only: reading it may be a system call (~1.5 us on virtual
    // machines without a vDSO clock), and the observer runs at every step and sample.
    if (++calls_since_clock < 64) return true;
    calls_since_clock = 0;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_flush).count() >= o.flush_interval_s) {
      rows.flush();
      out.flush();
      last_flush = now;
    }
    if (std::chrono::duration<double>(now - last_progress).count() >= o.progress_interval_s) {
      progress_line(t, false);
      last_progress = now;
    }
    return true;
  };

  auto finish_stats = [&] {
    rep.channel_stats = running.result();
    for (std::size_t i = 0; i < nc; ++i) rep.channel_stats[i].initial = initial[i];
  };
  auto channels_json = [&] {
    nlohmann::json ch = nlohmann::json::object();
    for (std::size_t i = 0; i < nc; ++i) {
      const auto& s = rep.channel_stats[i];
      ch[rep.channels[i]] = {{"unit", rep.units[i]}, {"max", num(s.max)},
                             {"min", num(s.min)},    {"mean", num(s.mean)},
                             {"rms", num(s.rms)},    {"initial", num(s.initial)},
                             {"samples", s.count}};
    }
    return ch;
  };

  try {
    auto result = integrator.solve(system, req);
    rep.stats = result.stats;
    rep.ok = rep.interrupted_by == 0;
    if (rep.interrupted_by != 0) {
      rep.failure =
          fmt::format("interrupted by {} at t = {} s", strsignal(rep.interrupted_by), result.t);
      rep.failure_flag = "interrupted";
    }
  } catch (const InputError&) {
    throw;
  } catch (const solvers::IntegrationError& e) {
    rep.failure = e.what();
    rep.failure_flag = e.flag();
    rep.stats = e.stats();
    rep.worst = e.worst_component();
  } catch (const std::exception& e) {
    rep.failure = e.what();
    rep.failure_flag = "model_error";
  }
  rep.wall_s = seconds_since(wall0);
  progress_line(rep.t_reached, true);
  finish_stats();

  nlohmann::json summary;
  summary["format"] = "railflex-run-summary";
  summary["format_version"] = 1;
  summary["simulated_time_s"] = rep.t_reached - t0;
  summary["t0_s"] = t0;
  summary["t_end_s"] = o.t_end;
  summary["wall_time_s"] = rep.wall_s;
  summary["transient_s"] = o.transient;
  summary["sample_rate_hz"] = o.sample_rate;
  summary["samples"] = rep.samples;
  summary["solver"] = {{"name", rep.solver_name}, {"statistics", stats_json(rep.stats)}};
  summary["versions"] = versions_json();
  {
    try {
      summary["model"] = model_json(system.model_figures());
    } catch (const std::exception& e) {
      summary["model"] = {{"error", e.what()}};
    }
  }
  summary["inputs"] = inputs_json(o.inputs);

  rows.flush();
  out.flush();
  const bool written = static_cast<bool>(out);
  out.close();
  if (!written)
    throw io::OutputError(
        fmt::format("writing '{}' failed (disk full or I/O error)", partial.string()));
  // This run's files from the staging directory into DIR, the marker of the outcome last.
  auto move_in = [&](const fs::path& from, const fs::path& to) {
    if (fs::exists(from)) io::rename_checked(from, to);
  };
  move_in(staging / "case.resolved.toml", o.out_dir / "case.resolved.toml");

  if (!rep.ok) {
    move_in(partial, o.out_dir / "timeseries.csv.partial");
    nlohmann::json f = summary;
    f["format"] = "railflex-run-failure";
    f["status"] = rep.interrupted_by != 0 ? "interrupted" : "solver_failure";
    if (rep.interrupted_by != 0) f["signal"] = sigabbrev_np(rep.interrupted_by);
    f["failure"] = {{"t_s", num(rep.stats.t != 0.0 ? rep.stats.t : rep.t_reached)},
                    {"flag", rep.failure_flag},
                    {"message", rep.failure},
                    {"last_output_t_s", rep.t_reached},
                    {"partial_timeseries", "timeseries.csv.partial"}};
    if (rep.worst.index >= 0)
      f["failure"]["largest_error_component"] = {
          {"index", rep.worst.index},
          {"name", rep.worst.name},
          {"error_weight", num(rep.worst.weight)},
          {"estimated_local_error", num(rep.worst.local_error)},
          {"basis", rep.worst.basis}};
    f["channels_so_far"] = channels_json();
    f["case"] = case_json(o.resolved_case_toml);
    io::write_file_atomically(o.out_dir / "failure.json", f.dump(2) + "\n");
    fs::remove_all(staging);
    return rep;
  }

  move_in(partial, o.out_dir / "timeseries.csv");
  if (!spec_idx.empty() && spec[0].size() >= 8) {
    for (std::size_t j = 0; j < spec_idx.size(); ++j) {
      const auto s = amplitude_spectrum(spec[j], o.sample_rate);
      rep.spectral_resolution = s.resolution;
      // Peaks above 2 bins (below: the window's DC leakage) and 3 bins apart (Hann main lobe ±2
      // bins).
      auto peaks = dominant_peaks(s, o.peak_count, 2.0 * s.resolution, 3.0 * s.resolution);
      // Peaks below 1e-9 of the channel's magnitude are round-off, not dynamics.
      const auto& st = rep.channel_stats[spec_idx[j]];
      const double floor = 1e-9 * std::max(std::abs(st.max), std::abs(st.min));
      std::erase_if(peaks, [&](const SpectralPeak& p) { return p.amplitude <= floor; });
      rep.peaks.push_back({rep.channels[spec_idx[j]], std::move(peaks)});
    }
  }
  summary["channels"] = channels_json();
  nlohmann::json pk = nlohmann::json::object();
  for (const auto& p : rep.peaks) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& q : p.peaks)
      a.push_back({{"frequency_hz", q.frequency}, {"amplitude", q.amplitude}});
    pk[p.channel] = a;
  }
  summary["spectral_peaks"] = pk;
  summary["spectral_resolution_hz"] = rep.spectral_resolution;
  summary["case"] = case_json(o.resolved_case_toml);
  summary["status"] = "ok";
  io::write_file_atomically(o.out_dir / "summary.json", summary.dump(2) + "\n");
  fs::remove_all(staging);
  return rep;
}

}  // namespace railflex::run
