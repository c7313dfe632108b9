#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "io/wheelset_file.hpp"
#include "model/dae/fd_jacobian.hpp"
#include "model/excitation/harmonic.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/vehicle/vehicle.hpp"
#include "model/wheelset/modes.hpp"
#include "solvers/ida_integrator.hpp"
#include "system_fixture.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
model::wheelset::WheelsetModalData crh_modes() {
  auto wc =
      io::load_wheelset_case(std::string(RAILFLEX_SOURCE_DIR) + "/cases/wheelsets/crh380a.toml");
  wc.options.mesh.element_size =
      0.04;  // coarse mesh: the test needs consistent shapes, not accuracy
  wc.options.fmax_hz = 500;
  return model::wheelset::compute_wheelset_modes(wc.geometry, wc.material, wc.options).data;
}

// The CRH380A-type vehicle on rigid rails at `speed` (the wheelset radius of its preset).
model::SystemConfig crh_config(double speed) {
  auto cfg = test::rigid_track_config(speed);
  cfg.vehicle =
      io::load_vehicle_file(std::string(RAILFLEX_SOURCE_DIR) + "/cases/vehicles/crh380a.toml");
  cfg.geometry.r0 = cfg.vehicle.wheel_radius;
  return cfg;
}

// Vertical harmonic irregularity under the leading wheelset: 0.5 m, 0.1 mm, faded in over 1 m.
std::shared_ptr<model::Irregularity> bump() {
  model::HarmonicParams hp;
  hp.wavelength = 0.5, hp.amplitude = 1e-4, hp.x_start = 0.0, hp.fade_in = 1.0;
  return std::make_shared<model::HarmonicIrregularity>(hp);
}

std::vector<double> run(model::VehicleTrackSystem& sys, double t_end, int channel) {
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-7, opt.atol = 1e-10;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = t_end;
  std::vector<double> out(sys.output_names().size()), trace;
  for (int i = 1; i <= 50; ++i) req.output_times.push_back(t_end * i / 50);
  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    sys.outputs(t, y, yp, out);
    trace.push_back(out[static_cast<std::size_t>(channel)]);
    return true;
  };
  ida.solve(sys, req);
  return trace;
}
}  // namespace

TEST_CASE("Model IV with modes pushed to very high frequency reproduces Model I",
          "[system][modes]") {
  auto cfg = crh_config(30.0);
  cfg.irregularity = bump();
  // The leading wheelset starts 0.5 m before the irregularity.
  cfg.start_position = -0.5 - model::Vehicle(cfg.vehicle).wheel_contact_point(1, 0).x();
  model::VehicleTrackSystem rigid(cfg);
  auto modal = crh_modes();
  const auto names = rigid.output_names();
  const int ch =
      static_cast<int>(std::find(names.begin(), names.end(), "w1l_vertical_force") - names.begin());
  const auto ref = run(rigid, 0.04, ch);

  cfg.wheelset.model = model::WheelsetModel::kFull;
  for (auto& m : modal.modes) m.frequency_hz *= 100;  // 12..50 kHz: quasi-static modal response
  cfg.wheelset.modal = modal;
  model::VehicleTrackSystem stiff(cfg);
  REQUIRE(stiff.num_modes_per_wheelset() >= 3);
  const auto got = run(stiff, 0.04, ch);
  REQUIRE(got.size() == ref.size());
  double dmax = 0, fmax = 0, fmin = 1e300;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    dmax = std::max(dmax, std::abs(got[i] - ref[i]));
    fmax = std::max(fmax, ref[i]), fmin = std::min(fmin, ref[i]);
  }
  INFO("max |F_IV - F_I| = " << dmax << " N, dynamic range " << fmax - fmin << " N");
  REQUIRE(fmax - fmin > 100.0);  // the irregularity does excite the wheel force
  // Residual modal flexibility at 100x the frequencies: (f_contact/f_mode)^2 ~ 1e-4 of the
  // modal compliance; 1 % of the dynamic force range bounds it with the integration error.
  CHECK(dmax < 0.01 * (fmax - fmin));
}

TEST_CASE("energy balance over a short undamped run (normal contact only)", "[system][energy]") {
  auto cfg = test::rigid_track_config(30.0);
  auto& p = cfg.vehicle;
  p.primary.cx = p.primary.cy = p.primary.cz = 0;
  p.secondary.cx = p.secondary.cy = p.secondary.cz = 0;
  p.lateral_damper_c = p.yaw_damper_c = 0;
  cfg.contact.tangential = false;
  model::VehicleTrackSystem sys(cfg);
  const std::size_t n = sys.size();
  std::vector<double> y(n), yp(n);
  sys.initial_guess(y, yp);
  // Car body bounce: 0.05 m/s downward.
  y[sys.num_q() + sys.vehicle().layout().index("carbody.z")] = 0.05;
  sys.set_initial_state(y);
  const double e0 = sys.energy(0.0, y);
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-8, opt.atol = 1e-11;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = 0.2;
  const auto res = ida.solve(sys, req);
  const double e1 = sys.energy(res.t, res.y);
  double vmax = 0;
  for (int i = 0; i < sys.num_q(); ++i)
    vmax = std::max(vmax, std::abs(res.y[static_cast<std::size_t>(sys.num_q() + i)]));
  REQUIRE(vmax > 1e-3);  // still moving: nothing dissipated the bounce
  const double ke0 = 0.5 * p.carbody.mass * 0.05 * 0.05;
  INFO("E0 " << e0 << " E1 " << e1 << " kinetic " << ke0);
  // Conservative system (no dampers, no creep, constant C_H on the tread): energy drift
  // bounded by the integrator tolerance; 1e-3 of the injected kinetic energy.
  CHECK_THAT(e1 - e0, WithinAbs(0.0, 1e-3 * ke0));
}

TEST_CASE("forced wheel lift: loss-of-contact event and recovery", "[system][events]") {
  auto cfg = test::rigid_track_config(30.0);
  model::HarmonicParams hp;
  // 1 mm at 0.5 m and 30 m/s: rail acceleration A (2 pi V / lambda)^2 = 142 m/s^2 >> g, so
  // the wheel cannot follow (an unsprung mass on a Hertz spring lifts off).
  hp.wavelength = 0.5, hp.amplitude = 1e-3, hp.x_start = 0.0, hp.fade_in = 0.5;
  cfg.irregularity = std::make_shared<model::HarmonicIrregularity>(hp);
  cfg.start_position = -0.2 - model::Vehicle(cfg.vehicle).wheel_contact_point(1, 0).x();
  model::VehicleTrackSystem sys(cfg);
  solvers::IntegratorOptions opt;
  opt.rtol = 1e-6, opt.atol = 1e-10;
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = 0.06;
  const auto res = ida.solve(sys, req);
  bool lost = false, regained_after = false;
  double t_lost = 0;
  for (const auto& e : res.events) {
    if (!lost && e.direction[0] > 0) lost = true, t_lost = e.t;  // w1l gap rises through 0
    if (lost && e.direction[0] < 0 && e.t > t_lost) regained_after = true;
  }
  INFO(res.stats.to_string() << "; events " << res.events.size());
  CHECK(lost);
  CHECK(regained_after);
  // The run continues after the impacts: it reached the end time.
  CHECK_THAT(res.t, WithinAbs(req.t_end, 1e-12));
}

TEST_CASE("Model IV rolling on a perfect rigid track stays steady (creep is passive)",
          "[system][modes]") {
  // Steady rolling at 300 km/h with creep forces and no excitation: every mode is damped by its
  // modal damping and by the creep forces (linear Kalker acts as a viscous damper, f11/V on the
  // longitudinal rim velocity). A rim velocity left out of the creepage while its creep force
  // still does work on the mode made the third bending mode (360 Hz) self-excite from a kick
  // of 1e-6 into a +-5 kN limit cycle; here a kick of each mode must decay.
  auto cfg = crh_config(83.333);
  cfg.wheelset.model = model::WheelsetModel::kFull;
  cfg.wheelset.modal = crh_modes();
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  for (int j = 0; j < sys.num_modes_per_wheelset(); ++j)
    y[static_cast<std::size_t>(sys.num_q() + sys.modal_index(1, j))] += 1e-3;  // modal velocity
  sys.set_initial_state(y);
  const auto names = sys.output_names();
  const int ch =
      static_cast<int>(std::find(names.begin(), names.end(), "w1l_normal_force") - names.begin());
  const auto f = run(sys, 0.2, ch);
  double early = 0, late = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    (i < f.size() / 2 ? early : late) =
        std::max(i < f.size() / 2 ? early : late, std::abs(f[i] - f.back()));
  INFO("max deviation from the final force: first half " << early << " N, second half " << late
                                                         << " N");
  // Decay: modal damping alone (zeta = 0.01 on every mode) shrinks the slowest mode (bending,
  // 116 Hz) by exp(-zeta w 0.1 s) = 0.48 between the two halves, and passive creep only adds
  // damping: the second half must deviate less than 0.6 of the first (0.53 if the coarse test
  // mesh put that mode at 100 Hz; measured 9.5 N -> 1.4 N; the self-excited mode grew, to kN).
  CHECK(late < 0.6 * early);
}

TEST_CASE("Models II, III, IV and an explicit list retain the intended modes", "[system][modes]") {
  auto cfg = crh_config(83.333);
  cfg.wheelset.modal = crh_modes();
  int umbrella = 0, bending = 0;
  for (const auto& m : cfg.wheelset.modal->modes)
    (m.kind == model::wheelset::ModeKind::umbrella ? umbrella : bending) +=
        m.kind == model::wheelset::ModeKind::umbrella ||
        m.kind == model::wheelset::ModeKind::bending;
  REQUIRE(umbrella > 0);
  REQUIRE(bending > 0);
  auto count = [&](model::WheelsetModel m, std::vector<int> list = {}) {
    cfg.wheelset.model = m;
    cfg.wheelset.modes = std::move(list);
    const model::VehicleTrackSystem sys(cfg);
    const auto names = sys.output_names();
    // One channel ws<k>_mode<j> per retained mode and wheelset.
    const auto channels = std::count_if(
        names.begin(), names.end(), [](const std::string& s) { return s.starts_with("ws1_mode"); });
    CHECK(channels == sys.num_modes_per_wheelset());
    return sys.num_modes_per_wheelset();
  };
  // The modal data's own classification (umbrella: axisymmetric web modes; bending: harmonic 1
  // axle modes, docs/flexible-wheelset.md) decides; torsion and axial modes stay out.
  CHECK(count(model::WheelsetModel::kRigid) == 0);
  CHECK(count(model::WheelsetModel::kUmbrella) == umbrella);
  CHECK(count(model::WheelsetModel::kBending) == bending);
  CHECK(count(model::WheelsetModel::kFull) == umbrella + bending);
  CHECK(count(model::WheelsetModel::kExplicit, {0, 2}) == 2);
}

TEST_CASE("Model IV Jacobian agrees with central differences, modal columns included",
          "[system][modes]") {
  auto cfg = crh_config(83.333);
  cfg.wheelset.model = model::WheelsetModel::kFull;
  cfg.wheelset.modal = crh_modes();
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  // Modal displacements of ~1 um at the rim and modal velocities on every wheelset.
  for (int ws = 1; ws <= 4; ++ws)
    for (int j = 0; j < sys.num_modes_per_wheelset(); ++j) {
      const auto k = static_cast<std::size_t>(sys.modal_index(ws, j));
      y[k] += 1e-6 * (j + 1) * (ws % 2 ? 1 : -1);
      y[static_cast<std::size_t>(sys.num_q()) + k] += 1e-3 * (j + 1);
    }
  for (int c = 0; c < sys.num_contacts(); ++c) {
    model::WheelContactState st;
    REQUIRE(sys.contact_state(0.0, y, c, st));
    REQUIRE(st.gap < -3e-5);  // the penetration scale of the tolerance below
  }
  const auto chk = model::check_jacobian(sys, 0.0, y, yp, 1e3, 2e-3, 1e-6);
  INFO(chk.summary());
  CHECK(chk.outside_count == 0);
  // As for the rigid wheelsets (rigid_track_test.cpp): central FD with h = 1e-7, truncation
  // ~1e-6, the model's forward step near the 60E1 section joint 8e-4: 2e-3.
  const double err = test::jacobian_error(sys, 0.0, y, yp, 1e3, 1e-7);
  INFO("max relative error (central FD, h = 1e-7) " << err);
  CHECK(err < 2e-3);
}
