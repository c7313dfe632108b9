#include "study/work_precision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/run_info.hpp"
#include "io/sha256.hpp"
#include "model/common/errors.hpp"
#include "solvers/integrator_factory.hpp"
#include "study/reference_case.hpp"

namespace railflex::study {

using solvers::IntegrationError;
using solvers::Integrator;
using solvers::make_integrator;
using solvers::SolveRequest;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::string strip_unit(const std::string& s) {
  const auto p = s.find(" [");
  return p == std::string::npos ? s : s.substr(0, p);
}

// Runs one solver, sampling the channel at the output times.
struct Run {
  std::vector<double> values;
  SolverStatistics stats;
};
std::unique_ptr<model::DaeSystem> build(const CompareSpec& spec, const std::string& solver) {
  return spec.make_system_for ? spec.make_system_for(solver) : spec.make_system();
}

// Integrates a built system; cpu_s is the CPU time of the solve alone.
// The channel values sampled so far stay in `run` if the solve throws. `label`: the progress
// line's name of the run (empty: none).
void sample(const CompareSpec& spec, std::unique_ptr<model::DaeSystem> system,
            Integrator& integrator, double& cpu_s, Run& run, double budget_s = 0.0,
            const std::string& label = {}) {
  const std::size_t c = find_channel(*system, spec.channel);
  std::vector<double> out(system->output_names().size());
  run.values.clear();
  run.values.reserve(spec.output_times.size());
  SolveRequest req;
  req.t_end = spec.t_end;
  req.output_times = spec.output_times;
  for (double& t : req.output_times) t = std::min(t, spec.t_end);  // round-off at the end
  req.observe_steps = static_cast<bool>(spec.stop_requested) || (spec.progress && !label.empty());
  const double c0 = cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_line = wall0;
  int stopped_by = 0;
  std::size_t next_out = 0;
  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    if (spec.stop_requested && (stopped_by = spec.stop_requested()) != 0) return false;
    if (spec.progress && !label.empty()) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_line).count() >= 2.0) {
        *spec.progress << fmt::format("{}: t = {:.6g} / {:.6g} s, wall {:.0f} s\n", label, t,
                                      spec.t_end,
                                      std::chrono::duration<double>(now - wall0).count())
                       << std::flush;
        last_line = now;
      }
    }
    const bool is_output = next_out < req.output_times.size() && t == req.output_times[next_out];
    if (!is_output) return true;  // an internal step (observe_steps)
    ++next_out;
    system->outputs(t, y, yp, out);
    run.values.push_back(out[c]);
    return !(budget_s > 0.0 && cpu_seconds() - c0 > budget_s);
  };
  try {
    run.stats = integrator.solve(*system, req).stats;
  } catch (...) {
    cpu_s = cpu_seconds() - c0;
    throw;
  }
  cpu_s = cpu_seconds() - c0;
  if (stopped_by != 0)
    throw StopRequested(stopped_by,
                        fmt::format("interrupted by {} during {}", strsignal(stopped_by),
                                    label.empty() ? "a run" : label));
}

// A fixed-step explicit run that failed in the model after its channel had already left the
// reference by more than the reference's whole range (max - min) diverged: beyond its
// stability limit the state grows until the model (e.g. the nested contact solve) fails,
// often before the divergence test of the integrator fires.
bool diverged_before_failure(const std::string& solver, const std::vector<double>& partial,
                             const Reference& ref, std::string& why) {
  const auto traits = make_integrator(solver)->traits();
  if (traits.adaptive || !traits.needs_explicit_form || partial.empty()) return false;
  double lo = ref.values.front(), hi = lo, dev = 0.0;
  for (double r : ref.values) lo = std::min(lo, r), hi = std::max(hi, r);
  for (std::size_t k = 0; k < partial.size() && k < ref.values.size(); ++k) {
    const double d = std::abs(partial[k] - ref.values[k]);
    if (!std::isfinite(d)) return true;
    dev = std::max(dev, d);
  }
  why = fmt::format(
      "diverged: the channel was off the reference by up to {:.3g}, more than the reference's "
      "range {:.3g}, before the failure; ",
      dev, hi - lo);
  return dev > hi - lo;
}

bool is_fixed_step(const std::string& solver) {
  return !make_integrator(solver)->traits().adaptive;
}

}  // namespace

std::size_t find_channel(const model::DaeSystem& system, const std::string& channel) {
  const auto names = system.output_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == channel || strip_unit(names[i]) == channel) return i;
  std::vector<std::string> bare;
  for (const auto& n : names) bare.push_back(strip_unit(n));
  throw InputError(fmt::format("option --channel: unknown channel '{}': expected one of {}",
                               channel, fmt::join(bare, ", ")));
}

std::string reference_key(const CompareSpec& spec) {
  std::string version = spec.version;
  if (version.empty())
    for (const auto& [name, v] : io::library_versions())
      if (name == "railflex") version = v;
  std::ostringstream key;
  key.precision(17);
  key << "railflex " << version << "|case sha256 " << io::sha256_hex(spec.case_text) << '|'
      << spec.channel << '|' << spec.t_end << '|' << spec.output_times.size();
  for (double t : spec.output_times) key << ',' << t;
  if (!spec.reference_file_sha256.empty())
    key << "|stored reference " << spec.reference_file_sha256;
  else
    key << '|' << spec.reference_solver << '|' << spec.reference_tol << '|' << spec.atol_ratio;
  key << "|atol";
  for (double a : spec.atol_scale) key << ',' << a;
  return io::sha256_hex(key.str());
}

Reference compute_reference(const CompareSpec& spec) {
  Reference ref;
  ref.t = spec.output_times;
  if (!spec.cache_dir.empty()) {
    ref.file = spec.cache_dir / fmt::format("reference-{}.csv", reference_key(spec));
    std::ifstream in(ref.file);
    if (in) {
      std::string line;
      std::getline(in, line);  // header
      std::vector<double> v;
      double t, x;
      char comma;
      while (in >> t >> comma >> x) v.push_back(x);
      if (v.size() == spec.output_times.size()) {
        ref.values = std::move(v);
        ref.from_cache = true;
        return ref;
      }
    }
  }
  IntegratorOptions o = spec.base_options;
  o.rtol = spec.reference_tol;
  o.atol = spec.atol_ratio * spec.reference_tol;
  o.atol_vector.clear();
  for (double a : spec.atol_scale) o.atol_vector.push_back(a * spec.reference_tol);
  o.fixed_step = spec.reference_tol;  // a fixed-step reference takes the value as its step
  auto integrator = make_integrator(spec.reference_solver, o);
  Run run;
  try {
    sample(spec, build(spec, spec.reference_solver), *integrator, ref.cpu_s, run, 0.0,
           fmt::format("reference ({} at {:g})", spec.reference_solver, spec.reference_tol));
  } catch (const IntegrationError& e) {
    throw ModelError(fmt::format("the reference run ({} at {:g}) failed: {}", spec.reference_solver,
                                 spec.reference_tol, e.what()));
  }
  if (run.values.size() != spec.output_times.size())
    throw ModelError("the reference run stopped before the last output time");
  ref.values = std::move(run.values);
  if (!ref.file.empty()) {
    std::filesystem::create_directories(spec.cache_dir);
    std::ostringstream s;
    s.precision(17);
    s << "t,value\n";
    for (std::size_t k = 0; k < ref.t.size(); ++k) s << ref.t[k] << ',' << ref.values[k] << '\n';
    io::write_file_atomically(ref.file, s.str());
  }
  return ref;
}

CompareRow run_one(const CompareSpec& spec, const Reference& ref, const std::string& solver,
                   double setting) {
  CompareRow row;
  row.solver = solver;
  row.setting = setting;
  row.error_rms = row.error_max = row.error_rms_dynamic = row.error_rms_abs = kNaN;
  IntegratorOptions o = spec.base_options;
  o.rtol = setting;
  o.atol = spec.atol_ratio * setting;
  o.atol_vector.clear();
  for (double a : spec.atol_scale) o.atol_vector.push_back(a * setting);
  o.fixed_step = setting;
  Run run;
  std::string why;
  try {
    auto integrator = make_integrator(solver, o);
    auto system = build(spec, solver);
    sample(spec, std::move(system), *integrator, row.cpu_s, run, spec.max_cpu_s,
           fmt::format("{} at {:g}", solver, setting));
    row.steps = run.stats.steps;
    row.rhs_evals = run.stats.residual_evals + run.stats.fd_residual_evals;
    row.jac_evals = run.stats.jacobian_evals;
    if (run.values.size() != ref.values.size()) {
      row.status = "failed";
      row.message = spec.max_cpu_s > 0.0 && row.cpu_s > spec.max_cpu_s
                        ? fmt::format("CPU budget of {:g} s exceeded at output {} of {}",
                                      spec.max_cpu_s, run.values.size(), ref.values.size())
                        : "stopped before the last output time";
      return row;
    }
    double num = 0.0, den = 0.0, mx = 0.0, mean = 0.0, var = 0.0;
    for (std::size_t k = 0; k < ref.values.size(); ++k) {
      const double d = run.values[k] - ref.values[k];
      num += d * d;
      den += ref.values[k] * ref.values[k];
      mx = std::max(mx, std::abs(d));
      mean += ref.values[k];
    }
    mean /= static_cast<double>(ref.values.size());
    for (double r : ref.values) var += (r - mean) * (r - mean);
    if (!std::isfinite(num)) {
      row.status = "unstable";
      row.message = "non-finite output";
      return row;
    }
    row.status = "ok";
    row.error_rms = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
    row.error_max = mx;
    row.error_rms_dynamic = var > 0 ? std::sqrt(num / var) : kNaN;
    row.error_rms_abs = std::sqrt(num / static_cast<double>(ref.values.size()));
    row.below_reference_error = std::isfinite(ref.error_rms) && row.error_rms_abs <= ref.error_rms;
  } catch (const IntegrationError& e) {
    row.status = e.flag() == solvers::kUnstableFlag ? "unstable" : "failed";
    row.steps = e.stats().steps;
    row.rhs_evals = e.stats().residual_evals + e.stats().fd_residual_evals;
    row.jac_evals = e.stats().jacobian_evals;
    row.message = e.what();
    if (row.status == "failed" && diverged_before_failure(solver, run.values, ref, why)) {
      row.status = "unstable";
      row.message = why + row.message;
    }
  } catch (const std::invalid_argument& e) {  // the method does not apply to the model
    row.status = "failed";
    row.message = e.what();
  } catch (const ModelError& e) {
    row.status = diverged_before_failure(solver, run.values, ref, why) ? "unstable" : "failed";
    row.message = (row.status == "unstable" ? why : std::string()) + e.what();
  }
  return row;
}

Reference load_stored_reference(CompareSpec& spec, const std::filesystem::path& file,
                                double t_from) {
  const auto json_file =
      std::filesystem::is_directory(file) ? file / "reference.json" : std::filesystem::path(file);
  const StoredReference stored = read_reference(json_file);
  std::size_t c = 0;
  while (c < stored.samples.channels.size() &&
         strip_unit(stored.samples.channels[c]) != strip_unit(spec.channel))
    ++c;
  if (c == stored.samples.channels.size())
    throw InputError(fmt::format("option --reference: {} has no channel '{}': it holds {}",
                                 json_file.string(), spec.channel,
                                 fmt::join(stored.samples.channels, ", ")));
  Reference ref;
  ref.file = json_file;
  spec.output_times.clear();
  // Sample times within (t_from, t_end], to the reference's round-off of the time grid.
  const double eps = 1e-9 * std::max(1.0, std::abs(spec.t_end));
  for (std::size_t k = 0; k < stored.samples.t.size(); ++k) {
    const double t = stored.samples.t[k];
    if (t <= t_from + eps || t > spec.t_end + eps) continue;
    spec.output_times.push_back(std::min(t, spec.t_end));
    ref.values.push_back(stored.samples.values[c][k]);
  }
  if (ref.values.size() < 2)
    throw InputError(fmt::format(
        "option --reference: {} has fewer than 2 samples in ({:g}, {:g}] s (its samples span "
        "{:g} .. {:g} s): compare a run of the case the reference was made for",
        json_file.string(), t_from, spec.t_end,
        stored.samples.t.empty() ? 0.0 : stored.samples.t.front(),
        stored.samples.t.empty() ? 0.0 : stored.samples.t.back()));
  ref.t = spec.output_times;
  ref.error_rms = std::isfinite(stored.errors[c].total_rms) ? stored.errors[c].total_rms : kNaN;
  ref.error_max = std::isfinite(stored.errors[c].total_max) ? stored.errors[c].total_max : kNaN;
  // The key covers both files: the error bars (reference.json) and the samples (reference.csv).
  std::string text;
  for (const auto& f : {json_file, json_file.parent_path() / "reference.csv"}) {
    std::ifstream in(f, std::ios::binary);
    text.append((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  spec.reference_file_sha256 = io::sha256_hex(text);
  return ref;
}

std::vector<CompareRow> run_compare(const CompareSpec& spec, const Reference& ref,
                                    const std::function<void(const CompareRow&)>& progress) {
  return run_compare_resumable(spec, ref, {}, [&](const CompareRow& r, bool) {
    if (progress) progress(r);
  });
}

const std::string& compare_csv_header() {
  static const std::string h =
      "solver,setting,status,cpu_s,steps,rhs_evals,jac_evals,error_rms,error_max,"
      "error_rms_dynamic,error_rms_abs,reference_error_rms,below_reference_error\n";
  return h;
}

std::string compare_csv_row(const CompareRow& r, double reference_error_rms) {
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6e}", v) : std::string(); };
  return fmt::format("{},{:g},{},{:.6f},{},{},{},{},{},{},{},{},{}\n", r.solver, r.setting,
                     r.status, r.cpu_s, r.steps, r.rhs_evals, r.jac_evals, num(r.error_rms),
                     num(r.error_max), num(r.error_rms_dynamic), num(r.error_rms_abs),
                     num(reference_error_rms), r.below_reference_error ? 1 : 0);
}

void write_compare_csv(const std::filesystem::path& path, const std::vector<CompareRow>& rows,
                       double reference_error_rms) {
  std::string s = compare_csv_header();
  for (const auto& r : rows) s += compare_csv_row(r, reference_error_rms);
  io::write_file_atomically(path, s, "compare.csv");
}

std::vector<CompareRow> read_compare_csv(const std::filesystem::path& path) {
  std::vector<CompareRow> rows;
  std::ifstream in(path, std::ios::binary);
  if (!in) return rows;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.rfind(compare_csv_header(), 0) != 0) return rows;
  std::size_t at = compare_csv_header().size();
  auto number = [](const std::string& f) {
    if (f.empty()) return kNaN;
    std::size_t used = 0;
    const double v = std::stod(f, &used);
    if (used != f.size()) throw std::invalid_argument(f);
    return v;
  };
  while (at < text.size()) {
    const auto nl = text.find('\n', at);
    if (nl == std::string::npos) break;  // torn last line
    std::vector<std::string> f;
    std::stringstream line(text.substr(at, nl - at));
    for (std::string item; std::getline(line, item, ',');) f.push_back(item);
    if (text[nl - 1] == ',') f.emplace_back();
    at = nl + 1;
    if (f.size() != 13) continue;
    try {
      CompareRow r;
      r.solver = f[0];
      r.setting = number(f[1]);
      r.status = f[2];
      r.cpu_s = number(f[3]);
      r.steps = std::stol(f[4]);
      r.rhs_evals = std::stol(f[5]);
      r.jac_evals = std::stol(f[6]);
      r.error_rms = number(f[7]);
      r.error_max = number(f[8]);
      r.error_rms_dynamic = number(f[9]);
      r.error_rms_abs = number(f[10]);
      r.below_reference_error = f[12] == "1";
      r.message = "(from an earlier comparison in the same directory)";
      rows.push_back(r);
    } catch (const std::exception&) {
      // not a row of ours: skipped
    }
  }
  return rows;
}

CompareCsv::CompareCsv(const std::filesystem::path& path, const std::string& key, bool resume,
                       double reference_error_rms)
    : path_(path), reference_error_rms_(reference_error_rms) {
  const auto key_file = path.parent_path() / "compare.key";
  std::string old_key;
  if (std::ifstream k(key_file); k) std::getline(k, old_key);
  if (resume && old_key == key) resumed_ = read_compare_csv(path);
  io::write_file_atomically(key_file, key + "\n", "compare.key");
  // Start the file again with the resumed rows only (a torn line dropped).
  write_compare_csv(path, resumed_, reference_error_rms_);
}

void CompareCsv::append(const CompareRow& row) {
  io::check_output_file(path_, "compare.csv");
  std::ofstream out(path_, std::ios::app | std::ios::binary);
  const std::string line = compare_csv_row(row, reference_error_rms_);
  out.write(line.data(), static_cast<std::streamsize>(line.size()));
  out.flush();
  if (!out) throw io::OutputError(fmt::format("appending to '{}' failed", path_.string()));
}

std::vector<CompareRow> run_compare_resumable(
    const CompareSpec& spec, const Reference& ref, const std::vector<CompareRow>& done,
    const std::function<void(const CompareRow&, bool resumed)>& sink) {
  std::vector<CompareRow> rows;
  for (const auto& solver : spec.solvers) {
    const auto& settings = is_fixed_step(solver) ? spec.steps : spec.tolerances;
    for (double s : settings) {
      const auto old = std::find_if(done.begin(), done.end(), [&](const CompareRow& r) {
        return r.solver == solver && fmt::format("{:g}", r.setting) == fmt::format("{:g}", s);
      });
      const bool resumed = old != done.end();
      rows.push_back(resumed ? *old : run_one(spec, ref, solver, s));
      if (sink) sink(rows.back(), resumed);
    }
  }
  return rows;
}

}  // namespace railflex::study
