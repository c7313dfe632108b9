// Welch PSDs and the band noise model of the spectral residuals (identification/spectra.hpp)
// against Parseval's theorem, white noise of known variance and a Monte-Carlo scatter.
#include "identification/spectra.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

namespace id = railflex::identification;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
std::vector<double> white(std::size_t n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, sigma);
  std::vector<double> x(n);
  for (auto& v : x) v = d(rng);
  return x;
}
}  // namespace

TEST_CASE("a Welch PSD of a sinusoid integrates to its mean square") {
  // x = a sin(2 pi f t): mean square a^2 / 2 (Parseval); f on a bin of the 0.1 s segments.
  const double fs = 5000.0, f = 250.0, a = 3.0;
  std::vector<double> x(5000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = a * std::sin(2 * M_PI * f * static_cast<double>(i) / fs);
  const auto p = id::welch_psd(x, fs, {0.1, 0.5});
  CHECK(p.segments == 19);  // (5000 - 500) / 250 + 1
  double power = 0.0;
  for (double d : p.density) power += d * p.df;
  // The periodic Hann window is exactly power-normalised on a bin: only round-off.
  CHECK_THAT(power, WithinRel(a * a / 2, 1e-10));
}

TEST_CASE("a Welch PSD of white noise is flat at 2 sigma^2 / fs, and 50 % overlap gains K_eff") {
  const double fs = 4000.0, sigma = 0.7;
  const auto x = white(400000, sigma, 5);
  const auto p = id::welch_psd(x, fs, {0.05, 0.5});
  double mean = 0.0;
  for (std::size_t k = 1; k + 1 < p.density.size(); ++k) mean += p.density[k];
  mean /= static_cast<double>(p.density.size() - 2);
  // One-sided white-noise density 2 sigma^2 / fs; the mean over 99 bins of K_eff ~ 1.8e4
  // segments has a relative scatter below 1e-3: 1 % is ample.
  CHECK_THAT(mean, WithinRel(2 * sigma * sigma / fs, 0.01));
  // Welch (1967) with Harris' rho(1 hop) = 0.1667 for Hann at 50 %: K / (1 + 2 rho^2) for
  // K >> 1, i.e. 0.947 K.
  CHECK_THAT(p.effective_segments / p.segments, WithinRel(1.0 / (1.0 + 2 * 0.1667 * 0.1667), 2e-3));
}

TEST_CASE("the standard deviation of a log-PSD band matches its Monte-Carlo scatter") {
  // 400 records of white noise: the scatter of log10 of the band mean against
  // band_value_sigma() (chi-square model with the Hann bandwidth correction).
  const double fs = 2000.0;
  const int runs = 400;
  std::vector<double> sum, sum2;
  std::vector<id::Band> bands;
  for (int r = 0; r < runs; ++r) {
    const auto x = white(2000, 1.0, 100 + r);  // 1 s, 0.1 s segments: K = 19
    const auto p = id::welch_psd(x, fs, {0.1, 0.5});
    if (r == 0) {
      bands = id::make_bands(p, id::BandKind::kLogPsd, 100.0, 900.0, 50.0);
      sum.assign(bands.size(), 0.0), sum2.assign(bands.size(), 0.0);
    }
    std::vector<double> v(bands.size());
    id::band_values(p, bands, id::BandKind::kLogPsd, v);
    for (std::size_t b = 0; b < v.size(); ++b) sum[b] += v[b], sum2[b] += v[b] * v[b];
  }
  REQUIRE(bands.size() == 16);
  double ratio = 0.0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const double m = sum[b] / runs, s = std::sqrt(sum2[b] / runs - m * m);
    ratio += s / id::band_value_sigma(bands[b], id::BandKind::kLogPsd) /
             static_cast<double>(bands.size());
  }
  INFO("measured / modelled scatter " << ratio);
  // Mean over 16 bands of 400 draws: the scatter's sampling error is 1 / sqrt(2 * 400 * 16) =
  // 0.9 % (if the bands were independent; they are not quite); the chi-square model of a band
  // of correlated bins is approximate: 4 % (measured 1.085 with a cruder 1.5-bin correction).
  CHECK_THAT(ratio, WithinAbs(1.0, 0.04));
}

TEST_CASE("1/3-octave bands follow the base-10 series and sum the band power") {
  const double fs = 8192.0;
  std::vector<double> x(8192, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::sin(2 * M_PI * 1000.0 * static_cast<double>(i) / fs);
  const auto p = id::welch_psd(x, fs, {0.25, 0.5});
  const auto bands = id::make_bands(p, id::BandKind::kThirdOctave, 400.0, 2600.0, 0.0);
  // 500, 630, 800, 1000, 1250, 1600, 2000 Hz (IEC 61260-1: 1000 10^(m/10), edges 10^(-+1/20)).
  REQUIRE(bands.size() == 7);
  CHECK_THAT(bands[3].f_centre, WithinRel(1000.0, 1e-12));
  CHECK_THAT(bands[0].f_lo, WithinRel(1000.0 * std::pow(10.0, -0.35), 1e-12));
  std::vector<double> v(bands.size());
  id::band_values(p, bands, id::BandKind::kThirdOctave, v);
  // The 1 kHz band holds the sinusoid's mean square 1/2: 10 log10(0.5) = -3.01 dB (the Hann
  // leakage outside 890-1122 Hz is < 1e-6 of it).
  CHECK_THAT(v[3], WithinAbs(10.0 * std::log10(0.5), 1e-4));
}
