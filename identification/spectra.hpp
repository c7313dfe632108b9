#pragma once
// Spectral residuals of a fit: Welch power spectral densities of uniformly sampled channels,
// averaged into bands (constant-width bands of the log-PSD, or 1/3-octave band levels), with
// the scatter of such an estimate (docs/identification.md, "Frequency-domain residuals").
//
// Welch (1967), IEEE Trans. Audio Electroacoust. 15(2) 70: segments of L samples, hop
// L (1 - overlap), each with its mean removed and a periodic Hann window, one-sided
//   P_k = c_k |X_k|^2 / (fs sum w_i^2),  c_k = 2 (1 for k = 0 and k = L/2),
// averaged over the K segments. Its variance at one frequency (Welch 1967, eq. 10):
//   var P / S^2 = (1/K) [1 + 2 sum_{j=1}^{K-1} (1 - j/K) rho(j)^2] = 1 / K_eff,
// rho(j) = sum_i w_i w_{i + j hop} / sum_i w_i^2 (0.167 at one hop of 50 % overlap, Harris,
// Proc. IEEE 66 (1978) 51, Table 1). P / S is then taken as chi^2_nu / nu with nu = 2 K_eff
// per bin; a band of n adjacent bins has nu = 2 K_eff n_ind with n_ind = n^2 / (n + 2 (n-1) 4/9
// + 2 (n-2) / 36) independent bins (the Hann window correlates the powers of neighbouring
// bins by (2/3)^2 and (1/6)^2; n_ind -> n / 1.94). For such a variable
// var(ln P) = psi_1(nu / 2) (trigamma; Bendat & Piersol, Random Data, 4th ed. 2010, sec. 8.5.4
// for the chi-square model), the standard deviation of a log-spectral residual.
//
// 1/3-octave bands: base-10 centres f_m = 1000 10^(m/10) Hz, edges f_m 10^(-+1/20)
// (IEC 61260-1:2014); band level L = 10 log10(sum_{k in band} P_k df / (1 unit)^2) dB.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace railflex::identification {

struct WelchSettings {
  double segment_s = 0.1;  // segment length [s]
  double overlap = 0.5;    // fraction of a segment shared with the next, [0, 1)
};

struct Psd {
  std::vector<double> frequency;  // Hz, k fs / L, k = 0 .. L/2
  std::vector<double> density;    // unit^2 / Hz
  double df = 0.0;
  int segments = 0;
  double effective_segments = 0.0;  // K_eff
};

// Throws std::invalid_argument when fewer samples than one segment (or a segment < 8 samples).
Psd welch_psd(std::span<const double> samples, double sample_rate, const WelchSettings& s);
// Adds the expected one-sided density of white noise of standard deviation sigma sampled at
// sample_rate: 2 sigma^2 / f_s (sigma^2 / f_s at f_s / 2, as welch_psd folds it; bin 0, whose
// segment means welch_psd removes, unchanged; Bendat & Piersol, Random Data, 4th ed. 2010,
// §5.2). A sensor's noise floor in a model spectrum.
void add_white_noise_floor(Psd& psd, double sigma, double sample_rate);

enum class BandKind { kLogPsd, kThirdOctave };

struct Band {
  double f_lo = 0.0, f_hi = 0.0, f_centre = 0.0;
  std::size_t k0 = 0, k1 = 0;  // bins k0 <= k < k1
  double dof = 0.0;            // nu of the band estimate
};

// Bands within [f_min, f_max] for PSDs of this layout (frequency, df, K_eff from `layout`):
// kLogPsd: constant width band_hz from f_min; kThirdOctave: every 1/3-octave band whose edges
// lie inside [f_min, f_max]. Bands without a bin are dropped; throws std::invalid_argument when
// none is left.
std::vector<Band> make_bands(const Psd& layout, BandKind kind, double f_min, double f_max,
                             double band_hz);

// The band values: log10 of the band's mean PSD (kLogPsd), or the band level in dB
// (kThirdOctave).
void band_values(const Psd& psd, const std::vector<Band>& bands, BandKind kind,
                 std::span<double> out);

// Standard deviation of a band value (log10 units or dB) from the chi-square model.
double band_value_sigma(const Band& band, BandKind kind);

// Standard deviation of a residual (simulated - measured band value): the measured band's
// scatter s, and, when the simulation is itself a random realisation (model_scatter), its own
// scatter in the share of the band that is not a known noise floor (the floor added to the
// simulated PSD is an expectation): s sqrt(1 + share^2), share = 1 - floor / measured in power.
// floor_value: the floor's band value (-inf: no floor, share 1).
double band_residual_sigma(const Band& band, BandKind kind, double measured_value,
                           double floor_value, bool model_scatter);

}  // namespace railflex::identification
