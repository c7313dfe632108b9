#pragma once
// Track irregularities: known functions of the track position x (m) giving, for each rail,
// the vertical offset z, the lateral offset y (track axes: y right, z down; m) and their slopes
// dz/dx, dy/dx (the contact needs the velocity input V d/dx). Evaluation never allocates.
//
// Components (track-geometry quantities) map to rail offsets by the rule of
// docs/references.md §R6.2 (JBG_SDITT irregularity.py):
//   z_l = v - c/2,  z_r = v + c/2,  y_l = a - g/2,  y_r = a + g/2
// v vertical profile, c cross-level (height difference right - left, m; c > 0: right rail lower),
// a alignment, g gauge deviation (g > 0: wider).

#include <array>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

namespace railflex::model {

enum RailSide { kLeftRail = 0, kRightRail = 1 };

struct RailOffsets {
  std::array<double, 2> z{};      // vertical offset of rail l, r (m, down)
  std::array<double, 2> y{};      // lateral offset (m, right)
  std::array<double, 2> dz_dx{};  // slopes (-)
  std::array<double, 2> dy_dx{};
};

enum class Component { kVertical = 0, kAlignment = 1, kCrossLevel = 2, kGauge = 3 };
// "vertical", "alignment", "cross_level", "gauge"; throws std::invalid_argument otherwise.
Component parse_component(std::string_view name);
const char* component_name(Component c);

// Adds a component value and slope to the rail offsets (rule above).
inline void add_component(Component c, double value, double slope, RailOffsets& out) noexcept {
  switch (c) {
    case Component::kVertical:
      out.z[0] += value, out.z[1] += value, out.dz_dx[0] += slope, out.dz_dx[1] += slope;
      break;
    case Component::kCrossLevel:
      out.z[0] -= 0.5 * value, out.z[1] += 0.5 * value;
      out.dz_dx[0] -= 0.5 * slope, out.dz_dx[1] += 0.5 * slope;
      break;
    case Component::kAlignment:
      out.y[0] += value, out.y[1] += value, out.dy_dx[0] += slope, out.dy_dx[1] += slope;
      break;
    case Component::kGauge:
      out.y[0] -= 0.5 * value, out.y[1] += 0.5 * value;
      out.dy_dx[0] -= 0.5 * slope, out.dy_dx[1] += 0.5 * slope;
      break;
  }
}

// Which rails a vertical or alignment component acts on: both (the rule above) or one rail's
// vertical (z) or lateral (y) offset alone (e.g. a record measured on one rail).
enum class Rails { kBoth, kLeft, kRight };
// Adds a component on `rails`; kLeft/kRight only for kVertical and kAlignment.
inline void add_component(Component c, Rails rails, double value, double slope,
                          RailOffsets& out) noexcept {
  if (rails == Rails::kBoth) return add_component(c, value, slope, out);
  const int i = rails == Rails::kLeft ? kLeftRail : kRightRail;
  if (c == Component::kVertical)
    out.z[i] += value, out.dz_dx[i] += slope;
  else
    out.y[i] += value, out.dy_dx[i] += slope;
}

class Irregularity {
 public:
  virtual ~Irregularity() = default;
  // Adds this irregularity's offsets and slopes at x to `out`.
  virtual void add_to(double x, RailOffsets& out) const noexcept = 0;
  RailOffsets at(double x) const noexcept {
    RailOffsets r;
    add_to(x, r);
    return r;
  }
  // Interval where the data are defined; outside it each type says what it returns.
  virtual double x_begin() const noexcept { return -std::numeric_limits<double>::infinity(); }
  virtual double x_end() const noexcept { return std::numeric_limits<double>::infinity(); }
};

// An irregularity switched on ahead of the vehicle (the start is the static equilibrium on
// the undisturbed track): the inner offsets times a raised-cosine window
//   w(x) = 0 (x < x0),  (1 - cos(pi (x - x0) / L)) / 2 (x0 <= x < x0 + L),  1 beyond,
// slopes d(w r)/dx = w r' + w' r, so offsets and slopes are continuous. L = 0: a step at x0.
class FadedIrregularity final : public Irregularity {
 public:
  FadedIrregularity(std::shared_ptr<const Irregularity> inner, double x0, double length)
      : inner_(std::move(inner)), x0_(x0), length_(length) {}
  void add_to(double x, RailOffsets& out) const noexcept override;
  double x_begin() const noexcept override { return inner_->x_begin(); }
  double x_end() const noexcept override { return inner_->x_end(); }
  double fade_start() const noexcept { return x0_; }
  double fade_length() const noexcept { return length_; }

 private:
  std::shared_ptr<const Irregularity> inner_;
  double x0_, length_;
};

// Sum of several irregularities (e.g. a PSD realisation plus a harmonic defect).
class IrregularitySum final : public Irregularity {
 public:
  void add(std::unique_ptr<Irregularity> part) { parts_.push_back(std::move(part)); }
  std::size_t size() const { return parts_.size(); }
  void add_to(double x, RailOffsets& out) const noexcept override {
    for (const auto& p : parts_) p->add_to(x, out);
  }
  double x_begin() const noexcept override;
  double x_end() const noexcept override;

 private:
  std::vector<std::unique_ptr<Irregularity>> parts_;
};

// Piecewise cubic Hermite interpolation of the four rail offsets on increasing nodes x_i, with
// given node slopes: C1, exact at the nodes, error O(h^4) for exact slopes (de Boor, A Practical
// Guide to Splines, ch. IV). Outside [x_0, x_n] the end values are held (slope 0).
class TabulatedIrregularity final : public Irregularity {
 public:
  // Node values per rail channel: z_l, z_r, y_l, y_r and their slopes (same order).
  struct Node {
    double x;
    std::array<double, 4> value;
    std::array<double, 4> slope;
  };
  explicit TabulatedIrregularity(std::vector<Node> nodes);  // >= 2 nodes, strictly increasing x
  // Samples `source` (values and exact slopes) on x_begin + i h up to x_end.
  static TabulatedIrregularity sample(const Irregularity& source, double x_begin, double x_end,
                                      double step);
  // Slopes by second-order three-point differences (non-uniform nodes), e.g. for measured data.
  static TabulatedIrregularity from_values(const std::vector<double>& x,
                                           const std::vector<std::array<double, 4>>& values);

  void add_to(double x, RailOffsets& out) const noexcept override;
  double x_begin() const noexcept override { return nodes_.front().x; }
  double x_end() const noexcept override { return nodes_.back().x; }
  std::size_t size() const { return nodes_.size(); }

 private:
  std::vector<Node> nodes_;
  double uniform_step_ = 0;  // > 0 when the nodes are equally spaced (O(1) lookup)
};

}  // namespace railflex::model
