#pragma once
// The residuals of a fit to measured records (docs/identification.md): one Experiment per
// measured run (a case with its own overrides and record), its channels compared
//   - in the time domain: r = (y_k(t_i; theta) - m_k,i) / sigma_k;
//   - by log-PSD bands: r = (log10 P_sim,b - log10 P_meas,b) / s_b;
//   - by 1/3-octave band levels: r = (L_sim,b - L_meas,b) / s_b [dB];
// s_b from the chi-square model of a Welch estimate (identification/spectra.hpp): the measured
// band's scatter and, when the simulation is itself a random realisation (an irregularity
// whose phases the fit does not know), the simulated band's, s_b^2 = s_meas^2 + s_sim^2, in the
// share of the band above a given sensor-noise floor (band_residual_sigma).
// A joint fit concatenates the experiments' residuals (JointResiduals).

#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "identification/case_simulator.hpp"
#include "identification/fit.hpp"
#include "identification/spectra.hpp"

namespace railflex::identification {

enum class ResidualKind { kTime, kLogPsd, kThirdOctave };

// "time", "psd", "third-octave".
std::string residual_kind_name(ResidualKind kind);

struct SpectralOptions {
  WelchSettings welch;
  double f_min = 20.0, f_max = 2000.0;  // Hz
  double band_hz = 20.0;                // kLogPsd band width [Hz]
  // The simulation is a random realisation too (its band values scatter like the measured
  // ones): s_b^2 = 2 s_meas^2, less where a noise floor makes up part of the band
  // (band_residual_sigma). false: the model's spectrum is taken as exact.
  bool model_scatter = true;
};

// One measured run: the case and its overrides, the record's channels at its times.
struct Experiment {
  std::string label;  // for messages and outputs (the measured file)
  CaseSimulatorSpec spec;
  std::vector<std::string> channels;
  std::vector<double> times;                  // s, increasing, > 0
  std::vector<std::vector<double>> measured;  // [channel][sample]
  std::vector<double> sigma;                  // per channel, time domain only
  // Spectra: per channel, the standard deviation of the record's white sensor noise, whose
  // floor 2 sigma^2 / f_s is added to the simulated PSD before banding (empty: no floor).
  std::vector<double> noise_floor;
};

// A measured band or sample against its simulated value (fit_timeseries.csv, fit_spectra.csv).
struct ResidualRow {
  std::size_t experiment = 0, channel = 0;
  double x = 0.0;                 // time [s] or band centre [Hz]
  double f_lo = 0.0, f_hi = 0.0;  // band edges (spectra)
  double measured = 0.0, fitted = 0.0, sigma = 0.0;
};

class ExperimentResiduals final : public ResidualModel {
 public:
  // Checks the record (uniform sampling for spectra) and the case (keys, channels): throws
  // InputError naming the file, before any fit.
  ExperimentResiduals(Experiment experiment, ResidualKind kind, const SpectralOptions& spectral,
                      std::span<const double> initial);
  std::size_t size() const override { return size_; }
  void residuals(std::span<const double> theta, std::span<double> r) const override;
  bool thread_safe() const override { return true; }
  // Time-domain residuals: from one run with forward sensitivities (false when they do not
  // apply, CaseSimulator::simulate_with_sensitivities; spectral residuals: always false).
  bool residuals_and_jacobian(std::span<const double> theta, std::span<double> r,
                              std::span<double> drdtheta) const override;

  // Measured against simulated at theta (one run); throws like residuals().
  std::vector<ResidualRow> rows(std::span<const double> theta) const;
  const CaseSimulator& simulator() const { return sim_; }
  const Experiment& experiment() const { return e_; }
  const std::vector<Band>& bands() const { return bands_; }

 private:
  void transform(const std::vector<std::vector<double>>& y, std::span<double> out) const;
  // The simulation at theta, from the cache of the last evaluations when it holds it (the
  // comparison at the estimate reuses the fit's own run).
  void simulate(std::span<const double> theta, std::vector<std::vector<double>>& y) const;

  Experiment e_;
  ResidualKind kind_;
  SpectralOptions spectral_;
  CaseSimulator sim_;
  double sample_rate_ = 0.0;
  std::vector<Band> bands_;
  std::vector<double> target_, scale_;  // measured values and sigmas, in residual order
  std::size_t size_ = 0;
  struct Cached {
    std::vector<double> theta;
    std::vector<std::vector<double>> y;
  };
  mutable std::mutex cache_mutex_;
  mutable std::deque<Cached> cache_;  // the last 2p + 4 simulations
};

// The experiments' residuals one after the other.
class JointResiduals final : public ResidualModel {
 public:
  explicit JointResiduals(std::vector<std::unique_ptr<ExperimentResiduals>> parts);
  std::size_t size() const override { return size_; }
  void residuals(std::span<const double> theta, std::span<double> r) const override;
  bool thread_safe() const override { return true; }
  bool residuals_and_jacobian(std::span<const double> theta, std::span<double> r,
                              std::span<double> drdtheta) const override;
  const std::vector<std::unique_ptr<ExperimentResiduals>>& parts() const { return parts_; }

 private:
  std::vector<std::unique_ptr<ExperimentResiduals>> parts_;
  std::size_t size_ = 0;
};

}  // namespace railflex::identification
