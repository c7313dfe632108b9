#include "identification/residuals.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/common/errors.hpp"

namespace railflex::identification {

std::string residual_kind_name(ResidualKind kind) {
  switch (kind) {
    case ResidualKind::kTime:
      return "time";
    case ResidualKind::kLogPsd:
      return "psd";
    case ResidualKind::kThirdOctave:
      return "third-octave";
  }
  return "?";
}

namespace {

std::vector<Observation> observations_of(const Experiment& e) {
  std::vector<Observation> obs;
  for (std::size_t k = 0; k < e.channels.size(); ++k)
    obs.push_back({e.channels[k], e.times, e.measured[k], 1.0});
  return obs;
}

BandKind band_kind(ResidualKind k) {
  return k == ResidualKind::kThirdOctave ? BandKind::kThirdOctave : BandKind::kLogPsd;
}

// The sample rate of uniformly spaced times (relative spread of the steps below 1e-6), else
// InputError.
double uniform_rate(const Experiment& e) {
  const auto& t = e.times;
  if (t.size() < 2)
    throw InputError(fmt::format("{}: a spectrum needs at least 2 samples", e.label));
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::abs(t[i] - t[i - 1] - dt) > 1e-6 * dt)
      throw InputError(fmt::format(
          "{}: spectral residuals need uniformly sampled times; the step at t = {} s is {} s, "
          "the mean step {} s",
          e.label, t[i], t[i] - t[i - 1], dt));
  return 1.0 / dt;
}

}  // namespace

ExperimentResiduals::ExperimentResiduals(Experiment experiment, ResidualKind kind,
                                         const SpectralOptions& spectral,
                                         std::span<const double> initial)
    : e_(std::move(experiment)),
      kind_(kind),
      spectral_(spectral),
      sim_(e_.spec, initial, observations_of(e_)) {
  const std::size_t nc = e_.channels.size();
  if (kind_ == ResidualKind::kTime) {
    if (e_.sigma.size() != nc)
      throw std::invalid_argument("ExperimentResiduals: one sigma per channel");
    for (std::size_t k = 0; k < nc; ++k) {
      target_.insert(target_.end(), e_.measured[k].begin(), e_.measured[k].end());
      scale_.insert(scale_.end(), e_.times.size(), e_.sigma[k]);
    }
  } else {
    sample_rate_ = uniform_rate(e_);
    if (!e_.noise_floor.empty() && e_.noise_floor.size() != nc)
      throw std::invalid_argument("ExperimentResiduals: one noise floor per channel");
    const auto bk = band_kind(kind_);
    for (std::size_t k = 0; k < nc; ++k) {
      Psd psd;
      try {
        psd = welch_psd(e_.measured[k], sample_rate_, spectral_.welch);
        if (k == 0)
          bands_ = make_bands(psd, bk, spectral_.f_min, spectral_.f_max, spectral_.band_hz);
      } catch (const std::invalid_argument& err) {
        throw InputError(fmt::format("{}: channel {}: {}", e_.label, e_.channels[k], err.what()));
      }
      // The floor's band values; -inf: no floor (the whole band scatters in the simulation).
      std::vector<double> v(bands_.size()),
          floor_values(bands_.size(), -std::numeric_limits<double>::infinity());
      band_values(psd, bands_, bk, v);
      if (!e_.noise_floor.empty() && e_.noise_floor[k] > 0.0) {
        Psd only_floor = psd;
        std::fill(only_floor.density.begin(), only_floor.density.end(), 0.0);
        add_white_noise_floor(only_floor, e_.noise_floor[k], sample_rate_);
        band_values(only_floor, bands_, bk, floor_values);
      }
      for (std::size_t b = 0; b < bands_.size(); ++b) {
        if (!std::isfinite(v[b]))
          throw InputError(
              fmt::format("{}: channel {} has no power in the band {:.4g}-{:.4g} Hz (log of zero)",
                          e_.label, e_.channels[k], bands_[b].f_lo, bands_[b].f_hi));
        target_.push_back(v[b]);
        scale_.push_back(
            band_residual_sigma(bands_[b], bk, v[b], floor_values[b], spectral_.model_scatter));
      }
    }
  }
  size_ = target_.size();
}

void ExperimentResiduals::transform(const std::vector<std::vector<double>>& y,
                                    std::span<double> out) const {
  if (kind_ == ResidualKind::kTime) {
    std::size_t i = 0;
    for (const auto& ch : y)
      for (double v : ch) out[i++] = v;
    return;
  }
  const auto bk = band_kind(kind_);
  for (std::size_t k = 0; k < y.size(); ++k) {
    auto psd = welch_psd(y[k], sample_rate_, spectral_.welch);
    if (!e_.noise_floor.empty()) add_white_noise_floor(psd, e_.noise_floor[k], sample_rate_);
    band_values(psd, bands_, bk, out.subspan(k * bands_.size(), bands_.size()));
  }
}

void ExperimentResiduals::simulate(std::span<const double> theta,
                                   std::vector<std::vector<double>>& y) const {
  {
    const std::lock_guard lock(cache_mutex_);
    for (const auto& c : cache_)
      if (std::equal(c.theta.begin(), c.theta.end(), theta.begin(), theta.end())) {
        y = c.y;
        return;
      }
  }
  sim_.simulate(theta, y);
  const std::lock_guard lock(cache_mutex_);
  cache_.push_back({std::vector<double>(theta.begin(), theta.end()), y});
  while (cache_.size() > 2 * theta.size() + 4) cache_.pop_front();
}

void ExperimentResiduals::residuals(std::span<const double> theta, std::span<double> r) const {
  std::vector<std::vector<double>> y;
  simulate(theta, y);
  transform(y, r);
  for (std::size_t i = 0; i < size_; ++i) r[i] = (r[i] - target_[i]) / scale_[i];
}

bool ExperimentResiduals::residuals_and_jacobian(std::span<const double> theta, std::span<double> r,
                                                 std::span<double> drdtheta) const {
  if (kind_ != ResidualKind::kTime) return false;
  std::vector<std::vector<double>> y, dy;
  if (!sim_.simulate_with_sensitivities(theta, y, dy)) return false;
  const std::size_t p = theta.size();
  std::size_t i = 0;
  for (std::size_t k = 0; k < y.size(); ++k)
    for (std::size_t s = 0; s < y[k].size(); ++s, ++i) {
      r[i] = (y[k][s] - target_[i]) / scale_[i];
      for (std::size_t j = 0; j < p; ++j) drdtheta[i * p + j] = dy[k][s * p + j] / scale_[i];
    }
  return true;
}

std::vector<ResidualRow> ExperimentResiduals::rows(std::span<const double> theta) const {
  std::vector<std::vector<double>> y;
  simulate(theta, y);
  std::vector<double> v(size_);
  transform(y, v);
  std::vector<ResidualRow> rows;
  const std::size_t per = kind_ == ResidualKind::kTime ? e_.times.size() : bands_.size();
  for (std::size_t i = 0; i < size_; ++i) {
    ResidualRow row;
    row.channel = i / per;
    const std::size_t j = i % per;
    if (kind_ == ResidualKind::kTime) {
      row.x = e_.times[j];
    } else {
      row.x = bands_[j].f_centre;
      row.f_lo = bands_[j].f_lo;
      row.f_hi = bands_[j].f_hi;
    }
    row.measured = target_[i];
    row.fitted = v[i];
    row.sigma = scale_[i];
    rows.push_back(row);
  }
  return rows;
}

JointResiduals::JointResiduals(std::vector<std::unique_ptr<ExperimentResiduals>> parts)
    : parts_(std::move(parts)) {
  for (const auto& p : parts_) size_ += p->size();
}

bool JointResiduals::residuals_and_jacobian(std::span<const double> theta, std::span<double> r,
                                            std::span<double> drdtheta) const {
  std::size_t at = 0;
  const std::size_t p = theta.size();
  for (const auto& part : parts_) {
    if (!part->residuals_and_jacobian(theta, r.subspan(at, part->size()),
                                      drdtheta.subspan(at * p, part->size() * p)))
      return false;
    at += part->size();
  }
  return true;
}

void JointResiduals::residuals(std::span<const double> theta, std::span<double> r) const {
  std::size_t at = 0;
  for (const auto& p : parts_) {
    p->residuals(theta, r.subspan(at, p->size()));
    at += p->size();
  }
}

}  // namespace railflex::identification
