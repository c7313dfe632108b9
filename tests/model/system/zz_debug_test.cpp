#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include "model/excitation/harmonic.hpp"
#include "model/profiles/standard_profiles.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/vehicle/vehicle.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"
using namespace railflex;
TEST_CASE("debug flange", "[.debug]") {
  auto cfg = test::rigid_track_config(30.0);
  cfg.rail_profile = model::rail_60e2(cfg.geometry.inclination);
  std::vector<double> y0;
  {
    model::VehicleTrackSystem free(cfg);
    y0.assign(free.static_state().begin(), free.static_state().end());
  }
  cfg.lateral_acceleration = std::atof(std::getenv("AY"));
  model::VehicleTrackSystem sys(cfg);
  sys.set_initial_state(y0);
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-6, opt.atol = 1e-10;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = std::atof(std::getenv("TEND"));

  req.observe_steps = true;
  long k = 0;
  req.observer = [&](double t, std::span<const double> y, std::span<const double>) {
    if (k++ % 200 == 0) {
      std::printf("t %.5f", t);
      for (int c : {1, 9, 3, 11}) {
        model::WheelContactState st;
        sys.contact_state(t, y, c, st);
        std::printf(" | c%d g %.2e N %.0f a %.2f yw %.1f k %.2f", c, st.gap, st.normal_force, st.contact_angle, st.y_wheel * 1e3, st.relative_curvature);
      }
      std::printf("\n");
    }
    return true;
  };
  try {
    const auto res = ida.solve(sys, req);
    for (const auto& e : res.events) {
      std::printf("event t %.6f act %d:", e.t, (int)e.action);
      for (int i = 0; i < 56; ++i) if (e.direction[i]) std::printf(" r%d.w%d%+d", i / 8, i % 8, e.direction[i]);
      std::printf("\n");
    }
  } catch (const std::exception& ex) { std::printf("%s\n", ex.what()); }
}
