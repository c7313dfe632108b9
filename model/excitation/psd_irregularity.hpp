#pragma once
// PSD-synthesised irregularity, sum of cosines with random phases (docs/references.md §R6.4):
//   r(x) = sum_k a_k cos(2 pi f_k x + phi_k),  r'(x) = -sum_k a_k 2 pi f_k sin(2 pi f_k x + phi_k)
// on N equal bins of [1/lambda_max, 1/lambda_min], f_k the bin centres, and
//   a_k = sqrt(2 * integral of S over bin k)   (composite Gauss-Legendre, split at joints)
// so that sum a_k^2 / 2 = integral of S df over the band (for S linear across a bin this is the
// usual a_k = sqrt(2 S(f_k) df), docs/references.md §R6.4).
// Phases: phi = 2 pi u, u = (w >> 11) * 2^-53 with w the successive 64-bit outputs of
// std::mt19937_64(seed) (the engine's output is fixed by the C++ standard, so a seed gives the
// same realisation on every platform). The stream draws N phases for each component in the fixed
// order vertical, alignment, cross-level, gauge, whether or not the component is used, so
// adding a component does not change the others.

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "model/excitation/irregularity.hpp"
#include "model/excitation/spectra.hpp"

namespace railflex::model {

// The reproducible uniform [0, 1) generator described above.
class UniformStream {
 public:
  explicit UniformStream(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

class SpectralSeries {
 public:
  SpectralSeries() = default;
  SpectralSeries(std::vector<double> amplitude, std::vector<double> frequency,
                 std::vector<double> phase);
  // r(x) and r'(x).
  void evaluate(double x, double& r, double& dr) const noexcept;
  // r and r' on x0 + j h, j = 0..n-1, by phasor rotation (one complex multiply per wave and
  // point, re-seeded with exact sin/cos every 256 points): ~50x faster than n evaluate() calls.
  void sample_uniform(double x0, double h, std::size_t n, double* r, double* dr) const;
  double variance() const;  // sum a_k^2 / 2
  std::size_t size() const { return a_.size(); }
  const std::vector<double>& amplitudes() const { return a_; }
  const std::vector<double>& frequencies() const { return f_; }  // 1/m
  const std::vector<double>& phases() const { return phi_; }

 private:
  std::vector<double> a_, f_, phi_, k_;  // k = 2 pi f
};

struct PsdParams {
  SpectrumFamily family = SpectrumFamily::kGermanLow;
  int fra_class = 6;
  std::vector<Component> components{Component::kVertical};
  double lambda_min = 0.5;   // m
  double lambda_max = 80.0;  // m
  int n_waves = 2000;        // bins per component
  std::uint64_t seed = 1;
  double scale = 1.0;  // multiplies every amplitude
  // kLeft/kRight: the vertical and alignment components on that rail only (no cross-level or
  // gauge), e.g. a one-rail record's spectrum.
  Rails rails = Rails::kBoth;
};

class PsdIrregularity final : public Irregularity {
 public:
  explicit PsdIrregularity(const PsdParams& p);  // std::invalid_argument on bad input
  void add_to(double x, RailOffsets& out) const noexcept override;
  const PsdParams& params() const { return p_; }
  bool has(Component c) const { return used_[static_cast<std::size_t>(c)]; }
  const SpectralSeries& series(Component c) const { return series_[static_cast<std::size_t>(c)]; }
  // The same irregularity on a cubic-Hermite table over [x_begin, x_end] (exact node values and
  // slopes); evaluation cost O(1) instead of O(n_waves).
  TabulatedIrregularity tabulate(double x_begin, double x_end, double step) const;

 private:
  PsdParams p_;
  std::array<bool, 4> used_{};
  std::array<SpectralSeries, 4> series_;
};

}  // namespace railflex::model
