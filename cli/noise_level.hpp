#pragma once
// A white-noise level given on the command line: SIGMA in the channel's unit, or R% of each
// channel's RMS (railflex synth --noise, railflex identify --noise-floor).

#include <fmt/format.h>

#include <cmath>
#include <span>
#include <string>

#include "model/common/errors.hpp"

namespace railflex::cli {

struct NoiseLevel {
  double value = 0.0;     // SIGMA, or R for a percentage
  bool relative = false;  // R% of the channel's RMS

  // The standard deviation for a channel with these samples.
  double sigma(std::span<const double> samples) const {
    if (!relative) return value;
    double s2 = 0.0;
    for (double v : samples) s2 += v * v;
    return samples.empty() ? 0.0
                           : 0.01 * value * std::sqrt(s2 / static_cast<double>(samples.size()));
  }
};

// Throws InputError naming `option` unless `text` is SIGMA >= 0 or R% with R >= 0.
inline NoiseLevel parse_noise_level(const std::string& text, const std::string& option) {
  NoiseLevel n;
  n.relative = !text.empty() && text.back() == '%';
  std::size_t used = 0;
  try {
    n.value = std::stod(n.relative ? text.substr(0, text.size() - 1) : text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used + (n.relative ? 1 : 0) != text.size() || !(n.value >= 0.0) || !std::isfinite(n.value))
    throw InputError(
        fmt::format("{} {}: expected SIGMA >= 0 or a percentage, e.g. 3%", option, text));
  return n;
}

}  // namespace railflex::cli
