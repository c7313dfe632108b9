// The coupled model on the FE ballasted track (docs/coupled-model.md, "FE track").
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "model/dae/fd_jacobian.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/track/track_model.hpp"
#include "model/vehicle/vehicle.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("FE track: static load, rest residual and Jacobian", "[system][fe]") {
  const auto cfg = test::fe_track_config(40, 83.333, 2.0);
  model::VehicleTrackSystem sys(cfg);
  const std::size_t n = sys.size();
  std::vector<double> y(n), yp(n), r(n);
  sys.initial_guess(y, yp);
  INFO("static Newton iterations " << sys.static_iterations() << ", residual "
                                   << sys.static_residual() << ", n = " << n);
  const auto& p = cfg.vehicle;
  const double share = (p.carbody.mass + 2 * p.bogie.mass + 4 * p.wheelset.mass) / 8 * p.gravity;
  for (int c = 0; c < sys.num_contacts(); ++c) {
    // Wheel load: all its contact points (S1002 on 60E1 1:40 is two-point when centred).
    double load = 0;
    for (int k = 0; k < sys.points_per_wheel(); ++k) {
      model::WheelContactState st;
      REQUIRE(sys.contact_state(0.0, y, c + 8 * k, st));
      load -= st.force_track[2];
    }
    // 0.5 %: the accuracy required of the static wheel loads (as on rigid rails).
    CHECK_THAT(load, WithinRel(share, 0.005));
  }
  REQUIRE(sys.residual(0.0, y, yp, r));
  double rmax = 0;
  int imax = 0;
  for (int i = 0; i < sys.num_q(); ++i)
    if (std::abs(r[sys.num_q() + i]) > rmax) rmax = std::abs(r[sys.num_q() + i]), imax = i;
  INFO("max residual " << rmax << " at " << sys.variable_name(imax));
  // Round-off of the force rows (track stiffness ~1e8..1e10 N/m times displacements ~1e-3 m,
  // summed over a few terms): 1e-9 of the car-body weight, as on the rigid track.
  CHECK(rmax < 1e-9 * p.carbody.mass * p.gravity);
  const auto chk = model::check_jacobian(sys, 0.0, y, yp, 1e3, 2e-3, 1e-6);
  INFO(chk.summary());
  // As on the rigid track (rigid_track_test.cpp): the checker's central step meets the Hertz
  // law delta^(3/2) and the gap's second-order dependence on s; 5e-3 bounds that truncation.
  CHECK(chk.max_rel_error < 5e-3);
  CHECK(chk.outside_count == 0);  // every coupling, rail windows included, is in the pattern
}

namespace {
// |DFT| of samples x (uniform, step dt) at frequency f.
double dft_amplitude(const std::vector<double>& x, double dt, double f) {
  double re = 0, im = 0, mean = 0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double ph = 2 * M_PI * f * static_cast<double>(k) * dt;
    re += (x[k] - mean) * std::cos(ph), im -= (x[k] - mean) * std::sin(ph);
  }
  return 2 * std::hypot(re, im) / static_cast<double>(x.size());
}
}  // namespace

TEST_CASE("FE track: sleeper passing dominates the wheel load, windows move", "[system][fe]") {
  // 300 km/h over 0.6 m bays: f_s = V / 0.6 = 138.9 Hz. Rail loss factor 0.02 (the preset's).
  const double v = 83.333;
  auto cfg = test::fe_track_config(70, v, 4.0);
  cfg.track.params.rail_loss_factor = 0.02;
  model::VehicleTrackSystem sys(cfg);
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-5, opt.atol = 1e-8;
  opt.error_control = solvers::ErrorControl::ExcludeAlgebraic;
  solvers::IdaIntegrator ida(opt);
  const double fs = v / cfg.track.params.sleeper_spacing, ts = 1.0 / fs;
  // Start transient ~5 ms (the static state lacks the moving-load rail velocities); then
  // three whole sleeper periods, sampled at 20 kHz.
  const double t_start = 0.008, dt = 5e-5;
  const int samples = static_cast<int>(std::round(3 * ts / dt));
  solvers::SolveRequest req;
  req.t_end = t_start + samples * dt;
  for (int k = 0; k <= samples; ++k) req.output_times.push_back(t_start + k * dt);
  std::vector<double> force;
  std::vector<double> out(sys.output_names().size());
  const auto names = sys.output_names();
  const auto col = static_cast<std::size_t>(
      std::find(names.begin(), names.end(), "w1l_vertical_force") - names.begin());
  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    sys.outputs(t, y, yp, out);
    force.push_back(out[col]);
    return true;
  };
  const auto res = ida.solve(sys, req);
  INFO(res.stats.to_string() << ", window moves " << sys.window_moves());
  REQUIRE(force.size() == static_cast<std::size_t>(samples + 1));
  force.pop_back();  // exactly three periods
  const double a_s = dft_amplitude(force, dt, fs);
  // The sleeper-passing line stands above its neighbouring bins (fs/3 apart: a window of
  // three periods has no leakage for periodic content). The bin fs/3 (46 Hz) is left out: the
  // start transient (wheelset-on-track and bogie modes) still rings there after 8 ms; the
  // full 2 Hz spectral check on the paper case is the [slow] test below.
  const double a_lo = dft_amplitude(force, dt, 2 * fs / 3),
               a_hi = dft_amplitude(force, dt, 4 * fs / 3);
  INFO("amplitude at fs " << a_s << " N, 2fs/3 " << a_lo << ", 4fs/3 " << a_hi);
  CHECK(a_s > 1.5 * a_lo);
  CHECK(a_s > 1.5 * a_hi);
  // The windows followed the wheels (2.5 m travelled; a window spans ~1.4 m).
  CHECK(sys.window_moves() >= 2);
}

TEST_CASE("FE track: energy does not grow (normal contact, near-zero speed)",
          "[system][fe][energy]") {
  auto cfg = test::fe_track_config(40, 1e-3, 2.0);
  cfg.contact.tangential = false;
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  const auto& L = sys.vehicle().layout();
  y[sys.num_q() + L.index("ws1.z")] += 0.02;  // 20 mm/s downward kick of the first wheelset
  sys.set_initial_state(y);
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-7, opt.atol = 1e-10;
  opt.error_control = solvers::ErrorControl::ExcludeAlgebraic;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = 0.02;
  for (int k = 0; k <= 40; ++k) req.output_times.push_back(k * 5e-4);
  std::vector<double> e;
  req.observer = [&](double t, std::span<const double> yy, std::span<const double>) {
    e.push_back(sys.energy(t, yy));
    return true;
  };
  ida.solve(sys, req);
  // Suspension and track dampers only dissipate; the contact (Hertz potential, consistent
  // nodal loads) is conservative: energy never rises above its start (a wrong rail torsion
  // lever gave +1000 J in 4 ms). 1e-3 J: integration error at rtol 1e-7 on ~4e4 J.
  REQUIRE(e.size() == 41);
  for (double x : e) CHECK(x <= e.front() + 1e-3);
  CHECK(e.back() < e.front());
}
