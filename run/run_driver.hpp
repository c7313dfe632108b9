#pragma once
// The simulation driver behind `railflex run`, generic over model::DaeSystem and
// solvers::Integrator: samples the system's output channels at a fixed rate,
// streams them to DIR/incomplete/timeseries.csv.partial, keeps per-channel statistics
// over the non-transient part, computes spectra of chosen channels and, at the end,
// moves the run's files into DIR together (timeseries.csv, case.resolved.toml, then
// summary.json last); on a solver failure or an interrupt it keeps the partial time
// histories (DIR/timeseries.csv.partial) and writes DIR/failure.json. DIR is locked
// (DIR/run.lock) for the whole run. docs/run.md.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "io/input_file.hpp"
#include "run/spectrum.hpp"
#include "solvers/integrator.hpp"

namespace railflex::run {

// Max, min, mean and RMS of a sampled channel (sample statistics: mean = sum x_i / n,
// rms = sqrt(sum x_i^2 / n); NaN samples, e.g. "no contact", are skipped).
struct ChannelStatistics {
  double max = 0.0, min = 0.0, mean = 0.0, rms = 0.0;
  double initial = 0.0;  // value at the first sample of the run (t0, transient included)
  long count = 0;        // samples in the statistics
};

class RunningStatistics {
 public:
  explicit RunningStatistics(std::size_t channels = 0);
  void add(std::span<const double> values);
  std::vector<ChannelStatistics> result() const;

 private:
  std::vector<double> max_, min_, sum_, sum2_;
  std::vector<long> n_;
};

using ModelFigure = model::ModelFigure;  // summary.json "model" (DaeSystem::model_figures())

struct DriverOptions {
  std::filesystem::path out_dir;
  double t_end = 0.0;        // s, absolute end time
  double sample_rate = 0.0;  // Hz, output sampling of the channels
  double transient = 0.0;    // s after initial_time() excluded from statistics and spectra
  std::string solver_name;   // for summary.json (default: integrator.name())
  // Written to DIR/case.resolved.toml before the solve and copied, as JSON, into summary.json.
  std::string resolved_case_toml;
  std::vector<io::InputFile> inputs;  // summary.json "inputs": files the case read, with sha256
  std::vector<std::string> spectrum_channels;  // channel names whose peaks are reported
  std::size_t peak_count = 5;
  std::ostream* progress = nullptr;  // progress line (e.g. &std::cerr); null: silent
  double progress_interval_s = 0.5;  // wall seconds between progress updates
  double flush_interval_s = 1.0;     // wall seconds between flushes of the partial CSV
  // Polled at every step: a non-zero value (the signal number) stops the run at that step,
  // which is then reported as interrupted (failure.json "status": "interrupted").
  std::function<int()> stop_requested;
  // Called with every output sample (t and the channel values, as written to the CSV).
  std::function<void(double t, std::span<const double> channels)> on_sample;
  // Refuse a run whose estimated timeseries.csv is larger (bytes; 0: no limit).
  double max_output_bytes = 4e9;
};

// Upper estimate of the bytes of timeseries.csv: samples x (channels + 1) numbers of at most
// 19 characters (12 significant digits, sign, point, exponent, separator).
double estimated_output_bytes(double samples, std::size_t channels);

struct ChannelPeaks {
  std::string channel;
  std::vector<SpectralPeak> peaks;
};

struct RunReport {
  bool ok = false;
  double t0 = 0.0, t_reached = 0.0;
  double wall_s = 0.0;
  long samples = 0;
  std::string solver_name;
  solvers::SolverStatistics stats;
  std::vector<std::string> channels;  // bare names (the part before " [unit]")
  std::vector<std::string> units;     // unit inside [...] of output_names(), "" if none
  std::vector<ChannelStatistics> channel_stats;
  double spectral_resolution = 0.0;  // Hz
  std::vector<ChannelPeaks> peaks;
  // On failure: the message and the dominant error component (solvers::ErrorComponent).
  std::string failure, failure_flag;
  solvers::ErrorComponent worst;
  int interrupted_by = 0;  // signal that stopped the run (0: none)
};

// Runs the solve and writes the outputs. Does not throw for a solver or model
// failure during the integration (the report says ok = false and failure.json is
// written); throws InputError for bad options and rethrows InputError from the model.
RunReport run_simulation(model::DaeSystem& system, solvers::Integrator& integrator,
                         const DriverOptions& options);

// "w1l_normal_force [N]" -> ("w1l_normal_force", "N").
std::pair<std::string, std::string> split_channel_name(const std::string& name);

}  // namespace railflex::run
