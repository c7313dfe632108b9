#pragma once
// Work–precision studies: every solver at every setting against a tight-tolerance
// reference of one output channel, on common output times.
//
//   error_rms     = sqrt(mean (c - r)^2) / sqrt(mean r^2)            (relative to the RMS)
//   error_rms_dynamic = sqrt(mean (c - r)^2) / sqrt(mean (r - mean r)^2)  (to the dynamic part)
//   error_rms_abs = sqrt(mean (c - r)^2),   error_max = max |c - r|     (the channel's unit)
//
// A wheel force carries its static load: its error_rms is ~30x smaller than error_rms_dynamic.
// The reference is a tight-tolerance run, or a stored reference of `railflex reference`
// (study/reference_case.hpp) with its own error bar: a setting whose error is within the
// reference's is marked (`below_reference_error`), not ranked as more accurate than possible.
//
// (c: the run's channel, r: the reference's, at the same output times). CPU time
// (std::clock) covers the integration only, not the construction of the system. The
// reference is computed once per case and cached on disk as
// <cache_dir>/reference-<key>.csv, the key (reference_key()) a SHA-256 over the railflex
// version, the SHA-256 of the case text, the channel, the times and the reference settings:
// a changed case, data file (the resolved case carries their hashes) or version of railflex
// never reuses an older reference. Failed and unstable runs are kept as rows.

#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/integrator.hpp"

namespace railflex::study {

using solvers::IntegratorOptions;
using solvers::SolverStatistics;

struct CompareSpec {
  std::function<std::unique_ptr<model::DaeSystem>()> make_system;  // a fresh system per run
  // If set, used instead of make_system: a fresh system for the named integrator (e.g. the
  // coupled model wrapped in SemiExplicitSystem for the ODE and second-order methods).
  std::function<std::unique_ptr<model::DaeSystem>(const std::string& solver)> make_system_for;
  // Text that identifies the case for the cache: the resolved case (io::RunCase::resolved_toml,
  // which names every data file by its hash), or the built-in problem and its parameters.
  std::string case_text;
  // railflex version in the cache key; empty: this build's (io::library_versions()).
  std::string version;
  std::string channel;  // output name, with or without its " [unit]"
  double t_end = 0.0;
  std::vector<double> output_times;  // common output times (increasing, in (t0, t_end])
  std::vector<std::string> solvers;
  std::vector<double> tolerances;  // settings of adaptive solvers (rtol = atol = tol)
  std::vector<double> steps;       // settings of fixed-step solvers [s]
  std::string reference_solver = "ida";
  double reference_tol = 1e-10;
  // A stored reference instead (compare --reference FILE): its file's SHA-256 keys the
  // comparison (reference_key) and no reference run is made.
  std::string reference_file_sha256;
  // Adaptive settings: rtol = tol, atol = atol_ratio * tol (1: atol = rtol; coupled cases use
  // the case's solver.atol / solver.rtol, since their unknowns are ~1e-4 m).
  double atol_ratio = 1.0;
  // If not empty: per-unknown absolute tolerances atol_i = atol_scale[i] * tol (e.g. the
  // case's atol vector over its rtol: velocities get a larger atol than displacements).
  std::vector<double> atol_scale;
  IntegratorOptions base_options;  // everything else (linear solver, rho_inf, ...)
  // CPU budget of one run [s] (0: none): a run still going at an output time past it is
  // stopped and recorded as `failed` ("CPU budget exceeded"). Not applied to the reference.
  double max_cpu_s = 0.0;
  std::filesystem::path cache_dir;  // empty: no cache
  // Polled at every output and step: non-zero (a signal number) stops the current run, which
  // then throws StopRequested (the rows finished so far are kept by the caller).
  std::function<int()> stop_requested;
  // Progress of the reference run (a line every 2 s of wall time); null: silent.
  std::ostream* progress = nullptr;
};

// A run stopped by CompareSpec::stop_requested.
struct StopRequested : std::runtime_error {
  StopRequested(int s, const std::string& what) : std::runtime_error(what), signal(s) {}
  int signal;
};

struct Reference {
  std::vector<double> t, values;
  bool from_cache = false;
  std::filesystem::path file;  // cache file (if any), or the stored reference
  double cpu_s = 0.0;          // to compute it (0 when loaded)
  // The reference's own error estimate over the compared window, in the channel's unit (a
  // stored reference's total error bar); NaN: none (a tight-tolerance run states none).
  double error_rms = std::numeric_limits<double>::quiet_NaN();
  double error_max = std::numeric_limits<double>::quiet_NaN();
};

struct CompareRow {
  std::string solver;
  double setting = 0.0;
  std::string status;  // ok | unstable | failed
  double cpu_s = 0.0;
  long steps = 0, rhs_evals = 0, jac_evals = 0;
  double error_rms = 0.0, error_max = 0.0;  // NaN unless ok
  // sqrt(mean (c - r)^2) / sqrt(mean (r - mean r)^2): the error over the reference's
  // dynamic part (a wheel force has a large static mean). NaN unless ok.
  double error_rms_dynamic = 0.0;
  double error_rms_abs = 0.0;  // sqrt(mean (c - r)^2) [channel unit]; NaN unless ok
  // error_rms_abs within the reference's error bar (Reference::error_rms): the setting's error
  // cannot be resolved by this reference (false when the reference has no bar).
  bool below_reference_error = false;
  std::string message;  // why it failed
};

// Position of channel in system.output_names(); throws InputError listing the names.
std::size_t find_channel(const model::DaeSystem& system, const std::string& channel);
// Cache key of the reference: SHA-256 (hex) over the version, sha256(case_text), channel,
// t_end, output times and the reference's solver, tolerance and atol settings.
std::string reference_key(const CompareSpec& spec);
Reference compute_reference(const CompareSpec& spec);
// One run; never throws for solver failures (they become status rows).
CompareRow run_one(const CompareSpec& spec, const Reference& ref, const std::string& solver,
                   double setting);
// A stored reference of `railflex reference` (its reference.json, or the directory holding it)
// as the comparison's reference: spec.output_times become the reference's sample times within
// (t_from, spec.t_end] and the channel's values and error bar (total: time integration plus
// discretisation) are taken from the file. InputError if the channel is not in it or no sample
// lies in the window.
Reference load_stored_reference(CompareSpec& spec, const std::filesystem::path& file,
                                double t_from);

std::vector<CompareRow> run_compare(const CompareSpec& spec, const Reference& ref,
                                    const std::function<void(const CompareRow&)>& progress = {});
// compare.csv: solver,setting,status,cpu_s,steps,rhs_evals,jac_evals,error_rms,error_max,
// error_rms_dynamic,error_rms_abs,reference_error_rms,below_reference_error
void write_compare_csv(const std::filesystem::path& path, const std::vector<CompareRow>& rows,
                       double reference_error_rms = std::numeric_limits<double>::quiet_NaN());
// One row of compare.csv, with its newline.
std::string compare_csv_row(const CompareRow& row,
                            double reference_error_rms = std::numeric_limits<double>::quiet_NaN());
const std::string& compare_csv_header();
// The complete rows of a compare.csv (a torn last line, e.g. after kill -9, is dropped);
// empty if the file is absent or its header is not compare.csv's.
std::vector<CompareRow> read_compare_csv(const std::filesystem::path& path);

// compare.csv written row by row as the settings finish, so that an interrupted comparison
// keeps what it finished: `resume` keeps the rows of an earlier comparison with the same key
// (study::reference_key: same case, channel, output times and reference; stored beside it in
// compare.key) and run_compare_resumable() skips their settings.
class CompareCsv {
 public:
  CompareCsv(const std::filesystem::path& path, const std::string& key, bool resume,
             double reference_error_rms = std::numeric_limits<double>::quiet_NaN());
  const std::vector<CompareRow>& resumed() const { return resumed_; }
  // Appends one complete row and flushes it.
  void append(const CompareRow& row);

 private:
  std::filesystem::path path_;
  std::vector<CompareRow> resumed_;
  double reference_error_rms_;
};

// run_compare with the settings that have a row in `done` taken from it; each new row goes to
// `sink` as it finishes. Rows in the order of spec.solvers and their settings.
std::vector<CompareRow> run_compare_resumable(
    const CompareSpec& spec, const Reference& ref, const std::vector<CompareRow>& done,
    const std::function<void(const CompareRow&, bool resumed)>& sink);

}  // namespace railflex::study
