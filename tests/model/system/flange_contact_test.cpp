// Extra (flange) contact points of the coupled model on rigid rails
// (docs/coupled-model.md, "Contact events"): a lateral load larger than the creep forces
// can hold drives the wheelsets into flange contact. The flange event fires, the flange
// carries load at the S1002 flange angle, the whole vehicle's lateral momentum balance
// holds, and the run reaches t_end without chatter.

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "model/dae/fd_jacobian.hpp"
#include "model/excitation/harmonic.hpp"
#include "model/profiles/standard_profiles.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/vehicle/vehicle.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
constexpr double kFlange = 1.0;  // contact angle of a flange point [rad]

// S1002 on 60E2 (1:40): the flange is a separate contact point before it touches
// (tests/model/contact/second_point_test.cpp). 30 m/s.
model::SystemConfig flange_config() {
  auto cfg = test::rigid_track_config(30.0);
  cfg.rail_profile = model::rail_60e2(cfg.geometry.inclination);
  return cfg;
}

struct FlangeRun {
  solvers::SolveResult res;
  double n_flange_max = 0, angle_at_max = 0;  // largest flange normal force [N], its angle
  double momentum_error = 0;                  // max |sum F_y + sum m a_y - sum m y''| [N]
  int switches = 0, activations = 0;
  long dropped = 0, folds = 0, searches = 0;
  int flanging_at_end = 0;  // right wheels with a loaded flange point at t_end
};

// The vehicle starts centred (static equilibrium under gravity); from t = 0 a uniform
// lateral acceleration load a_y acts to the right (SystemConfig::lateral_acceleration).
FlangeRun run_lateral_load(double a_y, double t_end, bool rail_60e1 = false) {
  auto cfg = rail_60e1 ? test::rigid_track_config(30.0) : flange_config();
  cfg.lateral_acceleration = a_y;
  model::VehicleTrackSystem sys(cfg);
  const auto& veh = sys.vehicle();
  FlangeRun out;
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-6, opt.atol = 1e-10;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = t_end;
  for (int i = 1; i <= static_cast<int>(std::lround(t_end / 1e-3)); ++i)
    req.output_times.push_back(i * 1e-3);
  const int nq = sys.num_q();
  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    double fy = 0, inertia = 0, load = 0;
    for (int c = 0; c < 8 * sys.points_per_wheel(); ++c) {
      model::WheelContactState st;
      if (!sys.contact_state(t, y, c, st)) continue;
      fy += st.force_track[1];
      if (st.contact_angle > kFlange && st.normal_force > out.n_flange_max)
        out.n_flange_max = st.normal_force, out.angle_at_max = st.contact_angle;
    }
    for (int b = 0; b < 7; ++b) {
      const int iy = veh.body(b).index[model::BodyDofs::kY];
      inertia += veh.body_mass(b) * yp[static_cast<std::size_t>(nq + iy)];
      load += veh.body_mass(b) * a_y;
    }
    out.momentum_error = std::max(out.momentum_error, std::abs(fy + load - inertia));
    return true;
  };
  out.res = ida.solve(sys, req);
  for (const auto& e : out.res.events) {
    for (int w = 0; w < 8; ++w) out.activations += e.direction[static_cast<std::size_t>(8 + w)] < 0;
    out.switches += e.action == model::EventAction::Reinitialise;
  }
  out.dropped = sys.dropped_loaded_contacts();
  out.folds = sys.fold_jumps();
  out.searches = sys.candidate_searches();
  for (int w = 1; w < 8; w += 2) {
    bool f = false;
    for (int k = 0; k < sys.points_per_wheel(); ++k) {
      model::WheelContactState st;
      if (sys.contact_state(out.res.t, out.res.y, w + 8 * k, st))
        f = f || (st.normal_force > 0 && st.contact_angle > kFlange);
    }
    out.flanging_at_end += f;
  }
  return out;
}
}  // namespace

TEST_CASE("flange contact: a lateral load beyond creep saturation drives the wheels to the flange",
          "[system][flange][events]") {
  // 3.5 m/s^2 exceeds what creep can hold (mu g = 2.9 m/s^2 with mu = 0.3), so the
  // vehicle slides right until the right flanges take the rest.
  const double a_y = 3.5;
  const FlangeRun r = run_lateral_load(a_y, 0.5);
  const auto& p = test::rigid_track_config().vehicle;
  const double weight = (p.carbody.mass + 2 * p.bogie.mass + 4 * p.wheelset.mass) * p.gravity;
  INFO(r.res.stats.to_string() << "; events " << r.res.events.size() << ", switches " << r.switches
                               << ", activations " << r.activations << ", fold jumps " << r.folds
                               << ", candidate searches " << r.searches << ", max flange force "
                               << r.n_flange_max << " N at " << r.angle_at_max * 180 / M_PI
                               << " deg, momentum error " << r.momentum_error << " N");
  CHECK_THAT(r.res.t, WithinAbs(0.5, 1e-12));  // the run reaches t_end
  CHECK(r.activations >= 1);                   // the flange event fired
  CHECK(r.n_flange_max > 1e4);                 // the flange carries load [N]
  // S1002 flange flank 70 deg (EN 13715) on the 60E2 gauge corner: the contact angle of
  // the loaded flange point (the quasi-static touch in second_point_test: 70.0 deg).
  CHECK(r.angle_at_max > 65.0 * M_PI / 180);
  CHECK(r.angle_at_max < 72.0 * M_PI / 180);
  CHECK(r.flanging_at_end >= 2);
  // Whole vehicle, lateral momentum (suspension forces are internal): sum of contact forces
  // + load = sum m y''. IDA solves F_v = 0 to its Newton tolerance, far below 1e-4 of the
  // vehicle weight.
  CHECK(r.momentum_error < 1e-4 * weight);
  // No chatter: switches at positive gaps need 0.1 mm of gap travel to be undone; the
  // count stays small (a few per wheel and 0.1 s).
  CHECK(r.switches <= 80);
  CHECK(r.dropped == 0);
}

TEST_CASE("flange contact: on 60E1 the conformal tread and flange-root folds are switched",
          "[system][flange][events]") {
  // S1002 on 60E1 is two-point on the tread when centred and its points fold away
  // (k_w + k_r -> 0) as the wheelset shifts (tests/model/contact/second_point_test.cpp);
  // the fold roots hand the load to the neighbouring point before Newton loses it.
  const FlangeRun r = run_lateral_load(3.5, 0.5, true);
  INFO(r.res.stats.to_string() << "; events " << r.res.events.size() << ", switches " << r.switches
                               << ", fold jumps " << r.folds << ", candidate searches "
                               << r.searches << ", momentum error " << r.momentum_error << " N");
  CHECK_THAT(r.res.t, WithinAbs(0.5, 1e-12));
  CHECK(r.folds >= 1);
  // Bounded: the conformal 60E1 tread folds often (measured 19-71 across builds, the impacts
  // make the trajectory sensitive); chattering switches would number thousands.
  CHECK(r.switches <= 150);
  CHECK(r.dropped == 0);
  CHECK(r.momentum_error < 1e-4 * 4.4e5);  // 1e-4 of the vehicle weight (~4.4e5 N)
}

TEST_CASE("flange contact: a large alignment irregularity drives the wheels against the flanges",
          "[system][flange][events]") {
  // Alignment 8 mm at 8 m (faded in over 2 m) at 30 m/s on S1002/60E2: the rails swing by
  // 8 mm in 0.13 s, a lateral rail acceleration of A (2 pi V / lambda)^2 = 4.4 m/s^2 that
  // creep steering cannot follow, so the flanges must push the wheelsets.
  auto cfg = flange_config();
  model::HarmonicParams hp;
  hp.component = model::Component::kAlignment;
  hp.wavelength = 8.0, hp.amplitude = 8e-3, hp.x_start = 0.0, hp.fade_in = 2.0;
  cfg.irregularity = std::make_shared<model::HarmonicIrregularity>(hp);
  cfg.start_position = -0.2 - model::Vehicle(cfg.vehicle).wheel_contact_point(1, 0).x();
  model::VehicleTrackSystem sys(cfg);
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-6, opt.atol = 1e-10;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = 0.3;
  double n_flange = 0, angle = 0;
  for (int i = 1; i <= 300; ++i) req.output_times.push_back(i * 1e-3);
  req.observer = [&](double t, std::span<const double> y, std::span<const double>) {
    for (int c = 0; c < 8 * sys.points_per_wheel(); ++c) {
      model::WheelContactState st;
      if (sys.contact_state(t, y, c, st) && st.contact_angle > kFlange &&
          st.normal_force > n_flange)
        n_flange = st.normal_force, angle = st.contact_angle;
    }
    return true;
  };
  const auto res = ida.solve(sys, req);
  int switches = 0;
  for (const auto& e : res.events) switches += e.action == model::EventAction::Reinitialise;
  INFO(res.stats.to_string() << "; events " << res.events.size() << ", switches " << switches
                             << ", fold jumps " << sys.fold_jumps() << ", max flange force "
                             << n_flange << " N at " << angle * 180 / M_PI << " deg");
  CHECK_THAT(res.t, WithinAbs(req.t_end, 1e-12));
  CHECK(n_flange > 1e4);             // [N]
  CHECK(angle > 65.0 * M_PI / 180);  // S1002 flange flank 70 deg, as above
  CHECK(angle < 72.0 * M_PI / 180);
  // Bounded: every switch needs 0.1 mm of gap travel (or a fold); measured 43 over 8 wheels.
  CHECK(switches <= 80);
  CHECK(sys.dropped_loaded_contacts() == 0);
}
