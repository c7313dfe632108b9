#include "model/profiles/profile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "model/common/errors.hpp"

namespace railflex::model {
namespace {

std::string label(const std::vector<std::string>& labels, std::size_t i) {
  return i < labels.size() ? labels[i] : "point " + std::to_string(i + 1);
}

// Proper intersection of segments p1p2 and p3p4 (shared end points excluded).
bool segments_cross(double x1, double y1, double x2, double y2, double x3, double y3, double x4,
                    double y4) {
  auto orient = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  const double d1 = orient(x3, y3, x4, y4, x1, y1), d2 = orient(x3, y3, x4, y4, x2, y2);
  const double d3 = orient(x1, y1, x2, y2, x3, y3), d4 = orient(x1, y1, x2, y2, x4, y4);
  return d1 * d2 < 0.0 && d3 * d4 < 0.0;
}

// Index range [first, last] around `centre` over which the secant slope stays
// within kMaxProfileSlope and the abscissa keeps increasing.
std::pair<std::size_t, std::size_t> contact_range(const std::vector<double>& u,
                                                  const std::vector<double>& f,
                                                  std::size_t centre) {
  auto ok = [&](std::size_t i) {  // segment i -> i+1
    const double du = u[i + 1] - u[i];
    return du > 0.0 && std::abs(f[i + 1] - f[i]) <= kMaxProfileSlope * du;
  };
  std::size_t first = centre, last = centre;
  while (first > 0 && ok(first - 1)) --first;
  while (last + 1 < u.size() && ok(last)) ++last;
  return {first, last};
}

// contact_range with at least 4 points, else an InputError that says why the range ends.
std::pair<std::size_t, std::size_t> checked_contact_range(const std::vector<double>& u,
                                                          const std::vector<double>& f,
                                                          std::size_t centre,
                                                          const std::string& source,
                                                          const char* where) {
  const auto range = contact_range(u, f, centre);
  const std::size_t n = range.second - range.first + 1;
  if (n >= 4) return range;
  const std::size_t stop = range.second + 1 < u.size() ? range.second : range.first - 1;
  const double slope =
      stop + 1 < u.size() ? (f[stop + 1] - f[stop]) / (u[stop + 1] - u[stop]) : 0.0;
  throw InputError(fmt::format(
      "{}: only {} point(s) of the profile around {} (y = {:.6g} m) form a running surface: "
      "the segment from y = {:.6g} to {:.6g} m has a slope of {:.3g}, steeper than {:.3g} (a "
      "spike, "
      "a step or a vertical face next to it){}; expected a smooth contour with at least 4 points "
      "there",
      source, n, where, u[centre], u[stop], stop + 1 < u.size() ? u[stop + 1] : u[stop], slope,
      kMaxProfileSlope,
      std::string(where) == "the rail's highest point"
          ? " or the rail is upside down (z must be the height, positive upwards, in a "
            "two-column rail file; SIMPACK .prr: z downwards)"
          : ""));
}

}  // namespace

double WheelProfile::transverse_curvature(double s) const {
  const double d1 = radius_increase.slope(s), d2 = radius_increase.second_derivative(s);
  return -d2 / std::pow(1.0 + d1 * d1, 1.5);
}

double RailProfile::transverse_curvature(double v) const {
  const double d1 = height.slope(v), d2 = height.second_derivative(v);
  return -d2 / std::pow(1.0 + d1 * d1, 1.5);
}

void check_profile_points(const std::vector<double>& y, const std::vector<double>& z,
                          const std::string& source, const std::vector<std::string>& labels) {
  const std::size_t n = y.size();
  if (n < 4 || z.size() != n)
    throw InputError(source + ": expected at least 4 profile points (y z), got " +
                     std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(y[i]) || !std::isfinite(z[i]))
      throw InputError(source + ": " + label(labels, i) + ": coordinate is not a finite number");
  const double direction = y[n - 1] > y[0] ? 1.0 : -1.0;
  for (std::size_t i = 1; i < n; ++i) {
    if (direction * (y[i] - y[i - 1]) > 0.0) continue;
    // Not monotonic: say whether the polyline actually crosses itself.
    for (std::size_t a = 0; a + 1 < n; ++a)
      for (std::size_t b = a + 2; b + 1 < n; ++b)
        if (segments_cross(y[a], z[a], y[a + 1], z[a + 1], y[b], z[b], y[b + 1], z[b + 1]))
          throw InputError(source + ": the profile is self-intersecting: the segment at " +
                           label(labels, a) + " crosses the segment at " + label(labels, b) +
                           "; expected a single-valued profile z(y)");
    throw InputError(source + ": the profile is not monotonic in y at " + label(labels, i) +
                     " (y goes from " + std::to_string(y[i - 1]) + " to " + std::to_string(y[i]) +
                     "); expected lateral coordinates that " +
                     (direction > 0 ? "increase" : "decrease") + " strictly");
  }
}

WheelProfile make_wheel_profile(std::string name, const std::vector<double>& s,
                                const std::vector<double>& f, const std::string& source) {
  check_profile_points(s, f, source);
  std::vector<double> u = s, v = f;
  if (u.back() < u.front()) {
    std::reverse(u.begin(), u.end());
    std::reverse(v.begin(), v.end());
  }
  if (!(u.front() < 0.0 && u.back() > 0.0))
    throw InputError(source +
                     ": the wheel profile must contain the tape circle s = 0 (its "
                     "lateral range is " +
                     std::to_string(u.front()) + " ... " + std::to_string(u.back()) + " m)");
  const std::size_t centre =
      static_cast<std::size_t>(std::lower_bound(u.begin(), u.end(), 0.0) - u.begin());
  const auto [first, last] = checked_contact_range(u, v, centre, source, "the tape circle");
  std::vector<double> uu(u.begin() + static_cast<long>(first),
                         u.begin() + static_cast<long>(last) + 1);
  std::vector<double> vv(v.begin() + static_cast<long>(first),
                         v.begin() + static_cast<long>(last) + 1);
  WheelProfile w;
  w.name = std::move(name);
  w.radius_increase = ProfileCurve(std::move(uu), std::move(vv), source);
  return w;
}

RailProfile make_rail_profile(std::string name, const std::vector<double>& y,
                              const std::vector<double>& z, double data_inclination,
                              double target_inclination, const std::string& source) {
  check_profile_points(y, z, source);
  if (!std::isfinite(data_inclination) || !std::isfinite(target_inclination) ||
      std::abs(data_inclination) > 0.2 || std::abs(target_inclination) > 0.2)
    throw InputError(source +
                     ": rail inclination must be a small slope such as 0, 0.025 (1:40) "
                     "or 0.05 (1:20)");
  // Rotate by beta (counter-clockwise in the (y, z-up) plane: the field side rises).
  const double beta = std::atan(target_inclination) - std::atan(data_inclination);
  std::array<double, 2> axis_top{};
  const std::size_t n = y.size();
  // The points turned by an angle, ordered by increasing lateral coordinate.
  const auto turned = [&](double angle, std::vector<double>& a, std::vector<double>& b) {
    const double c = std::cos(angle), s = std::sin(angle);
    a.resize(n), b.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = y[i] * c - z[i] * s;
      b[i] = y[i] * s + z[i] * c;
    }
    if (a.back() < a.front()) {
      std::reverse(a.begin(), a.end());
      std::reverse(b.begin(), b.end());
    }
  };
  std::vector<double> u, h;
  turned(beta, u, h);
  // Highest point, refined by a parabola through the three highest samples.
  const auto highest = [](const std::vector<double>& a, const std::vector<double>& b) {
    const std::size_t k =
        static_cast<std::size_t>(std::max_element(b.begin(), b.end()) - b.begin());
    double at = a[k], bt = b[k];
    if (k > 0 && k + 1 < a.size()) {
      const double x0 = a[k - 1] - a[k], x2 = a[k + 1] - a[k];
      const double f0 = b[k - 1] - b[k], f2 = b[k + 1] - b[k];
      // f = c1 x + c2 x^2 through (x0, f0), (0, 0), (x2, f2).
      const double c2 = (f2 / x2 - f0 / x0) / (x2 - x0), c1 = f0 / x0 - c2 * x0;
      if (c2 < 0.0) {
        const double xm = -c1 / (2.0 * c2);
        if (xm > x0 && xm < x2) {
          at += xm;
          bt += c1 * xm + c2 * xm * xm;
        }
      }
    }
    return std::array<double, 3>{at, bt, static_cast<double>(k)};
  };
  const auto [u_top, h_top, top_index] = highest(u, h);
  const std::size_t top = static_cast<std::size_t>(top_index);
  // The upright head (the data turned back by its own inclination): its highest point, in
  // the inclined frame.
  {
    std::vector<double> yu, zu;
    turned(-std::atan(data_inclination), yu, zu);
    [[maybe_unused]] const auto [yt, zt, k_up] = highest(yu, zu);
    const double bt = std::atan(target_inclination), ct = std::cos(bt), st = std::sin(bt);
    axis_top = {yt * ct - zt * st - u_top, yt * st + zt * ct - h_top};
  }
  for (std::size_t i = 0; i < n; ++i) {
    u[i] -= u_top;
    h[i] -= h_top;
  }
  // Gauge point: walk from the top toward the gauge side (v < 0) down to kGaugeDepth.
  double gauge = 0.0;
  bool found = false;
  for (std::size_t i = top; i > 0; --i) {
    if (h[i - 1] <= -kGaugeDepth) {
      const double t = (-kGaugeDepth - h[i]) / (h[i - 1] - h[i]);
      gauge = u[i] + t * (u[i - 1] - u[i]);
      found = true;
      break;
    }
  }
  if (!found)
    throw InputError(source + ": the rail profile does not reach " +
                     std::to_string(kGaugeDepth * 1e3) +
                     " mm below its top on the gauge side (y < 0), so the gauge cannot be "
                     "measured; expected a head contour down the gauge face");
  const auto [first, last] = checked_contact_range(u, h, top, source, "the rail's highest point");
  RailProfile r;
  r.name = std::move(name);
  r.height = ProfileCurve(std::vector<double>(u.begin() + static_cast<long>(first),
                                              u.begin() + static_cast<long>(last) + 1),
                          std::vector<double>(h.begin() + static_cast<long>(first),
                                              h.begin() + static_cast<long>(last) + 1),
                          source);
  r.inclination = target_inclination;
  r.gauge_point = gauge;
  r.axis_top_v = axis_top[0];
  r.axis_top_h = axis_top[1];
  return r;
}

}  // namespace railflex::model
