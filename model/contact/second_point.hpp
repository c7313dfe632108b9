#pragma once
// Second (e.g. flange) contact points of one wheel: the local minima of the wheel-rail
// gap other than the points already in use, found by the global search
// (model/contact/search.hpp) and then tracked by warm-started Newton on g(q, s) = 0
// (model/contact/contact_point.hpp). Their smallest gap is a smooth function of the
// pose while the tracked points persist, which makes it a usable root function for
// flange-contact events (docs/coupled-model.md, "Contact events").
//
// A solution of g = 0 is a stationary point of the distance; it is a local minimum when
// the relative transverse curvature k_w + k_r > 0 (osculating circles of the two profile
// sections: external contact of convex sections, or a convex rail section inside a wider
// concave wheel section, e.g. a flange root). Its conformity ratio
// c = (k_w + k_r) / (|k_w| + |k_r|) in (0, 1] measures how far it is from a fold (c = 0,
// where the minimum merges with a maximum and dg/ds is singular). Allocation-free.

#include <array>
#include <span>

#include "model/contact/search.hpp"

namespace railflex::model {

struct SecondPointOptions {
  SearchOptions search;        // grid of the global search
  double separation = 1.0e-3;  // a candidate lies this far from every excluded point (|Δs_w|) [m]
  double min_conformity = 1e-3;  // (k_w + k_r) / (|k_w| + |k_r|) must exceed this [-]
  // The global search is redone when the wheel moved relative to its rail since the last
  // search by more than refresh_distance (lateral or vertical) or refresh_angle (roll or
  // yaw). Between searches a minimum's gap changes by at most about that motion, so a
  // point more than that above the event threshold at a search cannot cross it unseen.
  double refresh_distance = 0.25e-3;  // [m]
  double refresh_angle = 0.3e-3;      // [rad]
  double gap_cap = 0.01;              // gap reported when there is no candidate [m]
};

// True if p lies at least `separation` (on the wheel) from every s_w in `exclude`.
bool is_separate(const ContactPoint& p, std::span<const double> exclude_sw, double separation);

// (k_w + k_r) / (|k_w| + |k_r|) of p (1 if both curvatures vanish).
double conformity(const ContactPoint& p);
// True if p is a local minimum of the gap clear of a fold: conformity(p) > min_conformity.
bool is_gap_minimum(const ContactPoint& p, double min_conformity);

// Global search: every converged local minimum away from `exclude_sw`, smallest gap first.
// Returns their number (<= kMaxContacts).
int find_candidates(const WheelRailPair& pair, const PoseVector& q, const RailPose& rates,
                    std::span<const double> exclude_sw, const SecondPointOptions& options,
                    std::array<ContactPoint, kMaxContacts>& out);

// Warm-started Newton from s (updated in place). False if it did not converge, left a
// profile, ceased to be a minimum, or came within `separation` of an excluded point.
bool track_point(const WheelRailPair& pair, const PoseVector& q, const RailPose& rates,
                 std::span<const double> exclude_sw, const SecondPointOptions& options,
                 ContactParams& s, ContactPoint* out = nullptr);

// The candidate points of one wheel between calls: tracked by warm-started Newton,
// refreshed by the global search when a tracked point is lost or the pose moved by more
// than the refresh thresholds since the last search.
class SecondPointTracker {
 public:
  // Smallest gap among the candidates (min(gap, gap_cap); gap_cap if there is none), the
  // point in *best (if not null and a candidate exists).
  double update(const WheelRailPair& pair, const PoseVector& q, const RailPose& rates,
                std::span<const double> exclude_sw, const SecondPointOptions& options,
                ContactPoint* best = nullptr);
  // Forget everything: the next update() searches.
  void reset() { count_ = 0, searched_ = false; }
  int count() const { return count_; }
  // Candidate i (0 <= i < count()) as of the last update().
  const ContactPoint& candidate(int i) const { return points_[static_cast<std::size_t>(i)]; }
  long searches() const { return searches_; }  // global searches so far (a cost counter)

 private:
  void search(const WheelRailPair& pair, const PoseVector& q, const RailPose& rates,
              std::span<const double> exclude_sw, const SecondPointOptions& options);
  std::array<ContactPoint, kMaxContacts> points_{};
  int count_ = 0;
  bool searched_ = false;
  PoseVector q_search_ = PoseVector::Zero();  // pose at the last search
  long searches_ = 0;
};

}  // namespace railflex::model
