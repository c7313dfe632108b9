#include "model/excitation/irregularity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace railflex::model {

Component parse_component(std::string_view name) {
  if (name == "vertical") return Component::kVertical;
  if (name == "alignment" || name == "lateral") return Component::kAlignment;
  if (name == "cross_level") return Component::kCrossLevel;
  if (name == "gauge") return Component::kGauge;
  throw std::invalid_argument("unknown irregularity component '" + std::string(name) +
                              "' (expected vertical, alignment, cross_level or gauge)");
}

const char* component_name(Component c) {
  switch (c) {
    case Component::kVertical:
      return "vertical";
    case Component::kAlignment:
      return "alignment";
    case Component::kCrossLevel:
      return "cross_level";
    case Component::kGauge:
      return "gauge";
  }
  return "?";
}

double IrregularitySum::x_begin() const noexcept {
  double b = -std::numeric_limits<double>::infinity();
  for (const auto& p : parts_) b = std::max(b, p->x_begin());
  return b;
}

double IrregularitySum::x_end() const noexcept {
  double e = std::numeric_limits<double>::infinity();
  for (const auto& p : parts_) e = std::min(e, p->x_end());
  return e;
}

TabulatedIrregularity::TabulatedIrregularity(std::vector<Node> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 2) throw std::invalid_argument("tabulated irregularity: need >= 2 points");
  for (std::size_t i = 1; i < nodes_.size(); ++i)
    if (!(nodes_[i].x > nodes_[i - 1].x))
      throw std::invalid_argument("tabulated irregularity: positions must increase strictly");
  const double h = (nodes_.back().x - nodes_.front().x) / static_cast<double>(nodes_.size() - 1);
  bool uniform = true;
  for (std::size_t i = 1; i < nodes_.size() && uniform; ++i)
    uniform = std::abs(nodes_[i].x - nodes_[i - 1].x - h) <= 1e-9 * h;
  uniform_step_ = uniform ? h : 0.0;
}

TabulatedIrregularity TabulatedIrregularity::sample(const Irregularity& source, double x_begin,
                                                    double x_end, double step) {
  if (!(x_end > x_begin) || !(step > 0))
    throw std::invalid_argument("tabulated irregularity: need x_end > x_begin and step > 0");
  const auto n = static_cast<std::size_t>(std::ceil((x_end - x_begin) / step - 1e-9)) + 1;
  const double h = (x_end - x_begin) / static_cast<double>(n - 1);
  std::vector<Node> nodes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = i + 1 == n ? x_end : x_begin + static_cast<double>(i) * h;
    const RailOffsets r = source.at(x);
    nodes[i] = {
        x, {r.z[0], r.z[1], r.y[0], r.y[1]}, {r.dz_dx[0], r.dz_dx[1], r.dy_dx[0], r.dy_dx[1]}};
  }
  return TabulatedIrregularity(std::move(nodes));
}

TabulatedIrregularity TabulatedIrregularity::from_values(
    const std::vector<double>& x, const std::vector<std::array<double, 4>>& values) {
  const std::size_t n = x.size();
  if (n < 3 || values.size() != n)
    throw std::invalid_argument("tabulated irregularity: need >= 3 points with 4 values each");
  std::vector<Node> nodes(n);
  for (std::size_t i = 0; i < n; ++i) {
    nodes[i].x = x[i];
    nodes[i].value = values[i];
    // Three-point Lagrange derivative at x_i on the stencil (i0, i0+1, i0+2).
    const std::size_t i0 = i == 0 ? 0 : (i + 1 == n ? n - 3 : i - 1);
    const double x0 = x[i0], x1 = x[i0 + 1], x2 = x[i0 + 2], t = x[i];
    const double w0 = ((t - x1) + (t - x2)) / ((x0 - x1) * (x0 - x2));
    const double w1 = ((t - x0) + (t - x2)) / ((x1 - x0) * (x1 - x2));
    const double w2 = ((t - x0) + (t - x1)) / ((x2 - x0) * (x2 - x1));
    for (std::size_t c = 0; c < 4; ++c)
      nodes[i].slope[c] = w0 * values[i0][c] + w1 * values[i0 + 1][c] + w2 * values[i0 + 2][c];
  }
  return TabulatedIrregularity(std::move(nodes));
}

void TabulatedIrregularity::add_to(double x, RailOffsets& out) const noexcept {
  std::array<double, 4> v, d;
  if (x <= nodes_.front().x || x >= nodes_.back().x) {
    v = (x <= nodes_.front().x ? nodes_.front() : nodes_.back()).value;
    d = {0, 0, 0, 0};
  } else {
    std::size_t i;
    if (uniform_step_ > 0) {
      i = static_cast<std::size_t>((x - nodes_.front().x) / uniform_step_);
      i = std::min(i, nodes_.size() - 2);
    } else {
      const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), x,
                                       [](double a, const Node& n) { return a < n.x; });
      i = static_cast<std::size_t>(it - nodes_.begin()) - 1;
    }
    const Node& a = nodes_[i];
    const Node& b = nodes_[i + 1];
    const double h = b.x - a.x, t = (x - a.x) / h, t2 = t * t, t3 = t2 * t;
    // Hermite basis and derivatives (d/dx = (1/h) d/dt).
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
                 h11 = t3 - t2;
    const double d00 = (6 * t2 - 6 * t) / h, d10 = 3 * t2 - 4 * t + 1, d01 = (-6 * t2 + 6 * t) / h,
                 d11 = 3 * t2 - 2 * t;
    for (std::size_t c = 0; c < 4; ++c) {
      v[c] = h00 * a.value[c] + h10 * h * a.slope[c] + h01 * b.value[c] + h11 * h * b.slope[c];
      d[c] = d00 * a.value[c] + d10 * a.slope[c] + d01 * b.value[c] + d11 * b.slope[c];
    }
  }
  out.z[0] += v[0], out.z[1] += v[1], out.y[0] += v[2], out.y[1] += v[3];
  out.dz_dx[0] += d[0], out.dz_dx[1] += d[1], out.dy_dx[0] += d[2], out.dy_dx[1] += d[3];
}

}  // namespace railflex::model

namespace railflex::model {

void FadedIrregularity::add_to(double x, RailOffsets& out) const noexcept {
  if (x < x0_) return;
  const RailOffsets r = inner_->at(x);
  double w = 1.0, dw = 0.0;
  if (length_ > 0.0 && x < x0_ + length_) {
    const double a = M_PI * (x - x0_) / length_;
    w = 0.5 * (1.0 - std::cos(a));
    dw = 0.5 * M_PI / length_ * std::sin(a);
  }
  for (int s = 0; s < 2; ++s) {
    out.z[s] += w * r.z[s];
    out.y[s] += w * r.y[s];
    out.dz_dx[s] += w * r.dz_dx[s] + dw * r.z[s];
    out.dy_dx[s] += w * r.dy_dx[s] + dw * r.y[s];
  }
}

}  // namespace railflex::model
