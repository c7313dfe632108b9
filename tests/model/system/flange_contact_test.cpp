// Second (flange) contact points of the coupled model on rigid rails
// (docs/coupled-model.md, "Contact events"): a lateral load pushes the wheelsets into
// flange contact; statically the contact forces balance the load, dynamically the
// flange event fires, the flange carries load, and the run reaches t_end without chatter.

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "model/dae/fd_jacobian.hpp"
#include "model/excitation/harmonic.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/vehicle/vehicle.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
constexpr double kLateralAcc = 1.5;  // [m/s^2], +y: toward the right rails
constexpr double kFlange = 1.0;      // contact angle of a flange point [rad]

// S1002 on 60E2 (1:40): the flange is a separate second point before it touches
// (tests/model/contact/second_point_test.cpp).
model::SystemConfig flange_config() {
  auto cfg = test::rigid_track_config(30.0);
  cfg.rail_profile = model::rail_60e2(cfg.geometry.inclination);
  return cfg;
}

double total_mass(const model::VehicleParams& p) {
  return p.carbody.mass + 2 * p.bogie.mass + 4 * p.wheelset.mass;
}
}  // namespace

TEST_CASE("flange contact: static lateral equilibrium under a lateral load", "[system][flange]") {
  auto cfg = flange_config();
  // Normal contact only: no creep force can hold the load (with creep a yawed, crabbing
  // vehicle balances it on the treads), so the normal forces alone must, and the flanges
  // take what the tread's gravitational stiffness cannot.
  cfg.contact.tangential = false;
  cfg.lateral_acceleration = kLateralAcc;
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  INFO("static Newton iterations " << sys.static_iterations() << ", residual "
                                   << sys.static_residual());
  double fy = 0;  // sum of the lateral contact forces on the wheels
  int flanges = 0;
  for (int w = 0; w < 8; ++w) {
    for (int slot = 0; slot < 2; ++slot) {
      model::WheelContactState st;
      REQUIRE(sys.contact_state(0.0, y, w + 8 * slot, st));
      fy += st.force_track[1];
      INFO("wheel " << w << " slot " << slot << ": N " << st.normal_force << " angle "
                    << st.contact_angle << " gap " << st.gap << " y_wheel " << st.y_wheel);
      if (st.normal_force > 0 && st.contact_angle > kFlange) {
        ++flanges;
        CHECK(w % 2 == 1);  // only the right wheels flange under a load to the right
        // S1002 flange flank 70 deg (EN 13715); the contact sits on the flank near the
        // 60E1 gauge corner, where the flank is a little flatter: 65-71 deg.
        CHECK(st.contact_angle > 65.0 * M_PI / 180);
        CHECK(st.contact_angle < 71.0 * M_PI / 180);
      }
    }
  }
  // Each right wheel flanges (as slot 2, next to its tread point).
  CHECK(flanges == 4);
  for (int w = 1; w < 8; w += 2) CHECK(sys.second_point_active(w));
  // Whole vehicle (suspension forces are internal): sum of contact forces = -M a_y. The
  // static residual (< 1e-6 scaled by the car-body weight, ~3e-1 N) bounds the error.
  const double load = total_mass(cfg.vehicle) * kLateralAcc;
  CHECK_THAT(fy, WithinAbs(-load, 1.0));
  CHECK(sys.dropped_loaded_contacts() == 0);
}

TEST_CASE("flange contact: Jacobian with active second points agrees with finite differences",
          "[system][flange]") {
  auto cfg = flange_config();
  cfg.contact.tangential = false;
  cfg.lateral_acceleration = kLateralAcc;
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  const auto chk = model::check_jacobian(sys, 0.0, y, yp, 1e3, 2e-3, 1e-6);
  INFO(chk.summary());
  // As in the rigid-track Jacobian test (tests/model/system/rigid_track_test.cpp): the
  // checker's central step against delta^(3/2) at the loaded points.
  CHECK(chk.max_rel_error < 5e-3);
  CHECK(chk.outside_count == 0);
}

TEST_CASE("flange contact: a large alignment irregularity drives a wheel into flange contact",
          "[system][flange][events]") {
  auto cfg = flange_config();
  // Alignment 8 mm at 8 m (faded in over 2 m) at 30 m/s: the rails swing 8 mm in 0.13 s, a
  // lateral rail acceleration of A (2 pi V / lambda)^2 = 4.4 m/s^2 that creep steering alone
  // cannot follow, so the flange must push the wheelset.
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
  double n_flange_max = 0, angle_at_max = 0;
  for (int i = 1; i <= 300; ++i) req.output_times.push_back(i * 1e-3);
  req.observer = [&](double t, std::span<const double> y, std::span<const double>) {
    for (int c = 0; c < 16; ++c) {
      model::WheelContactState st;
      if (sys.contact_state(t, y, c, st) && st.contact_angle > kFlange &&
          st.normal_force > n_flange_max)
        n_flange_max = st.normal_force, angle_at_max = st.contact_angle;
    }
    return true;
  };
  const auto res = ida.solve(sys, req);
  int activations = 0, switches = 0;
  for (const auto& e : res.events) {
    for (int w = 0; w < 8; ++w) activations += e.direction[static_cast<std::size_t>(8 + w)] < 0;
    switches += e.action == model::EventAction::Reinitialise;
  }
  INFO(res.stats.to_string() << "; events " << res.events.size() << ", switches " << switches
                             << ", activations " << activations << ", candidate searches "
                             << sys.candidate_searches() << ", fold jumps " << sys.fold_jumps()
                             << ", max flange force " << n_flange_max << " N at "
                             << angle_at_max * 180 / M_PI << " deg");
  CHECK_THAT(res.t, WithinAbs(req.t_end, 1e-12));
  CHECK(activations >= 1);
  CHECK(n_flange_max > 1e3);  // the flange carries load [N]
  // S1002 flange flank 70 deg (EN 13715) on the 60E2 gauge corner.
  CHECK(angle_at_max > 65.0 * M_PI / 180);
  CHECK(angle_at_max < 71.0 * M_PI / 180);
  // No chatter: a switch needs the gap to travel h_off - h_on = 0.1 mm; a few per wheel.
  CHECK(switches <= 40);
  CHECK(sys.dropped_loaded_contacts() == 0);
}
