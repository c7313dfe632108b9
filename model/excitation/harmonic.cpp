#include "model/excitation/harmonic.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace railflex::model {

HarmonicIrregularity::HarmonicIrregularity(const HarmonicParams& p) : p_(p) {
  if (!(p.wavelength > 0) || !std::isfinite(p.wavelength))
    throw std::invalid_argument("harmonic irregularity: wavelength must be > 0 (m)");
  if (!std::isfinite(p.amplitude))
    throw std::invalid_argument("harmonic irregularity: amplitude must be finite (m)");
  if (!(p.fade_in >= 0))
    throw std::invalid_argument("harmonic irregularity: fade_in must be >= 0 (m)");
  if (p.rails != Rails::kBoth &&
      (p.component == Component::kCrossLevel || p.component == Component::kGauge))
    throw std::invalid_argument(
        "harmonic irregularity: cross_level and gauge act on both rails (rails = \"both\")");
  k_ = 2 * std::numbers::pi / p.wavelength;
}

void HarmonicIrregularity::value(double x, double& r, double& dr) const noexcept {
  const double s = x - p_.x_start;
  if (s < 0) {
    r = dr = 0;
    return;
  }
  double w = 1, dw = 0;
  if (s < p_.fade_in) {
    const double a = std::numbers::pi * s / p_.fade_in;
    w = 0.5 * (1 - std::cos(a));
    dw = 0.5 * std::numbers::pi / p_.fade_in * std::sin(a);
  }
  const double th = k_ * s + p_.phase;
  const double sn = std::sin(th), cs = std::cos(th);
  r = p_.amplitude * w * sn;
  dr = p_.amplitude * (dw * sn + w * k_ * cs);
}

void HarmonicIrregularity::add_to(double x, RailOffsets& out) const noexcept {
  double r, dr;
  value(x, r, dr);
  add_component(p_.component, p_.rails, r, dr, out);
}

}  // namespace railflex::model
