#include "model/excitation/psd_irregularity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace railflex::model {

SpectralSeries::SpectralSeries(std::vector<double> amplitude, std::vector<double> frequency,
                               std::vector<double> phase)
    : a_(std::move(amplitude)), f_(std::move(frequency)), phi_(std::move(phase)) {
  if (a_.size() != f_.size() || a_.size() != phi_.size())
    throw std::invalid_argument("SpectralSeries: sizes differ");
  k_.resize(f_.size());
  for (std::size_t i = 0; i < f_.size(); ++i) k_[i] = 2 * std::numbers::pi * f_[i];
}

void SpectralSeries::evaluate(double x, double& r, double& dr) const noexcept {
  double s = 0, d = 0;
  const std::size_t n = a_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double th = k_[i] * x + phi_[i];
    s += a_[i] * std::cos(th);
    d -= a_[i] * k_[i] * std::sin(th);
  }
  r = s;
  dr = d;
}

void SpectralSeries::sample_uniform(double x0, double h, std::size_t n, double* r,
                                    double* dr) const {
  std::fill(r, r + n, 0.0);
  std::fill(dr, dr + n, 0.0);
  constexpr std::size_t kBlock = 256;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const double rc = std::cos(k_[i] * h), rs = std::sin(k_[i] * h);
    for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
      // e^{i theta_j}, theta_j = k (x0 + j h) + phi, advanced by e^{i k h}.
      const double th = k_[i] * (x0 + static_cast<double>(j0) * h) + phi_[i];
      double c = std::cos(th), s = std::sin(th);
      const std::size_t j1 = std::min(n, j0 + kBlock);
      for (std::size_t j = j0; j < j1; ++j) {
        r[j] += a_[i] * c;
        dr[j] -= a_[i] * k_[i] * s;
        const double cn = c * rc - s * rs;
        s = s * rc + c * rs;
        c = cn;
      }
    }
  }
}

double SpectralSeries::variance() const {
  double v = 0;
  for (double a : a_) v += 0.5 * a * a;
  return v;
}

PsdIrregularity::PsdIrregularity(const PsdParams& p) : p_(p) {
  if (!(p.lambda_min > 0) || !(p.lambda_max > p.lambda_min))
    throw std::invalid_argument("PSD irregularity: need 0 < lambda_min < lambda_max (m)");
  if (p.n_waves < 1) throw std::invalid_argument("PSD irregularity: n_waves must be >= 1");
  if (p.components.empty()) throw std::invalid_argument("PSD irregularity: no component");
  if (p.rails != Rails::kBoth)
    for (Component c : p.components)
      if (c == Component::kCrossLevel || c == Component::kGauge)
        throw std::invalid_argument(
            "PSD irregularity: cross_level and gauge act on both rails (rails = \"both\"); "
            "one rail takes components = \"vertical\" and/or \"alignment\"");
  if (p.family == SpectrumFamily::kFra && (p.fra_class < 1 || p.fra_class > 6))
    throw std::invalid_argument("PSD irregularity: FRA class must be 1..6");
  const WavelengthRange valid = spectrum_validity(p.family);
  if (valid.strict && (p.lambda_min < valid.lambda_min * (1 - 1e-12) ||
                       p.lambda_max > valid.lambda_max * (1 + 1e-12)))
    throw std::invalid_argument(
        std::string("PSD irregularity: the ") + spectrum_family_name(p.family) +
        " spectrum is defined for wavelengths " + std::to_string(valid.lambda_min) + " to " +
        std::to_string(valid.lambda_max) + " m");
  for (Component c : p.components) used_[static_cast<std::size_t>(c)] = true;

  const auto n = static_cast<std::size_t>(p.n_waves);
  const double f_lo = 1 / p.lambda_max, f_hi = 1 / p.lambda_min, df = (f_hi - f_lo) / p.n_waves;
  // 4-point Gauss-Legendre on [-1, 1] (Abramowitz & Stegun 25.4.30).
  const double gx[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                        0.8611363115940526};
  const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                        0.3478548451374538};
  UniformStream rng(p.seed);
  for (std::size_t c = 0; c < 4; ++c) {
    std::vector<double> phase(n);
    for (auto& ph : phase) ph = 2 * std::numbers::pi * rng.next();
    if (!used_[c]) continue;
    const SpectrumSpec spec{p.family, static_cast<Component>(c), p.fra_class};
    const std::vector<double> joints = spectrum_breakpoints(spec);
    // Integral of S over [x0, x1] by composite 4-point Gauss-Legendre: split at the spectrum's
    // joints, and into pieces no longer than 1/16 of their left end so that steep power laws
    // (S ~ f^-4 near f_lo) are integrated to ~1e-12.
    auto integrate = [&](double x0, double x1) {
      double sum = 0;
      while (x0 < x1) {
        double x_end = std::min(x1, x0 * (1 + 1.0 / 16));
        for (double j : joints)
          if (j > x0 && j < x_end) x_end = j;
        const double mid = 0.5 * (x0 + x_end), half = 0.5 * (x_end - x0);
        for (int g = 0; g < 4; ++g)
          sum += half * gw[g] * spectrum_density(spec, mid + half * gx[g]);
        x0 = x_end;
      }
      return sum;
    };
    std::vector<double> a(n), f(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double fc = f_lo + (static_cast<double>(k) + 0.5) * df;
      f[k] = fc;
      a[k] = p.scale * std::sqrt(2 * integrate(fc - 0.5 * df, fc + 0.5 * df));
    }
    series_[c] = SpectralSeries(std::move(a), std::move(f), std::move(phase));
  }
}

TabulatedIrregularity PsdIrregularity::tabulate(double x_begin, double x_end, double step) const {
  if (!(x_end > x_begin) || !(step > 0))
    throw std::invalid_argument("PSD irregularity: tabulate needs x_end > x_begin and step > 0");
  const auto n = static_cast<std::size_t>(std::ceil((x_end - x_begin) / step - 1e-9)) + 1;
  const double h = (x_end - x_begin) / static_cast<double>(n - 1);
  std::vector<double> r(n), dr(n);
  std::vector<TabulatedIrregularity::Node> nodes(n);
  for (std::size_t j = 0; j < n; ++j) {
    nodes[j].x = j + 1 == n ? x_end : x_begin + static_cast<double>(j) * h;
    nodes[j].value = {};
    nodes[j].slope = {};
  }
  for (std::size_t c = 0; c < 4; ++c) {
    if (!used_[c]) continue;
    series_[c].sample_uniform(x_begin, h, n, r.data(), dr.data());
    for (std::size_t j = 0; j < n; ++j) {
      RailOffsets o;
      add_component(static_cast<Component>(c), p_.rails, r[j], dr[j], o);
      const std::array<double, 4> v{o.z[0], o.z[1], o.y[0], o.y[1]};
      const std::array<double, 4> d{o.dz_dx[0], o.dz_dx[1], o.dy_dx[0], o.dy_dx[1]};
      for (std::size_t q = 0; q < 4; ++q) nodes[j].value[q] += v[q], nodes[j].slope[q] += d[q];
    }
  }
  return TabulatedIrregularity(std::move(nodes));
}

void PsdIrregularity::add_to(double x, RailOffsets& out) const noexcept {
  for (std::size_t c = 0; c < 4; ++c) {
    if (!used_[c]) continue;
    double r, dr;
    series_[c].evaluate(x, r, dr);
    add_component(static_cast<Component>(c), p_.rails, r, dr, out);
  }
}

}  // namespace railflex::model
