#include "model/contact/second_point.hpp"

#include <algorithm>
#include <cmath>

namespace railflex::model {

bool is_separate(const ContactPoint& p, std::span<const double> exclude_sw, double separation) {
  for (double sw : exclude_sw)
    if (std::abs(p.s[0] - sw) < separation) return false;
  return true;
}

double conformity(const ContactPoint& p) {
  const double kw = p.wheel_curvature_transverse, kr = p.rail_curvature_transverse;
  const double scale = std::abs(kw) + std::abs(kr);
  return scale > 0 ? (kw + kr) / scale : 1.0;
}

// Osculating circles of the two profile sections at the point: a minimum of the distance
// when k_w + k_r > 0 (convex on convex, or convex rail inside a wider concave wheel).
bool is_gap_minimum(const ContactPoint& p, double min_conformity) {
  return conformity(p) > min_conformity;
}

namespace {
bool inside(const WheelRailPair& pair, const ContactParams& s) {
  const auto& w = pair.wheel->radius_increase;
  const auto& r = pair.rail->height;
  return s[0] >= w.u_min() && s[0] <= w.u_max() && s[3] >= r.u_min() && s[3] <= r.u_max() &&
         std::abs(s[1]) <= 1.0;
}
}  // namespace

int find_candidates(const WheelRailPair& pair, const PoseVector& q, const RailPose& rates,
                    std::span<const double> exclude_sw, const SecondPointOptions& options,
                    std::array<ContactPoint, kMaxContacts>& out) {
  const ContactSet set = find_contacts(pair, q, rates, options.search);
  int n = 0;
  for (int i = 0; i < set.count; ++i) {
    const ContactPoint& p = set.points[static_cast<std::size_t>(i)];
    if (is_separate(p, exclude_sw, options.separation) && is_gap_minimum(p, options.min_conformity))
      out[static_cast<std::size_t>(n++)] = p;
  }
  return n;  // already sorted by gap
}

bool track_point(const WheelRailPair& pair, const PoseVector& q, const RailPose& rates,
                 std::span<const double> exclude_sw, const SecondPointOptions& options,
                 ContactParams& s, ContactPoint* out) {
  ContactParams st = s;
  if (!solve_contact_point(pair, q, rates, st).converged || !inside(pair, st)) return false;
  const ContactPoint p = evaluate_contact(pair, q, rates, st);
  if (!std::isfinite(p.gap) || !is_gap_minimum(p, options.min_conformity) ||
      !is_separate(p, exclude_sw, options.separation))
    return false;
  s = st;
  if (out) *out = p;
  return true;
}

void SecondPointTracker::search(const WheelRailPair& pair, const PoseVector& q,
                                const RailPose& rates, std::span<const double> exclude_sw,
                                const SecondPointOptions& options) {
  count_ = find_candidates(pair, q, rates, exclude_sw, options, points_);
  q_search_ = q;
  searched_ = true;
  ++searches_;
}

double SecondPointTracker::update(const WheelRailPair& pair, const PoseVector& q,
                                  const RailPose& rates, std::span<const double> exclude_sw,
                                  const SecondPointOptions& options, ContactPoint* best) {
  // Motion of the wheel relative to its rail since the last search (pose vector layout of
  // contact_point.hpp: wheelset y, z, roll, yaw, rail lateral, vertical, torsion).
  bool refresh = !searched_;
  if (!refresh) {
    const PoseVector dq = q - q_search_;
    refresh = std::abs(dq[0] - dq[4]) > options.refresh_distance ||
              std::abs(dq[1] - dq[5]) > options.refresh_distance ||
              std::abs(dq[2] - dq[6]) > options.refresh_angle ||
              std::abs(dq[3]) > options.refresh_angle;
  }
  if (!refresh) {
    // Warm-started tracking of every candidate; any loss (or two merging) triggers a search.
    for (int i = 0; i < count_ && !refresh; ++i) {
      auto& p = points_[static_cast<std::size_t>(i)];
      ContactParams s = p.s;
      if (!track_point(pair, q, rates, exclude_sw, options, s, &p)) refresh = true;
      for (int j = 0; j < i && !refresh; ++j)
        refresh = std::abs(points_[static_cast<std::size_t>(j)].s[0] - p.s[0]) < options.separation;
    }
  }
  if (refresh) search(pair, q, rates, exclude_sw, options);
  if (count_ == 0) return options.gap_cap;
  int ib = 0;
  for (int i = 1; i < count_; ++i)
    if (points_[static_cast<std::size_t>(i)].gap < points_[static_cast<std::size_t>(ib)].gap)
      ib = i;
  if (best) *best = points_[static_cast<std::size_t>(ib)];
  return std::min(points_[static_cast<std::size_t>(ib)].gap, options.gap_cap);
}

}  // namespace railflex::model
