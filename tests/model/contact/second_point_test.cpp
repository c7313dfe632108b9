// Second contact points (model/contact/second_point.hpp): S1002 on 60E2 1:40 swept
// laterally with the touching points followed by warm-started Newton; the flange
// candidate of the right wheel must close up monotonically and touch where the
// quasi-static global solution (solve_quasi_static) first has flange contact.

#include "model/contact/second_point.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "model/contact/geometry_wheelset.hpp"
#include "model/profiles/standard_profiles.hpp"

using namespace railflex::model;
using Catch::Matchers::WithinAbs;

namespace {

struct Geometry {
  WheelProfile wheel = s1002_wheel();
  RailProfile rail = rail_60e2(0.025);
  TrackGeometry track;  // 1435 gauge, 1:40, flange-back 1360, r0 0.46
  WheelsetGeometry ws = make_wheelset_geometry(wheel, rail, track);
};
const Geometry& geometry() {
  static const Geometry g;
  return g;
}

constexpr double kFlangeAngle = 1.0;  // contact angle above which a point is "flange" [rad]

// z and roll at lateral shift y such that the tracked points s[0] (left), s[1] (right)
// both have zero gap: Newton on (gap_l, gap_r)(z, roll) with the exact gap gradients.
bool touch(const WheelsetGeometry& ws, WheelsetPose& pose, std::array<ContactParams, 2>& s) {
  for (int it = 0; it < 50; ++it) {
    Eigen::Vector2d gap;
    Eigen::Matrix2d jac;
    for (int k = 0; k < 2; ++k) {
      const WheelRailPair& pair = ws.pair(k ? Side::right : Side::left);
      const PoseVector q = pose_vector(pose, RailPose{});
      if (!solve_contact_point(pair, q, RailPose{}, s[static_cast<std::size_t>(k)]).converged)
        return false;
      PoseVector dg;
      gap(k) = gap_gradient(pair, q, RailPose{}, s[static_cast<std::size_t>(k)], &dg);
      jac(k, 0) = dg[1], jac(k, 1) = dg[2];
    }
    if (gap.cwiseAbs().maxCoeff() < 1e-13) return true;
    const Eigen::Vector2d d = jac.fullPivLu().solve(-gap);
    pose.z += std::clamp(d(0), -1e-3, 1e-3), pose.roll += std::clamp(d(1), -3e-3, 3e-3);
  }
  return false;
}

struct SweepPoint {
  double y = 0;
  WheelsetPose pose;
  std::array<ContactParams, 2> s;
  bool flange = false;        // a flange candidate exists on the right wheel
  ContactPoint flange_point;  // its point (tracked)
  double fresh_gap = 0;       // the same candidate from a fresh global search
};

// y = 0 .. y_to in steps dy; the touching point of each wheel switches to a candidate when
// a non-flange candidate penetrates (a quasi-static contact jump on the tread).
std::vector<SweepPoint> sweep(double y_to, double dy, long* searches, int* folds) {
  const auto& g = geometry();
  const SecondPointOptions opt;
  std::array<SecondPointTracker, 2> trackers;
  const QuasiStaticState q0 = solve_quasi_static(g.ws, 0.0, 0.0);
  WheelsetPose pose = q0.pose;
  std::array<ContactParams, 2> s{q0.left.points[0].s, q0.right.points[0].s};
  std::vector<SweepPoint> out;
  const int n = static_cast<int>(std::lround(y_to / dy));
  for (int i = 0; i <= n; ++i) {
    pose.y = i * dy;
    SweepPoint sp;
    for (int round = 0; round < 4; ++round) {
      INFO("y = " << pose.y * 1e3 << " mm, round " << round << ", s_w " << s[0][0] * 1e3 << " / "
                  << s[1][0] * 1e3 << " mm");
      if (!touch(g.ws, pose, s)) {
        // The touching point ceased to exist (a fold of a conformal tread): restart from
        // the quasi-static global solution.
        const QuasiStaticState qs = solve_quasi_static(g.ws, pose.y, 0.0);
        pose = qs.pose, s = {qs.left.points[0].s, qs.right.points[0].s};
        for (auto& t : trackers) t.reset();
        ++*folds;
      }
      bool switched = false;
      for (int k = 0; k < 2; ++k) {
        const WheelRailPair& pair = g.ws.pair(k ? Side::right : Side::left);
        const PoseVector q = pose_vector(pose, RailPose{});
        const double ex[1] = {s[static_cast<std::size_t>(k)][0]};
        auto& tr = trackers[static_cast<std::size_t>(k)];
        tr.update(pair, q, RailPose{}, ex, opt);
        for (int c = 0; c < tr.count(); ++c) {
          const ContactPoint& p = tr.candidate(c);
          if (p.contact_angle < kFlangeAngle && p.gap < -1e-9) {
            s[static_cast<std::size_t>(k)] = p.s, switched = true;
            tr.reset();
            break;
          }
        }
      }
      if (!switched) break;
    }
    sp.y = pose.y, sp.pose = pose, sp.s = s;
    const auto& tr = trackers[1];
    for (int c = 0; c < tr.count(); ++c)
      if (tr.candidate(c).contact_angle > kFlangeAngle)
        sp.flange = true, sp.flange_point = tr.candidate(c);
    if (sp.flange) {
      std::array<ContactPoint, kMaxContacts> fresh;
      const double ex[1] = {s[1][0]};
      const int nf =
          find_candidates(g.ws.right, pose_vector(pose, RailPose{}), RailPose{}, ex, opt, fresh);
      sp.fresh_gap = 1.0;
      for (int c = 0; c < nf; ++c)
        if (fresh[static_cast<std::size_t>(c)].contact_angle > kFlangeAngle)
          sp.fresh_gap = fresh[static_cast<std::size_t>(c)].gap;
    }
    out.push_back(sp);
  }
  *searches = trackers[1].searches();
  return out;
}

}  // namespace

TEST_CASE("second point: the S1002 flange candidate closes up and touches at 6.25-6.5 mm",
          "[contact][second_point]") {
  long searches = 0;
  int folds = 0;
  const double dy = 0.1e-3;
  const auto pts = sweep(9e-3, dy, &searches, &folds);
  // The flange candidate exists from some shift on and then at every larger shift.
  std::size_t first = pts.size();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].flange && first == pts.size()) first = i;
  REQUIRE(first < pts.size());
  INFO("flange candidate from y = " << pts[first].y * 1e3 << " mm; " << searches
                                    << " global searches for " << pts.size() << " poses; " << folds
                                    << " tread folds");
  double y_cross = 0;
  for (std::size_t i = first; i < pts.size(); ++i) {
    if (y_cross > 0 && pts[i].y > y_cross + 0.5e-3) break;  // well into flange contact
    REQUIRE(pts[i].flange);
    // Tracking agrees with a fresh global search: both converge Newton to 1e-9 m steps
    // (docs/contact-geometry.md), so the gaps agree to far below 1e-10 m.
    CHECK_THAT(pts[i].flange_point.gap - pts[i].fresh_gap, WithinAbs(0.0, 1e-10));
    if (i > first) {
      // Monotonic: the flange closes up as the wheelset moves toward the right rail.
      CHECK(pts[i].flange_point.gap < pts[i - 1].flange_point.gap);
      if (pts[i - 1].flange_point.gap > 0 && pts[i].flange_point.gap <= 0) {
        const double g0 = pts[i - 1].flange_point.gap, g1 = pts[i].flange_point.gap;
        y_cross = pts[i - 1].y + dy * g0 / (g0 - g1);
        // Flange contact angle at touch: S1002 flange flank 70 deg (EN 13715) on the 60E1
        // gauge corner (R13) of a 1:40 rail; the contact lies on the flank's lower curved
        // part, so allow 65-71 deg.
        INFO("flange contact angle " << pts[i].flange_point.contact_angle * 180 / M_PI << " deg");
        CHECK(pts[i].flange_point.contact_angle > 65.0 * M_PI / 180);
        CHECK(pts[i].flange_point.contact_angle < 71.0 * M_PI / 180);
      }
    }
  }
  INFO("flange gap crosses zero at y = " << y_cross * 1e3 << " mm");
  // docs/contact-geometry.md: first flange contact of S1002/60E1 1:40, 1435/1360 at 6.25-6.3 mm.
  CHECK(y_cross > 6.25e-3);
  CHECK(y_cross < 6.5e-3);
  // Independent: the quasi-static global solution (smallest gap over the whole search)
  // has no flange contact just below the crossing and flange contact just above it.
  const auto& g = geometry();
  auto flange_touch = [&](double y) {
    const QuasiStaticState st = solve_quasi_static(g.ws, y, 0.0);
    for (int i = 0; i < st.n_right; ++i)
      if (st.right.points[static_cast<std::size_t>(i)].contact_angle > kFlangeAngle) return true;
    return false;
  };
  CHECK_FALSE(flange_touch(y_cross - 0.05e-3));
  CHECK(flange_touch(y_cross + 0.05e-3));
  // Warm tracking does the work between searches: refreshed only every ~0.25 mm of motion.
  CHECK(searches < static_cast<long>(pts.size()) / 2);
}

TEST_CASE("second point: on 60E1 the S1002 flange-root point folds away near 6.26 mm",
          "[contact][second_point]") {
  // S1002 on 60E1 1:40 reaches the flange differently: the flange-root point slides up the
  // root while the root's concave curvature grows past the R13 gauge corner's, so k_w + k_r
  // falls to 0 (a fold: the minimum merges with a maximum) and the contact jumps to the
  // flange (docs/contact-geometry.md: jump at 6.25 mm). The coupled model's fold root
  // watches exactly this k_w + k_r.
  const WheelProfile wheel = s1002_wheel();
  const RailProfile rail = rail_60e1(0.025);
  const WheelsetGeometry ws = make_wheelset_geometry(wheel, rail, TrackGeometry{});
  const QuasiStaticState q0 = solve_quasi_static(ws, 6.0e-3, 0.0);
  WheelsetPose pose = q0.pose;
  std::array<ContactParams, 2> s{q0.left.points[0].s, q0.right.points[0].s};
  double kappa_prev = 1e9, y_fold = 0;
  const double dy = 0.002e-3;
  for (int i = 0; i <= 250; ++i) {
    pose.y = 6.0e-3 + i * dy;
    if (!touch(ws, pose, s)) {
      y_fold = pose.y;
      break;
    }
    const ContactPoint p =
        evaluate_contact(ws.right, pose_vector(pose, RailPose{}), RailPose{}, s[1]);
    // Approaching the fold the relative curvature falls monotonically.
    const double kappa = p.wheel_curvature_transverse + p.rail_curvature_transverse;
    CHECK(kappa < kappa_prev);
    CHECK(kappa > 0);  // still a minimum while Newton follows it
    kappa_prev = kappa;
  }
  INFO("fold at y = " << y_fold * 1e3 << " mm, last k_w + k_r = " << kappa_prev << " 1/m");
  // docs/contact-geometry.md: contact jump to the flange at 6.25-6.3 mm (0.1 mm rows).
  CHECK(y_fold > 6.25e-3);
  CHECK(y_fold < 6.30e-3);
  // Newton loses the point only close to k_w + k_r = 0: below a seventh of the 7.4 1/m it has
  // at 6.2 mm (measured 0.74 1/m at 6.258 mm, 2 um before the fold).
  CHECK(kappa_prev < 1.0);
  // Beyond the fold the quasi-static contact is on the flange (independent global solve).
  const QuasiStaticState after = solve_quasi_static(ws, 6.3e-3, 0.0);
  CHECK(after.right.points[0].contact_angle > kFlangeAngle);
}
