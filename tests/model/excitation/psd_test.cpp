#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "model/excitation/psd_irregularity.hpp"
#include "model/excitation/spectra.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using namespace railflex::model;

namespace {
constexpr double kPi = std::numbers::pi;

// Closed-form band integrals (independent of the code's quadrature), f in 1/m.
// TB/T 3352 vertical (table of docs/references.md §R6.2): sum over segments of
// A f^(1-k)/(1-k), mm^2 -> m^2.
double tbt_vertical_integral(double f1, double f2) {
  const double fb[5] = {0.005, 0.0187, 0.0474, 0.1533, 0.5};
  const double a[4] = {1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4};
  const double k[4] = {3.3891, 1.9271, 1.3643, 3.4516};
  double s = 0;
  for (int i = 0; i < 4; ++i) {
    const double lo = std::max(f1, fb[i]), hi = std::min(f2, fb[i + 1]);
    if (hi > lo) s += a[i] * (std::pow(hi, 1 - k[i]) - std::pow(lo, 1 - k[i])) / (1 - k[i]);
  }
  return 1e-6 * s;
}
// German vertical (docs/references.md §R6.1), in Omega:
// Av Oc^2/(Oc^2-Or^2) [atan(O/Or)/Or - atan(O/Oc)/Oc].
double german_vertical_integral(double av, double f1, double f2) {
  const double oc = 0.8246, orr = 0.0206;
  auto prim = [&](double o) {
    return av * oc * oc / (oc * oc - orr * orr) *
           (std::atan(o / orr) / orr - std::atan(o / oc) / oc);
  };
  return prim(2 * kPi * f2) - prim(2 * kPi * f1);
}
// FRA vertical (docs/references.md §R6.3):
// k Av Oc^2/(O^2 (O^2+Oc^2)) = k Av [1/O^2 - 1/(O^2+Oc^2)].
double fra_vertical_integral(double av_cm, double f1, double f2) {
  const double k = 0.25, oc = 0.8245;
  auto prim = [&](double o) { return k * av_cm * (-1 / o - std::atan(o / oc) / oc); };
  return 1e-4 * (prim(2 * kPi * f2) - prim(2 * kPi * f1));
}

}  // namespace

TEST_CASE("PSD synthesis: sum a_k^2/2 equals the band integral of S (closed forms)") {
  // Composite Gauss-Legendre (pieces <= f/16, split at TB/T joints): error ~1e-12 relative;
  // 1e-10 leaves room for round-off in the sums.
  PsdParams p;
  p.n_waves = 500;
  p.family = SpectrumFamily::kTbt3352;
  p.lambda_min = 2.0;
  p.lambda_max = 200.0;
  CHECK_THAT(PsdIrregularity(p).series(Component::kVertical).variance(),
             WithinRel(tbt_vertical_integral(0.005, 0.5), 1e-10));
  p.lambda_min = 3.0;
  p.lambda_max = 60.0;
  CHECK_THAT(PsdIrregularity(p).series(Component::kVertical).variance(),
             WithinRel(tbt_vertical_integral(1 / 60.0, 1 / 3.0), 1e-10));
  p.family = SpectrumFamily::kGermanLow;
  p.lambda_min = 0.5;
  p.lambda_max = 80.0;
  CHECK_THAT(PsdIrregularity(p).series(Component::kVertical).variance(),
             WithinRel(german_vertical_integral(4.032e-7, 1 / 80.0, 2.0), 1e-10));
  p.family = SpectrumFamily::kGermanHigh;
  CHECK_THAT(PsdIrregularity(p).series(Component::kVertical).variance(),
             WithinRel(german_vertical_integral(1.080e-6, 1 / 80.0, 2.0), 1e-10));
  p.family = SpectrumFamily::kFra;
  p.lambda_min = 1.5;
  p.lambda_max = 300.0;
  for (int cls = 1; cls <= 6; ++cls) {
    const double av[6] = {1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339};
    p.fra_class = cls;
    CHECK_THAT(PsdIrregularity(p).series(Component::kVertical).variance(),
               WithinRel(fra_vertical_integral(av[cls - 1], 1 / 300.0, 1 / 1.5), 1e-10));
  }
  // Plausibility: a vertical standard deviation of the order of a millimetre over 0.5-80 m
  // for German low-interference track (order of magnitude only).
  p.family = SpectrumFamily::kGermanLow;
  p.lambda_min = 0.5;
  p.lambda_max = 80.0;
  const double sd = std::sqrt(PsdIrregularity(p).series(Component::kVertical).variance());
  CHECK(sd > 0.5e-3);
  CHECK(sd < 5e-3);
}

TEST_CASE("PSD synthesis: German cross-level is (2b)^2 times the angle spectrum") {
  // docs/references.md §R6.1: Sc = (Av/b^2) Oc^2 O^2 / [...], an angle spectrum;
  // c = 2 b angle, b = 0.75.
  const double f = 0.3, o = 2 * kPi * f, oc = 0.8246, orr = 0.0206, os = 0.4380, av = 4.032e-7;
  const double sc = av / (0.75 * 0.75) * oc * oc * o * o /
                    ((o * o + orr * orr) * (o * o + oc * oc) * (o * o + os * os));
  const double s = spectrum_density({SpectrumFamily::kGermanLow, Component::kCrossLevel, 6}, f);
  CHECK_THAT(s, WithinRel(2 * kPi * 1.5 * 1.5 * sc, 1e-13));  // same formula, round-off
  CHECK(!spectrum_verified({SpectrumFamily::kFra, Component::kAlignment, 3}));
  CHECK(spectrum_verified({SpectrumFamily::kFra, Component::kVertical, 3}));
}

TEST_CASE("PSD synthesis: reproducible phases from the documented generator") {
  // C++ standard [rand.predef]: the 10000th output of a default-constructed mt19937_64.
  std::mt19937_64 e;
  e.discard(9999);
  CHECK(e() == 9981545732273789042ull);
  PsdParams p;
  p.n_waves = 64;
  p.seed = 42;
  p.components = {Component::kVertical, Component::kGauge};
  PsdIrregularity a(p), b(p);
  // Documented mapping: phi = 2 pi (w >> 11) 2^-53, vertical first, gauge = 4th block of N.
  std::mt19937_64 ref(42);
  const double u0 = static_cast<double>(ref() >> 11) * 0x1.0p-53;
  CHECK(a.series(Component::kVertical).phases()[0] == 2 * kPi * u0);
  ref.discard(3 * 64 - 1);
  const double ug = static_cast<double>(ref() >> 11) * 0x1.0p-53;
  CHECK(a.series(Component::kGauge).phases()[0] == 2 * kPi * ug);
  // Same seed, bit-identical output; another seed differs.
  p.seed = 43;
  PsdIrregularity c(p);
  for (double x : {0.0, 1.7, 123.4, 9876.5}) {
    const RailOffsets ra = a.at(x), rb = b.at(x), rc = c.at(x);
    CHECK(ra.z == rb.z);
    CHECK(ra.dy_dx == rb.dy_dx);
    CHECK(ra.y != rc.y);
  }
  // Adding a component does not change the others' phases.
  p.seed = 42;
  p.components = {Component::kVertical};
  CHECK(PsdIrregularity(p).series(Component::kVertical).phases() ==
        a.series(Component::kVertical).phases());
}

TEST_CASE("PSD synthesis: ensemble variance over seeds within its derived tolerance") {
  PsdParams p;
  p.n_waves = 200;
  p.family = SpectrumFamily::kGermanHigh;
  const int r = 3000;
  double mean_sq = 0, var = 0, a4 = 0;
  for (int s = 0; s < r; ++s) {
    p.seed = static_cast<std::uint64_t>(1000 + s);
    PsdIrregularity irr(p);
    const auto& ser = irr.series(Component::kVertical);
    if (s == 0) {
      var = ser.variance();
      for (double a : ser.amplitudes()) a4 += a * a * a * a;
    }
    double z, dz;
    ser.evaluate(37.0, z, dz);
    mean_sq += z * z / r;
  }
  // Random phases: E[x^2] = sum a^2/2 = s2, Var[x^2] = E[x^4] - s2^2 = 2 s2^2 - (3/8) sum a^4
  // (E cos^2 = 1/2, E cos^4 = 3/8, independent phases). 4 standard errors of the mean.
  const double sd = std::sqrt((2 * var * var - 0.375 * a4) / r);
  CHECK_THAT(mean_sq, WithinAbs(var, 4 * sd));
}

TEST_CASE("PSD synthesis: one long realisation - sample variance and Welch spectrum") {
  PsdParams p;
  p.family = SpectrumFamily::kGermanLow;
  p.lambda_min = 1.0;
  p.lambda_max = 50.0;
  p.n_waves = 1000;
  p.seed = 7;
  PsdIrregularity irr(p);
  const auto& ser = irr.series(Component::kVertical);
  const double h = 0.25;  // 4 samples per shortest wavelength
  const int m = 1 << 15;  // 8192 m of track
  std::vector<double> x(m);
  for (int j = 0; j < m; ++j) x[static_cast<std::size_t>(j)] = irr.at(j * h).z[0];

  // (a) Sample mean square vs sum a^2/2. Its deviation over random phases is, exactly for the
  // discrete mean, Var = sum_{k<l} a_k^2 a_l^2 (|D(w_k-w_l)|^2 + |D(w_k+w_l)|^2)/2
  //                      + sum_k (a_k^2/2)^2 |D(2 w_k)|^2 / 2,
  // with |D(w)|^2 = sin^2(m w h/2) / (m sin(w h/2))^2 the discrete mean of e^{i w x_j}.
  double ms = 0;
  for (double v : x) ms += v * v / m;
  auto d2 = [&](double w) {
    const double den = m * std::sin(0.5 * w * h);
    return den == 0 ? 1.0 : std::pow(std::sin(0.5 * m * w * h), 2) / (den * den);
  };
  const auto& a = ser.amplitudes();
  const auto& f = ser.frequencies();
  double v = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double wk = 2 * kPi * f[k];
    v += std::pow(0.5 * a[k] * a[k], 2) * d2(2 * wk) / 2;
    for (std::size_t l = k + 1; l < a.size(); ++l) {
      const double wl = 2 * kPi * f[l];
      v += a[k] * a[k] * a[l] * a[l] * (d2(wk - wl) + d2(wk + wl)) / 2;
    }
  }
  CHECK_THAT(ms, WithinAbs(ser.variance(), 5 * std::sqrt(v)));  // 5 standard deviations
  INFO("sample variance " << ms << " vs " << ser.variance() << ", sd " << std::sqrt(v));

  // (b) Welch: Hann segments of 1024 samples (256 m, bin 1/256 1/m ~ 8 synthesis lines), 50 %
  // overlap, one-sided density P = 2 h |sum w x e^{-i..}|^2 / sum w^2.
  const int ns = 1024;
  std::vector<double> w(ns), seg(ns), pxx(ns / 2 + 1, 0.0);
  double w2 = 0;
  for (int j = 0; j < ns; ++j) {
    w[static_cast<std::size_t>(j)] = 0.5 * (1 - std::cos(2 * kPi * j / ns));
    w2 += w[static_cast<std::size_t>(j)] * w[static_cast<std::size_t>(j)];
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spec;
  int nseg = 0;
  for (int start = 0; start + ns <= m; start += ns / 2, ++nseg) {
    for (int j = 0; j < ns; ++j)
      seg[static_cast<std::size_t>(j)] =
          w[static_cast<std::size_t>(j)] * x[static_cast<std::size_t>(start + j)];
    fft.fwd(spec, seg);
    for (int j = 0; j <= ns / 2; ++j)
      pxx[static_cast<std::size_t>(j)] += std::norm(spec[static_cast<std::size_t>(j)]);
  }
  for (auto& q : pxx) q *= 2 * h / (w2 * nseg);
  const double fbin = 1 / (ns * h);
  // Compare band averages on 6 log-spaced bands well inside [1/50, 1] 1/m (10 bins from edges).
  const SpectrumSpec spec_v{SpectrumFamily::kGermanLow, Component::kVertical, 6};
  const double lo = 1 / 50.0 + 10 * fbin, hi = 1.0 - 10 * fbin;
  for (int b = 0; b < 6; ++b) {
    const double f1 = lo * std::pow(hi / lo, b / 6.0), f2 = lo * std::pow(hi / lo, (b + 1) / 6.0);
    double est = 0, ref = 0;
    int nb = 0;
    for (int j = 1; j <= ns / 2; ++j) {
      const double fj = j * fbin;
      if (fj < f1 || fj >= f2) continue;
      est += pxx[static_cast<std::size_t>(j)];
      ref += spectrum_density(spec_v, fj);
      ++nb;
    }
    REQUIRE(nb >= 3);
    // Welch relative standard error ~ 1/sqrt(K_eff B_eff): K_eff ~ 0.9 nseg for Hann/50 %,
    // B_eff ~ nb/1.5 (Hann correlates neighbours); 5 standard errors, plus 3 % for the
    // variation of S inside each Hann main lobe (4 bins) and the line structure of the series.
    const double tol = 5 / std::sqrt(0.9 * nseg * nb / 1.5) + 0.03;
    INFO("band " << f1 << "-" << f2 << " 1/m, " << nb << " bins, est/ref = " << est / ref);
    CHECK_THAT(est / ref, WithinAbs(1.0, tol));
  }
}

TEST_CASE("PSD synthesis: slopes equal finite differences, rail combination rule") {
  PsdParams p;
  p.n_waves = 300;
  p.components = {Component::kVertical, Component::kAlignment, Component::kCrossLevel,
                  Component::kGauge};
  PsdIrregularity irr(p);
  for (double x : {0.3, 17.1, 250.0}) {
    const RailOffsets o = irr.at(x);
    const double e = 1e-5;
    const RailOffsets op = irr.at(x + e), om = irr.at(x - e);
    for (int s = 0; s < 2; ++s) {
      // Central differences: truncation ~ e^2/6 max|r'''| <= 1e-10 |r'|-scale; round-off
      // ~ 1e-16 * 1e-3 / 1e-5 = 1e-14.
      CHECK_THAT(o.dz_dx[static_cast<std::size_t>(s)],
                 WithinAbs((op.z[static_cast<std::size_t>(s)] - om.z[static_cast<std::size_t>(s)]) /
                               (2 * e),
                           1e-8));
      CHECK_THAT(o.dy_dx[static_cast<std::size_t>(s)],
                 WithinAbs((op.y[static_cast<std::size_t>(s)] - om.y[static_cast<std::size_t>(s)]) /
                               (2 * e),
                           1e-8));
    }
    double v, a, c, g, d;
    irr.series(Component::kVertical).evaluate(x, v, d);
    irr.series(Component::kAlignment).evaluate(x, a, d);
    irr.series(Component::kCrossLevel).evaluate(x, c, d);
    irr.series(Component::kGauge).evaluate(x, g, d);
    CHECK_THAT(o.z[1] - o.z[0], WithinAbs(c, 1e-18));
    CHECK_THAT(0.5 * (o.z[1] + o.z[0]), WithinAbs(v, 1e-18));
    CHECK_THAT(o.y[1] - o.y[0], WithinAbs(g, 1e-18));
    CHECK_THAT(0.5 * (o.y[1] + o.y[0]), WithinAbs(a, 1e-18));
  }
  // Bad input.
  p.lambda_min = 3;
  p.lambda_max = 2;
  CHECK_THROWS_AS(PsdIrregularity(p), std::invalid_argument);
  p.family = SpectrumFamily::kTbt3352;
  p.lambda_min = 0.5;  // outside TB/T 3352's 2-200 m
  p.lambda_max = 100;
  CHECK_THROWS_AS(PsdIrregularity(p), std::invalid_argument);
}

TEST_CASE("PSD synthesis: one rail carries the vertical and alignment series alone") {
  PsdParams p;
  p.n_waves = 200;
  p.components = {Component::kVertical, Component::kAlignment};
  p.rails = Rails::kLeft;
  const PsdIrregularity left(p);
  p.rails = Rails::kBoth;
  const PsdIrregularity both(p);  // the same seed: the same series
  for (double x : {1.7, 42.0}) {
    double v, a, d;
    both.series(Component::kVertical).evaluate(x, v, d);
    both.series(Component::kAlignment).evaluate(x, a, d);
    const RailOffsets o = left.at(x);
    // The definition (docs/excitations.md): the left rail takes v and a, the right rail nothing;
    // both are sums of the same doubles in the same order, so equal to round-off.
    CHECK_THAT(o.z[kLeftRail], WithinAbs(v, 1e-18));
    CHECK_THAT(o.y[kLeftRail], WithinAbs(a, 1e-18));
    CHECK(o.z[kRightRail] == 0.0);
    CHECK(o.y[kRightRail] == 0.0);
    CHECK_THAT(both.at(x).z[kRightRail], WithinAbs(v, 1e-18));
  }
  // Cross-level and gauge are differences between the rails: not for one rail.
  p.rails = Rails::kRight;
  p.components = {Component::kVertical, Component::kCrossLevel};
  CHECK_THROWS_AS(PsdIrregularity(p), std::invalid_argument);
}

TEST_CASE("PSD synthesis: fast tabulation equals exact evaluation at the nodes") {
  PsdParams p;
  p.n_waves = 400;
  p.components = {Component::kVertical, Component::kCrossLevel, Component::kGauge};
  PsdIrregularity irr(p);
  const TabulatedIrregularity t = irr.tabulate(-50.0, 950.0, 0.0625);
  CHECK(t.size() == 16001);
  double err = 0, scale = 0, derr = 0, dscale = 0;
  for (int j = 0; j < 16001; j += 37) {
    const double x = -50.0 + j * 0.0625;  // a node: Hermite returns the node value
    const RailOffsets a = t.at(x + 1e-13), b = irr.at(x);
    err = std::max(err, std::abs(a.z[1] - b.z[1]) + std::abs(a.y[0] - b.y[0]));
    derr = std::max(derr, std::abs(a.dz_dx[0] - b.dz_dx[0]));
    scale = std::max(scale, std::abs(b.z[1]));
    dscale = std::max(dscale, std::abs(b.dz_dx[0]));
  }
  // Phasor rotation over <= 256 steps: error ~ 256 * 1e-16 per wave, summed over 400 waves
  // (random signs): ~1e-12 relative; 1e-10 is safe.
  CHECK(err <= 1e-10 * scale);
  CHECK(derr <= 1e-10 * dscale);
}
