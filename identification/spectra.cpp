#include "identification/spectra.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/special_functions/trigamma.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace railflex::identification {

namespace {
// Independent bins in a band of n adjacent Hann-windowed bins: the squared correlations of
// neighbouring bins' powers are |c_1|^2 = (2/3)^2 and |c_2|^2 = (1/6)^2 (c_j: the window's
// squared-magnitude spectrum at lag j over its value at 0, for w^2 = 3/8 - cos/2 + cos2/8), so
// var(mean) = var(bin) [n + 2 (n-1) 4/9 + 2 (n-2) / 36] / n^2.
double independent_bins(double n) {
  const double lag2 = n > 2 ? 2.0 * (n - 2) / 36.0 : 0.0;
  return n * n / (n + 2.0 * (n - 1) * 4.0 / 9.0 + lag2);
}
}  // namespace

Psd welch_psd(std::span<const double> x, double fs, const WelchSettings& s) {
  const auto l = static_cast<std::size_t>(std::lround(s.segment_s * fs));
  if (!(fs > 0.0) || l < 8 || !(s.overlap >= 0.0 && s.overlap < 1.0))
    throw std::invalid_argument(fmt::format(
        "Welch PSD: segment of {} samples (need >= 8), overlap {} (need [0, 1))", l, s.overlap));
  if (x.size() < l)
    throw std::invalid_argument(
        fmt::format("Welch PSD: {} samples, fewer than one segment of {} ({} s at {} Hz)", x.size(),
                    l, s.segment_s, fs));
  const auto hop = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(static_cast<double>(l) * (1.0 - s.overlap))));
  const std::size_t k_seg = (x.size() - l) / hop + 1;
  std::vector<double> w(l);
  double w2 = 0.0;
  for (std::size_t i = 0; i < l; ++i) {
    w[i] =
        0.5 *
        (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(l)));
    w2 += w[i] * w[i];
  }
  Psd p;
  const std::size_t nb = l / 2 + 1;
  p.df = fs / static_cast<double>(l);
  p.frequency.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) p.frequency[k] = static_cast<double>(k) * p.df;
  p.density.assign(nb, 0.0);
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<double> seg(l);
  std::vector<std::complex<double>> spec;
  for (std::size_t s0 = 0, k = 0; k < k_seg; ++k, s0 += hop) {
    double mean = 0.0;
    for (std::size_t i = 0; i < l; ++i) mean += x[s0 + i];
    mean /= static_cast<double>(l);
    for (std::size_t i = 0; i < l; ++i) seg[i] = (x[s0 + i] - mean) * w[i];
    fft.fwd(spec, seg);
    for (std::size_t b = 0; b < nb; ++b) {
      const double c = (b == 0 || (l % 2 == 0 && b == l / 2)) ? 1.0 : 2.0;
      p.density[b] += c * std::norm(spec[b]) / (fs * w2);
    }
  }
  for (double& d : p.density) d /= static_cast<double>(k_seg);
  p.segments = static_cast<int>(k_seg);
  // Welch (1967), eq. 10: the variance of the average of K correlated segment periodograms.
  double sum = 0.0;
  for (std::size_t j = 1; j < k_seg && j * hop < l; ++j) {
    double rho = 0.0;
    for (std::size_t i = 0; i + j * hop < l; ++i) rho += w[i] * w[i + j * hop];
    rho /= w2;
    sum += (1.0 - static_cast<double>(j) / static_cast<double>(k_seg)) * rho * rho;
  }
  p.effective_segments = static_cast<double>(k_seg) / (1.0 + 2.0 * sum);
  return p;
}

void add_white_noise_floor(Psd& psd, double sigma, double sample_rate) {
  if (!(sigma >= 0.0) || !(sample_rate > 0.0))
    throw std::invalid_argument("add_white_noise_floor: need sigma >= 0 and sample_rate > 0");
  const double level = 2.0 * sigma * sigma / sample_rate;
  const std::size_t n = psd.density.size();
  // Bin 0 is left alone: welch_psd removes each segment's mean, and no band holds it. The
  // last bin of an even segment (f_s / 2) is not doubled by welch_psd's folding.
  for (std::size_t b = 1; b < n; ++b) {
    const bool nyquist =
        b + 1 == n && std::abs(psd.frequency[b] - 0.5 * sample_rate) < 1e-9 * sample_rate;
    psd.density[b] += nyquist ? 0.5 * level : level;
  }
}

std::vector<Band> make_bands(const Psd& psd, BandKind kind, double f_min, double f_max,
                             double band_hz) {
  if (!(f_max > f_min) || !(f_min >= 0.0))
    throw std::invalid_argument(
        fmt::format("spectral bands: need 0 <= f_min < f_max (got {} and {} Hz)", f_min, f_max));
  std::vector<std::pair<double, double>> edges;
  if (kind == BandKind::kLogPsd) {
    if (!(band_hz > 0.0))
      throw std::invalid_argument(
          fmt::format("spectral bands: band width {} Hz must be > 0", band_hz));
    for (double lo = f_min; lo + 0.5 * band_hz <= f_max; lo += band_hz)
      edges.emplace_back(lo, std::min(lo + band_hz, f_max));
  } else {
    // IEC 61260-1 base-10 band numbers m: f_m = 1000 10^(m/10).
    const int m0 = static_cast<int>(std::floor(10.0 * std::log10(std::max(f_min, 1e-3) / 1000.0)));
    for (int m = m0; m < 200; ++m) {
      const double fc = 1000.0 * std::pow(10.0, m / 10.0);
      const double lo = fc * std::pow(10.0, -0.05), hi = fc * std::pow(10.0, 0.05);
      if (hi > f_max * (1.0 + 1e-12)) break;
      if (lo >= f_min * (1.0 - 1e-12)) edges.emplace_back(lo, hi);
    }
  }
  std::vector<Band> bands;
  const double nu_bin = 2.0 * psd.effective_segments;
  for (const auto& [lo, hi] : edges) {
    Band b;
    b.f_lo = lo;
    b.f_hi = hi;
    b.f_centre = kind == BandKind::kThirdOctave ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    // Bins whose frequency lies in [lo, hi) (DC excluded: the segment means are removed).
    b.k0 = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(lo / psd.df - 1e-9)));
    b.k1 = std::min(psd.frequency.size(), static_cast<std::size_t>(std::ceil(hi / psd.df - 1e-9)));
    if (b.k1 <= b.k0) continue;
    const double n = static_cast<double>(b.k1 - b.k0);
    b.dof = nu_bin * independent_bins(n);
    bands.push_back(b);
  }
  if (bands.empty())
    throw std::invalid_argument(fmt::format(
        "spectral bands: no band with a PSD bin in [{}, {}] Hz (bin width {:.4g} Hz): widen the "
        "range or lengthen the segments",
        f_min, f_max, psd.df));
  return bands;
}

void band_values(const Psd& psd, const std::vector<Band>& bands, BandKind kind,
                 std::span<double> out) {
  for (std::size_t b = 0; b < bands.size(); ++b) {
    double sum = 0.0;
    for (std::size_t k = bands[b].k0; k < bands[b].k1; ++k) sum += psd.density[k];
    const double n = static_cast<double>(bands[b].k1 - bands[b].k0);
    out[b] = kind == BandKind::kLogPsd ? std::log10(sum / n) : 10.0 * std::log10(sum * psd.df);
  }
}

double band_value_sigma(const Band& band, BandKind kind) {
  const double sigma_ln = std::sqrt(boost::math::trigamma(0.5 * band.dof));
  const double sigma_log10 = sigma_ln / std::numbers::ln10;
  return kind == BandKind::kLogPsd ? sigma_log10 : 10.0 * sigma_log10;
}

double band_residual_sigma(const Band& band, BandKind kind, double measured_value,
                           double floor_value, bool model_scatter) {
  const double s = band_value_sigma(band, kind);
  if (!model_scatter) return s;
  const double per_decade = kind == BandKind::kLogPsd ? 1.0 : 10.0;  // log10 or dB
  const double share =
      std::clamp(1.0 - std::pow(10.0, (floor_value - measured_value) / per_decade), 0.0, 1.0);
  return s * std::sqrt(1.0 + share * share);
}

}  // namespace railflex::identification
