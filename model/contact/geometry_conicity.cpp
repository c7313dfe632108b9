#include "model/contact/geometry_conicity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "model/common/errors.hpp"

namespace railflex::model {
namespace {

void check_table(std::span<const double> y, std::span<const double> dr, double amplitude) {
  if (y.size() != dr.size() || y.size() < 2)
    throw InputError("Δr table: expected at least two rows of (y, Δr)");
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]) || !std::isfinite(dr[i]))
      throw InputError(fmt::format("Δr table: row {} is not finite", i + 1));
    if (i > 0 && !(y[i] > y[i - 1]))
      throw InputError(fmt::format("Δr table: y must increase strictly (row {})", i + 1));
  }
  if (!(amplitude > 0.0) || !std::isfinite(amplitude))
    throw InputError(
        fmt::format("equivalent conicity: the amplitude must be positive (got {})", amplitude));
}

// Segment i of the table holding x: y[i] <= x <= y[i+1] (clamped to the ends).
std::size_t segment(std::span<const double> y, double x) {
  const auto it = std::upper_bound(y.begin(), y.end(), x);
  return std::clamp<std::size_t>(static_cast<std::size_t>(it - y.begin()), 1, y.size() - 1) - 1;
}

double slope(std::span<const double> y, std::span<const double> d, std::size_t i) {
  return (d[i + 1] - d[i]) / (y[i + 1] - y[i]);
}

double interpolate(std::span<const double> y, std::span<const double> d, double x) {
  const std::size_t i = segment(y, x);
  return d[i] + slope(y, d, i) * (x - y[i]);
}

// Where the wheelset centres itself: from y = 0 (clamped to the table) downhill
// in P = ∫Δr dy to the nearest stable zero of Δr (Δr <= 0 on its left, >= 0 on
// its right).
double centring_position(std::span<const double> y, std::span<const double> d) {
  const double x0 = std::clamp(0.0, y.front(), y.back());
  const double d0 = interpolate(y, d, x0);
  // First node with Δr != 0 on either side decides the way downhill when Δr(x0) = 0.
  auto first_nonzero = [&](bool right) {
    const std::size_t i = segment(y, x0);
    if (right) {
      for (std::size_t j = i + 1; j < y.size(); ++j)
        if (d[j] != 0.0 && y[j] > x0) return d[j];
    } else {
      for (std::size_t j = i + 1; j-- > 0;)
        if (d[j] != 0.0 && y[j] < x0) return d[j];
    }
    return 0.0;
  };
  bool go_left = d0 > 0.0, go_right = d0 < 0.0;
  if (d0 == 0.0) {
    go_right = first_nonzero(true) < 0.0;
    go_left = !go_right && first_nonzero(false) > 0.0;
    if (!go_right && !go_left) return x0;
  }
  const auto fail = [&] {
    return InputError(fmt::format(
        "equivalent conicity: Δr does not change sign from {} to {} going {} from y = {}: "
        "the wheelset has no centring position in the table (extend it, or check the sign: "
        "Δr = r_right - r_left must grow with y, toward the right rail)",
        go_left ? "positive" : "negative", go_left ? "negative" : "positive",
        go_left ? "left" : "right", x0));
  };
  std::size_t i = segment(y, x0);
  if (go_left) {
    double xb = x0, db = d0;  // Δr > 0 on (x at the zero, xb]
    for (;; --i) {
      if (d[i] <= 0.0 && db > 0.0) return y[i] + (xb - y[i]) * (-d[i]) / (db - d[i]);
      if (i == 0) throw fail();
      xb = y[i];
      db = d[i];
    }
  }
  double xa = x0, da = d0;  // Δr < 0 on [xa, x at the zero)
  for (;; ++i) {
    if (d[i + 1] >= 0.0 && da < 0.0) return xa + (y[i + 1] - xa) * (-da) / (d[i + 1] - da);
    if (i + 2 == y.size()) throw fail();
    xa = y[i + 1];
    da = d[i + 1];
  }
}

// The table seen from the centre c, optionally mirrored (y -> -y, Δr -> -Δr keeps
// the potential), with the potential P at the nodes, P(c) = 0, summed outward
// from c so that it is accurate near the centre.
struct Potential {
  std::vector<double> y, d, p;
  double start;  // c in this table's coordinate

  Potential(std::span<const double> y0, std::span<const double> d0, double c, bool mirror)
      : y(y0.size()), d(d0.size()), p(y0.size()), start(mirror ? -c : c) {
    const std::size_t n = y0.size();
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = mirror ? -y0[n - 1 - i] : y0[i];
      d[i] = mirror ? -d0[n - 1 - i] : d0[i];
    }
    const std::size_t s = segment(y, start);
    const double k = slope(y, d, s), dc = d[s] + k * (start - y[s]);
    p[s] = -(start - y[s]) * 0.5 * (d[s] + dc);
    p[s + 1] = (y[s + 1] - start) * 0.5 * (dc + d[s + 1]);
    for (std::size_t i = s + 2; i < n; ++i)
      p[i] = p[i - 1] + 0.5 * (d[i - 1] + d[i]) * (y[i] - y[i - 1]);
    for (std::size_t i = s; i-- > 0;) p[i] = p[i + 1] - 0.5 * (d[i] + d[i + 1]) * (y[i + 1] - y[i]);
  }

  // First position >= start where P rises above `level` (P(start) <= level);
  // nullopt if P stays <= level to the table end.
  std::optional<double> exit_right(double level) const {
    for (std::size_t i = segment(y, start); i + 1 < y.size(); ++i) {
      const double h = y[i + 1] - y[i], us = std::max(start - y[i], 0.0);
      // f(u) = P(y_i + u) - level = a u^2 + b u + c0 on [us, h].
      const double a = 0.5 * slope(y, d, i), b = d[i], c0 = p[i] - level;
      if (c0 + us * (b + a * us) > 0.0) return y[i] + us;  // above already (rounding)
      std::optional<double> u;
      if (a == 0.0) {
        if (b > 0.0) u = std::max(-c0 / b, us);
      } else {
        const double disc = b * b - 4.0 * a * c0;
        if (disc < 0.0) {
          if (a > 0.0) u = us;  // f > 0 throughout: only by rounding when f(us) ~ 0
        } else {
          const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
          double r1 = q / a, r2 = q != 0.0 ? c0 / q : r1;
          if (r1 > r2) std::swap(r1, r2);
          const double vertex = -b / (2.0 * a);
          if (a > 0.0)
            u = std::max(r2, us);  // convex: {f <= 0} = [r1, r2]
          else if (us <= vertex)
            u = std::max(r1, us);  // concave, on the rising branch: exit at r1
        }
      }
      // A turning point on the last row, to rounding, still counts as inside.
      if (u && (*u <= h || (i + 2 == y.size() && *u <= h * (1.0 + 1e-9))))
        return std::min(y[i] + *u, y[i + 1]);
    }
    return std::nullopt;
  }
};

// ∫_0^L du / sqrt(q(u)) for q = A u^2 + B u + q(0) > 0 inside, given s0 = sqrt(q(0))
// and s1 = sqrt(q(L)) (0 at a turning point). Exact antiderivatives written through
// the differences of their end values: no cancellation as A -> 0, where the result
// tends to 2 L / (s0 + s1).
double inverse_sqrt_integral(double A, double B, double L, double s0, double s1) {
  if (A == 0.0) return 2.0 * L / (s0 + s1);
  const double w0 = 0.5 * B, w1 = A * L + 0.5 * B;  // q'/2 at the ends
  // N = w0 s1 - w1 s0 = L (w0 (w0 + w1) / (s0 + s1) - A s0), M = w0 w1 - A s0 s1;
  // with both ends turning points (s0 = s1 = 0) N = 0 and the angle is π.
  const double n = s0 + s1 > 0.0 ? L * (w0 * (w0 + w1) / (s0 + s1) - A * s0) : 0.0;
  const double m = w0 * w1 - A * s0 * s1;
  if (A < 0.0) return std::atan2(std::sqrt(-A) * n, m) / std::sqrt(-A);
  return std::atanh(std::clamp(std::sqrt(A) * n / m, -1.0, 1.0)) / std::sqrt(A);
}

}  // namespace

EquivalentConicity equivalent_conicity_en15302(std::span<const double> y,
                                               std::span<const double> dr, double amplitude) {
  check_table(y, dr, amplitude);
  EquivalentConicity out;
  out.centre = centring_position(y, dr);
  const Potential right(y, dr, out.centre, false), left(y, dr, out.centre, true);
  // Turning points at potential `level` (nullopt: the oscillation leaves the table).
  auto well = [&](double level) -> std::optional<std::pair<double, double>> {
    const auto r = right.exit_right(level), l = left.exit_right(level);
    if (!r || !l) return std::nullopt;
    return std::pair{-*l, *r};
  };
  // A band of Δr = 0 at least 2A wide around the centre: no restoring, γe = 0.
  const double band_l = -left.exit_right(0.0).value_or(-y.front());
  const double band_r = right.exit_right(0.0).value_or(y.back());
  if (band_r - band_l >= 2.0 * amplitude) {
    out.y_left = band_l;
    out.y_right = band_r;
    return out;
  }
  // The level C of the turning points: width(C) = y2 - y1 grows with C; bisect on
  // "the well is 2A wide or leaves the table".
  auto too_wide = [&](double level) {
    const auto w = well(level);
    return !w || w->second - w->first >= 2.0 * amplitude;
  };
  // Start above every value of P in the table (P(y_i + u) <= p_i + max|Δr| u).
  double lo = 0.0, hi = 0.0;
  for (const Potential* t : {&right, &left})
    for (std::size_t i = 0; i + 1 < y.size(); ++i)
      hi = std::max(hi, t->p[i] + std::max(std::abs(t->d[i]), std::abs(t->d[i + 1])) *
                                      (t->y[i + 1] - t->y[i]));
  for (int it = 0; it < 2000; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (too_wide(mid) ? hi : lo) = mid;
  }
  const auto w = well(hi);
  if (!w)
    throw InputError(
        fmt::format("equivalent conicity: the oscillation of amplitude {:.6g} about the centring "
                    "position {:.6g} "
                    "leaves the Δr table (y from {} to {}); extend the table",
                    amplitude, out.centre, y.front(), y.back()));
  out.y_left = w->first;
  out.y_right = w->second;
  // I = ∫ dy / sqrt(C - P(y)) over [y1, y2], interval by interval. q = C - P at the
  // nodes is summed from the nearer turning point (q = 0 there), so that it keeps its
  // relative accuracy where it is small.
  std::vector<double> yq = {out.y_left}, q = {0.0};
  for (std::size_t i = 0; i < y.size(); ++i)
    if (y[i] > out.y_left && y[i] < out.y_right) yq.push_back(y[i]);
  yq.push_back(out.y_right);
  q.resize(yq.size(), 0.0);
  auto work = [&](std::size_t j, std::size_t k) {  // ∫_{yq_j}^{yq_k} Δr dy, one interval
    return 0.5 * (yq[k] - yq[j]) * (interpolate(y, dr, yq[j]) + interpolate(y, dr, yq[k]));
  };
  const std::size_t n = yq.size();
  for (std::size_t j = 1; j + 1 < n && yq[j] <= out.centre; ++j) q[j] = q[j - 1] - work(j - 1, j);
  for (std::size_t j = n - 1; j-- > 1 && yq[j] > out.centre;) q[j] = q[j + 1] + work(j, j + 1);
  double integral = 0.0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double mid = 0.5 * (yq[j] + yq[j + 1]);
    const std::size_t i = segment(y, mid);
    // q(yq_j + u) = q_j - Δr(yq_j) u - k u^2 / 2.
    integral +=
        inverse_sqrt_integral(-0.5 * slope(y, dr, i), -interpolate(y, dr, yq[j]), yq[j + 1] - yq[j],
                              std::sqrt(std::max(q[j], 0.0)), std::sqrt(std::max(q[j + 1], 0.0)));
  }
  out.conicity = std::pow(std::numbers::pi / integral, 2);
  return out;
}

EquivalentConicity equivalent_conicity_harmonic(std::span<const double> y,
                                                std::span<const double> dr, double amplitude) {
  check_table(y, dr, amplitude);
  const double c_min = y.front() + amplitude, c_max = y.back() - amplitude;
  if (c_min > c_max)
    throw InputError(fmt::format(
        "harmonic conicity: the Δr table (y from {} to {}) is shorter than 2 x amplitude {}",
        y.front(), y.back(), amplitude));
  // Over y = c + A sin θ, θ in [-π/2, π/2] (the other half period repeats it):
  // mean = 1/π ∫ Δr dθ, first harmonic = ∫ Δr sin θ dθ; exact on each interval
  // where Δr = p + k A sin θ.
  auto moments = [&](double c) {
    double m0 = 0.0, m1 = 0.0;
    for (std::size_t i = segment(y, c - amplitude); i + 1 < y.size() && y[i] < c + amplitude; ++i) {
      auto theta = [&](double v) { return std::asin(std::clamp((v - c) / amplitude, -1.0, 1.0)); };
      const double ta = theta(y[i]), tb = theta(y[i + 1]);
      const double k = slope(y, dr, i), p = dr[i] + k * (c - y[i]);
      const double dcos = std::cos(tb) - std::cos(ta);
      m0 += p * (tb - ta) - k * amplitude * dcos;
      m1 += -p * dcos +
            k * amplitude * (0.5 * (tb - ta) - 0.25 * (std::sin(2 * tb) - std::sin(2 * ta)));
    }
    return std::pair{m0 / std::numbers::pi, m1};
  };
  // Centre: the mean of Δr vanishes. Bracket from the centring position outward.
  double c = std::clamp(centring_position(y, dr), c_min, c_max);
  const double m = moments(c).first;
  if (m != 0.0 && c_min < c_max) {
    // A step of A/8, or 1/4096 of the centre's range when that is longer (at most 4096 steps:
    // a table spanning 1e36 m would otherwise take forever; found by fuzzing).
    const double dir = m > 0.0 ? -1.0 : 1.0,
                 step = std::max(0.125 * amplitude, (c_max - c_min) / 4096.0);
    double a = c, b = c;
    for (;;) {
      b = std::clamp(a + dir * step, c_min, c_max);
      if (moments(b).first * dir >= 0.0) break;
      if (b == a)
        throw InputError(fmt::format(
            "harmonic conicity: no centre with zero mean Δr for amplitude {} within the table "
            "(y from {} to {})",
            amplitude, y.front(), y.back()));
      a = b;
    }
    for (int it = 0; it < 200 && a != b; ++it) {
      const double mid = 0.5 * (a + b);
      if (mid == a || mid == b) break;
      (moments(mid).first * dir < 0.0 ? a : b) = mid;
    }
    c = 0.5 * (a + b);
  }
  EquivalentConicity out;
  out.centre = c;
  out.y_left = c - amplitude;
  out.y_right = c + amplitude;
  // γ = 1/(2πA) · 2 m1.
  out.conicity = moments(c).second / (std::numbers::pi * amplitude);
  return out;
}

}  // namespace railflex::model
