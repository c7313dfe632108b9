#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "model/dae/fd_jacobian.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/vehicle/vehicle.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("static load per wheel equals the mass share times g", "[system]") {
  const auto cfg = test::rigid_track_config();
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  const auto& p = cfg.vehicle;
  // Symmetric vehicle (carbody_cg_x = 0): every wheel carries 1/8 of the total weight.
  const double share = (p.carbody.mass + 2 * p.bogie.mass + 4 * p.wheelset.mass) / 8 * p.gravity;
  INFO("static Newton iterations " << sys.static_iterations() << ", residual "
                                   << sys.static_residual());
  for (int c = 0; c < sys.num_contacts(); ++c) {
    model::WheelContactState st, st2;
    REQUIRE(sys.contact_state(0.0, y, c, st));
    REQUIRE(sys.contact_state(0.0, y, c + 8, st2));  // second point (zero when inactive)
    // Vertical force on the rail in the track frame, both points of the wheel (S1002 on
    // 60E1 1:40 touches at two tread points when centred, docs/contact-geometry.md), to
    // 0.5 %: the accuracy required of the static wheel loads (the static solve itself
    // converges to a residual ~1e-12 of the weight).
    CHECK_THAT(-st.force_track[2] - st2.force_track[2], WithinRel(share, 0.005));
    CHECK(st.gap < 0);
  }
}

TEST_CASE("rest state: residual at round-off and nothing moves", "[system]") {
  const auto cfg = test::rigid_track_config();
  model::VehicleTrackSystem sys(cfg);
  const std::size_t n = sys.size();
  std::vector<double> y(n), yp(n), r(n);
  sys.initial_guess(y, yp);
  REQUIRE(sys.residual(0.0, y, yp, r));
  const double load = cfg.vehicle.carbody.mass * cfg.vehicle.gravity;
  double rmax_force = 0, rmax_geom = 0;
  for (int i = 0; i < sys.num_q(); ++i)
    rmax_force = std::max(rmax_force, std::abs(r[sys.num_q() + i]));
  for (std::size_t i = 2 * sys.num_q(); i < n; ++i) rmax_geom = std::max(rmax_geom, std::abs(r[i]));
  // Round-off of forces ~1e5 N summed over a few terms: 1e-9 relative to the car-body weight.
  CHECK(rmax_force < 1e-9 * load);
  // g has units of m (and -): Newton tolerance 1e-13 m (static solve stops on steps < 1e-13).
  CHECK(rmax_geom < 1e-12);

  solvers::IntegratorOptions opt;
  opt.rtol = 1e-6, opt.atol = 1e-9;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = 0.05;
  const auto res = ida.solve(sys, req);
  double dq = 0;
  for (int i = 0; i < sys.num_q(); ++i) dq = std::max(dq, std::abs(res.y[i] - y[i]));
  INFO(res.stats.to_string());
  // Nothing moves: displacement drift below the absolute tolerance scale (atol 1e-9 m).
  CHECK(dq < 1e-8);
}

TEST_CASE("Jacobian agrees with finite differences at a perturbed state", "[system]") {
  auto cfg = test::rigid_track_config();
  model::VehicleTrackSystem sys(cfg);
  const std::size_t n = sys.size();
  std::vector<double> y(n), yp(n);
  sys.initial_guess(y, yp);
  const auto& L = sys.vehicle().layout();
  y[L.index("ws1.y")] += 2e-4;
  y[L.index("ws1.yaw")] += 1e-4;
  y[sys.num_q() + L.index("ws2.y")] += 0.05;
  y[sys.num_q() + L.index("ws3.roll")] += 0.01;
  y[L.index("ws4.z")] -= 5e-6;
  for (int c = 0; c < sys.num_contacts(); ++c) {
    model::WheelContactState st;
    REQUIRE(sys.contact_state(0.0, y, c, st));
    REQUIRE(st.gap < -3e-5);  // penetration scale assumed by the tolerance below
  }
  for (int c = 8; c < 8 * sys.points_per_wheel(); ++c) {
    model::WheelContactState st;
    REQUIRE(sys.contact_state(0.0, y, c, st));
    REQUIRE((st.gap > 0 || st.gap < -2e-5));  // extra points: off, or loaded likewise
  }
  const auto chk = model::check_jacobian(sys, 0.0, y, yp, 1e3, 2e-3, 1e-6);
  INFO(chk.summary());
  CHECK(chk.outside_count == 0);
  // Accuracy against a central difference with h = 1e-7 (m, rad, m/s): truncation
  // (h/delta)^2/24 ~ 1e-6 for delta >= 2e-5 m; round-off ~1e-16 |F| / h ~ 1e-4 N on entries
  // of 1e5..1e9; the model's own forward step (1e-8) meets the Hertz constant's fast change
  // where the extra points of S1002/60E1 sit, on the rail's R80/R13 section joint (measured
  // worst 8.3e-4; the checker's 6e-6 m step even gives 0.19 on d F_z / d s_r there).
  // Hence 2e-3.
  const double err = test::jacobian_error(sys, 0.0, y, yp, 1e3, 1e-7);
  INFO("max relative error (central FD, h = 1e-7) " << err);
  CHECK(err < 2e-3);
}
