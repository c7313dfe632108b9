// Extra (flange) contact points of the coupled model on the FE ballasted track
// (docs/coupled-model.md, "Contact events"): S1002 wheels on 60E2 rails carried by the Zhai
// track with an Euler-Bernoulli rail (as the paper cases), 60 sleepers; a lateral load beyond
// what creep can hold pushes the vehicle into flange contact. The flange point activates by
// an event, touches at the angle the profile geometry gives on rigid rails, the vehicle's
// lateral momentum balance holds, no loaded point is dropped, and at the end (two active
// points on the flanging wheels) the Jacobian agrees with finite differences on a pattern
// that holds every non-zero although it now reserves only the diagonal of frozen points.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "model/contact/geometry_wheelset.hpp"
#include "model/dae/fd_jacobian.hpp"
#include "model/profiles/standard_profiles.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/track/track_model.hpp"
#include "model/vehicle/vehicle.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
constexpr double kFlange = 1.0;  // contact angle of a flange point [rad]

// 60 sleepers (36.6 m of rail, 2 m end zones), 30 m/s for 0.2 s: the wheelsets (19 m
// apart) travel 6 m and stay on the rail outside the end zones.
model::SystemConfig fe_flange_config(double a_y, double t_end) {
  auto cfg = test::fe_track_config(60, 30.0, 2.0);
  cfg.track.params.rail_beam = model::TrackParams::Beam::kEulerBernoulli;
  cfg.rail_profile = model::rail_60e2(cfg.geometry.inclination);
  cfg.lateral_acceleration = a_y;
  cfg.start_position -= 0.5 * cfg.speed * t_end;
  // Frozen points reserve only their diagonal: every switch changes the pattern (checked).
  cfg.contact.reserve_frozen_points = false;
  return cfg;
}

// The flange contact angle of the profile geometry alone: the rigid S1002/60E2 wheelset in
// quasi-static contact (z, roll solved, no yaw) just past the flange touch (6.475 mm,
// tests/model/contact/second_point_test.cpp), the right wheel's contact with angle > 1 rad.
double rigid_flange_angle(const model::SystemConfig& cfg) {
  const auto ws = model::make_wheelset_geometry(cfg.wheel_profile, cfg.rail_profile, cfg.geometry);
  const auto qs = model::solve_quasi_static(ws, 6.6e-3, 0.0);
  double angle = 0, gap = 1e300;
  for (int i = 0; i < qs.right.count; ++i) {
    const auto& p = qs.right.points[static_cast<std::size_t>(i)];
    if (p.contact_angle > kFlange && p.gap < gap) gap = p.gap, angle = p.contact_angle;
  }
  return angle;
}
}  // namespace

TEST_CASE("FE track flange contact: lateral load, flange event, momentum, Jacobian",
          "[system][fe][flange][events]") {
  // 5 m/s^2 exceeds what creep can hold (mu g = 2.9 m/s^2, mu = 0.3): the vehicle slides
  // right until the right flanges take the rest (flange touch at ~0.14 s).
  const double a_y = 5.0, t_end = 0.2;
  const auto cfg = fe_flange_config(a_y, t_end);
  model::VehicleTrackSystem sys(cfg);
  const auto& veh = sys.vehicle();
  const int nq = sys.num_q();
  // The tolerances of the paper cases (rtol 1e-5, atol 1e-8) with the run layer's rule.
  solvers::IdaIntegrator ida(test::coupled_ida_options(sys, 1e-5, 1e-8));
  solvers::SolveRequest req;
  req.t_end = t_end;
  for (int i = 1; i <= static_cast<int>(std::lround(t_end / 1e-3)); ++i)
    req.output_times.push_back(i * 1e-3);
  double n_flange = 0, angle = 0, momentum_error = 0, load_total = 0;
  double rail_torsion = 0;  // rail roll under the most loaded flange [rad]
  double rail_v = 0, ws_y = 0, ws_roll = 0, ws_yaw = 0, wheel_lateral = 0;
  // Track, lateral: the rows of the lateral translations (rails, sleepers) of M v' + C v + K q
  // sum to the lateral load the track receives (internal springs cancel; the Hermite
  // translation shape functions of a rail element sum to 1, so the consistent nodal loads
  // of a point force sum to the force).
  const model::TrackModel& track = *sys.track();
  const int t0 = sys.track_offset(), nt = track.size();
  std::vector<int> lateral;
  for (const char* sl : {"rail.l.y", "rail.r.y", "sleeper.y"})
    for (int d : track.layout().slice(sl)) lateral.push_back(d);
  double track_error = 0, t_worst = 0;
  Eigen::VectorXd lin(nt);
  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    double fy = 0, inertia = 0, load = 0;
    for (int c = 0; c < 8 * sys.points_per_wheel(); ++c) {
      model::WheelContactState st;
      if (!sys.contact_state(t, y, c, st)) continue;
      fy += st.force_track[1];
      if (st.contact_angle > kFlange && st.normal_force > n_flange) {
        n_flange = st.normal_force, angle = st.contact_angle;
        model::RailPoint rp;
        const double x =
            cfg.start_position + veh.wheel_contact_point((c % 8) / 2 + 1, 0).x() + cfg.speed * t;
        if (sys.track()->rail_point(c % 2 ? model::Rail::right : model::Rail::left, x, rp,
                                    sys.track_offset())) {
          rail_torsion = 0, rail_v = 0;
          for (int i = 0; i < model::kRailPointDofs; ++i) {
            const double qi = y[static_cast<std::size_t>(rp.dofs[static_cast<std::size_t>(i)])];
            rail_torsion += rp.h(3, i) * qi, rail_v += rp.h(1, i) * qi;
          }
          const auto& b = veh.wheelset_dofs((c % 8) / 2 + 1);
          ws_y = y[static_cast<std::size_t>(b.index[model::BodyDofs::kY])];
          ws_roll = y[static_cast<std::size_t>(b.index[model::BodyDofs::kRoll])];
          ws_yaw = y[static_cast<std::size_t>(b.index[model::BodyDofs::kYaw])];
        }
        wheel_lateral = 0;  // lateral force of this wheel on its rail, all points [N]
        for (int k = 0; k < sys.points_per_wheel(); ++k) {
          model::WheelContactState sk;
          if (sys.contact_state(t, y, c % 8 + 8 * k, sk)) wheel_lateral -= sk.force_track[1];
        }
      }
    }
    for (int b = 0; b < 7; ++b) {
      const int iy = veh.body(b).index[model::BodyDofs::kY];
      inertia += veh.body_mass(b) * yp[static_cast<std::size_t>(nq + iy)];
      load += veh.body_mass(b) * a_y;
    }
    load_total = load;
    if (std::abs(fy + load - inertia) > momentum_error)
      momentum_error = std::abs(fy + load - inertia), t_worst = t;
    Eigen::Map<const Eigen::VectorXd> qt(y.data() + t0, nt), vt(y.data() + nq + t0, nt),
        at(yp.data() + nq + t0, nt);
    lin = track.mass() * at;
    lin += track.damping() * vt;
    lin += track.stiffness() * qt;
    double track_lateral = 0;
    for (int d : lateral) track_lateral += lin(d);
    track_error = std::max(track_error, std::abs(track_lateral + fy));  // rails get -F_y
    return true;
  };
  const auto res = ida.solve(sys, req);
  int switches = 0, activations = 0;
  for (const auto& e : res.events) {
    switches += e.action == model::EventAction::Reinitialise;
    for (int w = 0; w < 8; ++w) activations += e.direction[static_cast<std::size_t>(8 + w)] < 0;
  }
  const double ref_angle = rigid_flange_angle(cfg);
  INFO(res.stats.to_string() << "; events " << res.events.size() << ", switches " << switches
                             << ", activations " << activations << ", window moves "
                             << sys.window_moves() << ", pattern switches "
                             << sys.pattern_switches() << ", max flange force " << n_flange
                             << " N at " << angle * 180 / M_PI << " deg (rigid geometry "
                             << ref_angle * 180 / M_PI << " deg, rail roll " << rail_torsion
                             << " rad, wheel on rail F_y " << wheel_lateral << " N, rail v "
                             << rail_v << " m, ws y " << ws_y << " roll " << ws_roll << " yaw "
                             << ws_yaw << "), momentum error " << momentum_error
                             << " N (t = " << t_worst << " s) of " << load_total
                             << " N load, track lateral balance error " << track_error << " N");
  CHECK_THAT(res.t, WithinAbs(t_end, 1e-12));  // the run reaches t_end
  CHECK(activations >= 1);                     // the flange event fired
  CHECK(n_flange > 1e4);                       // the flange carries load [N]
  // Contact angle of the loaded flange point vs the rigid-rail profile geometry (69.2 deg
  // at the quasi-static touch; the S1002 flank is 70 deg, EN 13715): on the FE track the rail
  // rolls under the flange (measured 12.8 mrad = 0.73 deg, turning the rail profile and so
  // the contact normal) and the wheelset yaws (3.6 mrad); 1.2 deg bounds both (measured
  // 70.01 deg, 0.82 deg from the reference; the rigid-rail run gives 70.03 deg).
  REQUIRE(ref_angle > 65.0 * M_PI / 180);
  CHECK_THAT(angle, WithinAbs(ref_angle, 1.2 * M_PI / 180));
  // Whole vehicle, lateral momentum (suspension forces are internal; the rails are outside):
  // sum of contact forces + load = sum m y''. IDA solves F_v = 0 to its Newton tolerance
  // and y'' comes from its interpolant at rtol 1e-5, with forces up to ~1e5 N at the
  // flange impact: 1e-3 of the applied load (2.2e5 N) bounds it (measured 184 N).
  CHECK(momentum_error < 1e-3 * load_total);
  // Track, lateral (actio = reactio at every contact point: the rails receive exactly minus
  // the forces on the wheels): the same Newton and interpolation tolerance, 1e-3 of the load.
  CHECK(track_error < 1e-3 * load_total);
  CHECK(sys.dropped_loaded_contacts() == 0);
  // No chatter: every switch needs 0.1 mm of gap travel (or a fold).
  CHECK(switches <= 40);
  // Every pattern change is a window move or an active-set switch, and IDA re-analysed.
  CHECK(sys.pattern_revision() == static_cast<std::uint64_t>(sys.window_moves()) +
                                      static_cast<std::uint64_t>(sys.pattern_switches()));
  CHECK(sys.pattern_switches() >= 1);
  CHECK(res.stats.symbolic_factorisations >= 2);

  // End state: flanging wheels with two active points (tread + flange) on the FE track.
  int two_point = 0;
  for (int w = 0; w < 8; ++w) two_point += sys.active_points(w) >= 2;
  REQUIRE(two_point >= 1);
  // Frozen slots reserve only their diagonal: each frozen s column has one entry.
  const auto& pat = sys.jacobian_pattern();
  const int s0 = 2 * nq;
  int frozen = 0;
  for (int c = 8; c < 8 * sys.points_per_wheel(); ++c) {
    model::WheelContactState st;
    REQUIRE(sys.contact_state(res.t, res.y, c, st));
    if (st.gap != 1.0) continue;  // contact_state of a frozen slot: gap exactly 1 m
    ++frozen;
    for (int i = 0; i < 4; ++i) {
      const auto j = static_cast<std::size_t>(s0 + 4 * c + i);
      CHECK(pat.col_ptr()[j + 1] - pat.col_ptr()[j] == 1);
    }
  }
  CHECK(frozen >= 1);
  std::vector<double> y = res.y, yp = res.yp;
  // Central FD with h = 1e-7 against the model's forward-difference blocks: 2e-3, as on
  // rigid rails (rigid_track_test.cpp: truncation of the Hertz delta^(3/2) at the FD step).
  const double err = test::jacobian_error(sys, res.t, y, yp, 1e3, 1e-7);
  INFO("Jacobian max relative error " << err);
  // 1e-2: the loaded flange (26 kN) makes the truncation of the model's forward-difference
  // blocks (step 1e-8) the largest error, and it depends on the state the run reaches:
  // measured 2.6e-3, 3.3e-3 (a 0.22 s run, the same with reference steps 1e-6, 1e-7 and 3e-8)
  // and 5.1e-3 (after the residual's summation order changed). A missing coupling (e.g. a
  // flange point's rail window) gives O(1).
  CHECK(err < 1e-2);
  const auto chk = model::check_jacobian(sys, res.t, y, yp, 1e3, 2e-3, 1e-6);
  INFO(chk.summary());
  CHECK(chk.outside_count == 0);  // every coupling of the active points is in the pattern
}

namespace {
// Mean flange normal force of the right (flanging) wheels over [t_from, t_end] and the mean
// flange contact angle (force-weighted), on rigid rails or the FE track.
struct QuasiStaticFlange {
  double force = 0, angle = 0, t = 0;
  double lateral_right = 0, lateral_left = 0;  // mean lateral force of the wheels on the rails [N]
  long dropped = 0;
};
QuasiStaticFlange quasi_static_flange(bool fe, double a_y, double t_from, double t_end) {
  auto cfg = fe_flange_config(a_y, t_end);
  if (!fe) cfg.track = model::TrackConfig{}, cfg.start_position = 0;
  model::VehicleTrackSystem sys(cfg);
  solvers::IdaIntegrator ida(test::coupled_ida_options(sys, 1e-5, 1e-8));
  solvers::SolveRequest req;
  req.t_end = t_end;
  for (int i = 1; i <= static_cast<int>(std::lround(t_end / 1e-3)); ++i)
    req.output_times.push_back(i * 1e-3);
  QuasiStaticFlange out;
  double nf = 0, moment = 0;
  int samples = 0;
  req.observer = [&](double t, std::span<const double> y, std::span<const double>) {
    if (t < t_from - 1e-12) return true;
    ++samples;
    for (int c = 0; c < 8 * sys.points_per_wheel(); ++c) {
      model::WheelContactState st;
      if (c % 2 == 1 && sys.contact_state(t, y, c, st)) {
        out.lateral_right -= st.force_track[1];
        if (st.contact_angle > kFlange)
          nf += st.normal_force, moment += st.normal_force * st.contact_angle;
      } else if (c % 2 == 0 && sys.contact_state(t, y, c, st)) {
        out.lateral_left -= st.force_track[1];
      }
    }
    return true;
  };
  const auto res = ida.solve(sys, req);
  out.t = res.t;
  out.force = nf / std::max(samples, 1);
  out.lateral_right /= std::max(samples, 1), out.lateral_left /= std::max(samples, 1);
  out.angle = nf > 0 ? moment / nf : 0;
  out.dropped = sys.dropped_loaded_contacts();
  return out;
}
}  // namespace

TEST_CASE("FE track flange contact: quasi-static lateral load sharing as on rigid rails",
          "[system][fe][flange][.][slow]") {
  // a_y = 3.5 m/s^2 (as the rigid-rail test) for 0.5 s: flange touch at ~0.2 s, then the
  // flanges carry the load creep cannot hold. Mean over the last 0.1 s.
  const double a_y = 3.5, t_end = 0.5, t_from = 0.4;
  const auto fe = quasi_static_flange(true, a_y, t_from, t_end);
  const auto rigid = quasi_static_flange(false, a_y, t_from, t_end);
  INFO("mean flange force of the right wheels: FE "
       << fe.force << " N at " << fe.angle * 180 / M_PI << " deg, rigid " << rigid.force << " N at "
       << rigid.angle * 180 / M_PI << " deg; lateral right/left: FE " << fe.lateral_right << " / "
       << fe.lateral_left << " N, rigid " << rigid.lateral_right << " / " << rigid.lateral_left
       << " N");
  CHECK_THAT(fe.t, WithinAbs(t_end, 1e-12));
  CHECK_THAT(rigid.t, WithinAbs(t_end, 1e-12));
  CHECK(fe.dropped == 0);
  CHECK(rigid.force > 1e4);
  CHECK(fe.force > 5e3);  // the flanges carry load on the FE track too [N]
  // The right (flanging) wheels take the lateral load on both tracks (the balance: sum F_y =
  // load - inertia); the vehicle's remaining lateral acceleration over the window differs by
  // a few % of the load between the two transients: 5 %. (Measured 154.9 vs 158.0 kN.) How
  // the wheel splits it between its points differs: on the FE track the flange (> 1 rad)
  // carries a third of the rigid-rail flange force, the rest passes through the other points
  // and creep (not analysed yet, docs/coupled-model.md).
  CHECK_THAT(fe.lateral_right, WithinRel(rigid.lateral_right, 0.05));
  // Rail roll under the flange (~13 mrad at 26 kN, the first test) turns the angle: 1.2 deg.
  CHECK_THAT(fe.angle, WithinAbs(rigid.angle, 1.2 * M_PI / 180));
}
