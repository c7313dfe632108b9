// Welch PSDs and the band noise model of the spectral residuals (identification/spectra.hpp)
// against Parseval's theorem, white noise of known variance and a Monte-Carlo scatter.
#include "identification/spectra.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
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

TEST_CASE("a model spectrum with the sensor's noise floor matches a noisy record's bands") {
  // A record: a 130 Hz sinusoid of amplitude 1 plus white noise of sigma 0.05 (2000 Hz, 1 s).
  // The model: the sinusoid alone. Without a floor its log-PSD lies decades below the record
  // away from 130 Hz; with the white-noise floor 2 sigma^2 / fs every band agrees within the
  // chi-square model (band_value_sigma): reduced chi-square near 1, mean residual near 0.
  const double fs = 2000.0, sigma = 0.05;
  std::vector<double> clean(2000), noisy(2000);
  const auto noise = white(2000, sigma, 11);
  for (std::size_t i = 0; i < clean.size(); ++i) {
    clean[i] = std::sin(2 * M_PI * 130.0 * static_cast<double>(i) / fs);
    noisy[i] = clean[i] + noise[i];
  }
  const id::WelchSettings w{0.1, 0.5};
  const auto measured = id::welch_psd(noisy, fs, w);
  const auto bands = id::make_bands(measured, id::BandKind::kLogPsd, 20.0, 980.0, 20.0);
  std::vector<double> m(bands.size()), without(bands.size()), with(bands.size());
  id::band_values(measured, bands, id::BandKind::kLogPsd, m);
  auto model = id::welch_psd(clean, fs, w);
  id::band_values(model, bands, id::BandKind::kLogPsd, without);
  id::add_white_noise_floor(model, sigma, fs);
  id::band_values(model, bands, id::BandKind::kLogPsd, with);
  double chi2_with = 0.0, chi2_without = 0.0, mean_with = 0.0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const double s = id::band_value_sigma(bands[b], id::BandKind::kLogPsd);
    const double r_with = (with[b] - m[b]) / s, r_without = (without[b] - m[b]) / s;
    chi2_with += r_with * r_with, chi2_without += r_without * r_without, mean_with += r_with;
  }
  const auto n = static_cast<double>(bands.size());
  chi2_with /= n, chi2_without /= n, mean_with /= n;
  INFO("reduced chi-square with the floor " << chi2_with << ", without " << chi2_without
                                            << "; mean residual " << mean_with);
  REQUIRE(bands.size() == 48);
  // 48 bands: the reduced chi-square of independent unit residuals scatters by sqrt(2 / 48) =
  // 0.2; 3 of those either side (the bands' bins overlap through the Hann window: a little more).
  CHECK_THAT(chi2_with, WithinAbs(1.0, 0.6));
  // The mean of 48 unit residuals: 1 / sqrt(48) = 0.14 standard deviation; the log of a chi-square
  // variate is biased low by about 1 / (nu ln 10) ~ 0.01 in log10 (0.1 of a band's sigma): 0.5.
  CHECK_THAT(mean_with, WithinAbs(0.0, 0.5));
  CHECK(chi2_without > 100.0);  // the floor is what reconciles the two spectra
}

TEST_CASE("the white-noise floor is 2 sigma^2 / fs inside and sigma^2 / fs at fs / 2") {
  // Against the Welch estimate of white noise itself (the folding of welch_psd), averaged over
  // many segments, at f_s / 2 and inside; bin 0 (segment means removed) is left alone.
  const double fs = 1000.0, sigma = 0.3;
  const auto x = white(1000000, sigma, 21);
  const auto p = id::welch_psd(x, fs, {0.02, 0.5});
  id::Psd zero = p;
  std::fill(zero.density.begin(), zero.density.end(), 0.0);
  id::add_white_noise_floor(zero, sigma, fs);
  // K_eff ~ 9.5e4 segments: a bin's relative scatter ~ 1 / sqrt(K_eff) = 0.3 %; 2 % margin.
  CHECK(zero.density.front() == 0.0);
  CHECK_THAT(zero.density.back(), WithinRel(p.density.back(), 0.02));
  CHECK_THAT(zero.density[5], WithinRel(p.density[5], 0.02));
  CHECK_THROWS_AS(id::add_white_noise_floor(zero, -1.0, fs), std::invalid_argument);
}

TEST_CASE("a residual's sigma counts the simulation's scatter only above the noise floor") {
  // Monte-Carlo of the twin set-up: the record is one random signal (white, sigma_s = 1) plus
  // sensor noise (sigma_n = 1); the model is another realisation of the signal plus the noise's
  // expected floor. Half of each band's power is the floor (share 0.5), so the residual's
  // scatter is s sqrt(1 + 0.25), s the measured band's; without a floor it would be s sqrt(2).
  const double fs = 2000.0;
  const int runs = 400;
  std::vector<id::Band> bands;
  std::vector<double> sum, sum2, modelled;
  for (int r = 0; r < runs; ++r) {
    const auto signal_a = white(2000, 1.0, 1000 + r), noise = white(2000, 1.0, 5000 + r);
    const auto signal_b = white(2000, 1.0, 9000 + r);
    std::vector<double> rec(2000);
    for (std::size_t i = 0; i < rec.size(); ++i) rec[i] = signal_a[i] + noise[i];
    const auto pm = id::welch_psd(rec, fs, {0.1, 0.5});
    auto ps = id::welch_psd(signal_b, fs, {0.1, 0.5});
    id::add_white_noise_floor(ps, 1.0, fs);
    if (r == 0) {
      bands = id::make_bands(pm, id::BandKind::kLogPsd, 100.0, 900.0, 50.0);
      sum.assign(bands.size(), 0.0), sum2.assign(bands.size(), 0.0);
    }
    std::vector<double> vm(bands.size()), vs(bands.size());
    id::band_values(pm, bands, id::BandKind::kLogPsd, vm);
    id::band_values(ps, bands, id::BandKind::kLogPsd, vs);
    for (std::size_t b = 0; b < bands.size(); ++b) {
      const double d = vs[b] - vm[b];
      sum[b] += d, sum2[b] += d * d;
    }
  }
  // The floor's band value and the measured one's expectation (twice the floor).
  const double floor = std::log10(2.0 / fs), measured = std::log10(4.0 / fs);
  double ratio = 0.0, ratio_no_floor = 0.0;
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const double m = sum[b] / runs, sd = std::sqrt(sum2[b] / runs - m * m);
    const auto n = static_cast<double>(bands.size());
    ratio +=
        sd / id::band_residual_sigma(bands[b], id::BandKind::kLogPsd, measured, floor, true) / n;
    ratio_no_floor += sd /
                      id::band_residual_sigma(bands[b], id::BandKind::kLogPsd, measured,
                                              -std::numeric_limits<double>::infinity(), true) /
                      n;
  }
  INFO("measured / modelled scatter " << ratio << " (without the floor's share: " << ratio_no_floor
                                      << ")");
  // As the band-scatter test above (4 %: the chi-square model's approximation of correlated
  // bins), plus the linearisation of log10(signal + floor) in the signal's scatter: 5 %.
  CHECK_THAT(ratio, WithinAbs(1.0, 0.05));
  // The full sqrt(2) would overstate it by sqrt(2 / 1.25) = 1.26.
  CHECK(ratio_no_floor < 0.9);
  CHECK_THAT(id::band_residual_sigma(bands[0], id::BandKind::kLogPsd, measured, floor, false),
             WithinRel(id::band_value_sigma(bands[0], id::BandKind::kLogPsd), 1e-15));
}
