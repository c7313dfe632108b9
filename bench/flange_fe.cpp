// Flange contact on the FE track (docs/coupled-model.md, "Contact events"): the Manchester
// vehicle with S1002 wheels on 60E2 rails at 30 m/s, pushed sideways by a uniform lateral
// load (SystemConfig::lateral_acceleration) into flange contact, on the Zhai ballasted track
// (cases/tracks/zhai-ballasted-0.6.toml, Euler-Bernoulli rail as the paper cases) shortened to
// a few dozen sleepers, or on rigid rails for comparison. Prints wall seconds per simulated
// second, the IDA statistics, the contact switches, window moves, KLU symbolic analyses and
// the pattern size.
// Usage: railflex_bench_flange_fe [t_end=0.3] [sleepers=60] [a_y=3.5] [rigid|fe=fe]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/track_file.hpp"
#include "io/vehicle_file.hpp"
#include "model/profiles/standard_profiles.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "solvers/ida_integrator.hpp"

using namespace railflex;

int main(int argc, char** argv) {
  const double t_end = argc > 1 ? std::atof(argv[1]) : 0.3;
  const int sleepers = argc > 2 ? std::atoi(argv[2]) : 60;
  const double a_y = argc > 3 ? std::atof(argv[3]) : 3.5;
  const bool fe = argc > 4 ? std::string(argv[4]) != "rigid" : true;

  model::SystemConfig c;
  const std::string src = RAILFLEX_SOURCE_DIR;
  c.vehicle = io::load_vehicle_file(src + "/cases/vehicles/manchester-benchmark.toml");
  c.geometry.r0 = c.vehicle.wheel_radius;
  c.wheel_profile = model::s1002_wheel();
  c.rail_profile = model::rail_60e2(c.geometry.inclination);
  if (const char* e = std::getenv("FF_RAIL"); e && std::string(e) == "60E1")
    c.rail_profile = model::rail_60e1(c.geometry.inclination);
  c.speed = 30.0;
  // FF_RESERVE=0: frozen points reserve only their diagonal (ContactConfig).
  if (const char* e = std::getenv("FF_RESERVE"); e && std::string(e) == "0")
    c.contact.reserve_frozen_points = false;
  if (const char* e = std::getenv("FF_SPEED")) c.speed = std::atof(e);
  if (const char* e = std::getenv("FF_TANGENTIAL"); e && std::string(e) == "0")
    c.contact.tangential = false;
  c.lateral_acceleration = a_y;
  c.name = "flange-fe";
  if (fe) {
    c.track.kind = model::TrackKind::kFlexible;
    c.track.params = io::read_track_file(src + "/cases/tracks/zhai-ballasted-0.6.toml");
    c.track.params.rail_beam = model::TrackParams::Beam::kEulerBernoulli;
    c.track.params.sleeper_count = sleepers;
    c.track.params.ends.length = 2.0;
    if (const char* e = std::getenv("FF_END")) c.track.params.ends.length = std::atof(e);
    if (const char* e = std::getenv("FF_BEAM"); e && std::string(e) == "timoshenko")
      c.track.params.rail_beam = model::TrackParams::Beam::kTimoshenko;
    // The vehicle (ws1 to ws4: 19 m) ends up centred over the run's travel.
    c.start_position =
        0.5 * (sleepers + 1) * c.track.params.sleeper_spacing - 0.5 * c.speed * t_end;
  }
  model::VehicleTrackSystem sys(c);
  std::printf("flange on %s: n = %zu, pattern nnz = %ld, a_y = %.2f m/s^2, t_end = %.3f s\n",
              fe ? "FE track" : "rigid rails", sys.size(),
              static_cast<long>(sys.jacobian_pattern().nnz()), a_y, t_end);
  solvers::IntegratorOptions opt;
  // Tolerances of the rigid-rail flange tests (tests/model/system/flange_contact_test.cpp);
  // FF_RTOL, FF_ATOL, FF_EXCLUDE_ALG=1 override them (studies).
  opt.rtol = 1e-6, opt.atol = 1e-10;
  if (const char* e = std::getenv("FF_RTOL")) opt.rtol = std::atof(e);
  if (const char* e = std::getenv("FF_ATOL")) opt.atol = std::atof(e);
  if (const char* e = std::getenv("FF_EXCLUDE_ALG"); e && std::string(e) == "1")
    opt.error_control = solvers::ErrorControl::ExcludeAlgebraic;
  // FF_VEL_ATOL=1: velocities get atol 2 pi 1 kHz atol, as `railflex run` does
  // (run/system_factory.cpp).
  if (const char* e = std::getenv("FF_VEL_ATOL"); e && std::string(e) == "1") {
    opt.atol_vector.assign(sys.size(), opt.atol);
    for (int i = sys.num_q(); i < 2 * sys.num_q(); ++i)
      opt.atol_vector[static_cast<std::size_t>(i)] = opt.atol * 2 * M_PI * 1000;
  }
  // FF_REDUCED=1: the reduced KLU solver (rows q' - v eliminated), as `railflex run`.
  if (const char* e = std::getenv("FF_REDUCED"); e && std::string(e) == "1")
    opt.second_order_positions = static_cast<std::size_t>(sys.num_q());
  else
    opt.linear_solver = solvers::LinearSolverKind::Klu;
  if (const char* e = std::getenv("FF_MAX_STEPS")) opt.max_steps = std::atol(e);
  solvers::IdaIntegrator ida(opt);
  solvers::SolveRequest req;
  req.t_end = t_end;
  double n_flange = 0, angle = 0, t_flange = -1;
  for (int i = 1; i <= static_cast<int>(std::lround(t_end / 1e-3)); ++i)
    req.output_times.push_back(i * 1e-3);
  int next_report = 1;
  // FF_STEPS=file: every step's t (step-size studies).
  std::FILE* steps_file = nullptr;
  if (const char* e = std::getenv("FF_STEPS"))
    steps_file = std::fopen(e, "w"), req.observe_steps = true;
  req.observer = [&](double t, std::span<const double> y, std::span<const double>) {
    if (steps_file) std::fprintf(steps_file, "%.12e\n", t);
    for (int k = 0; k < 8 * sys.points_per_wheel(); ++k) {
      model::WheelContactState st;
      if (sys.contact_state(t, y, k, st) && st.contact_angle > 1.0 && st.normal_force > 0) {
        if (t_flange < 0) t_flange = t;
        if (st.normal_force > n_flange) n_flange = st.normal_force, angle = st.contact_angle;
      }
    }
    if (t >= 0.01 * next_report - 1e-12) {
      ++next_report;
      std::fprintf(stderr, "t = %.3f, window moves %d, revision %lu, searches %ld\n", t,
                   sys.window_moves(), static_cast<unsigned long>(sys.pattern_revision()),
                   sys.candidate_searches());
    }
    return true;
  };
  solvers::SolveResult res;
  try {
    res = ida.solve(sys, req);
  } catch (const solvers::IntegrationError& e) {
    const auto& w = e.worst_component();
    std::printf("  stopped at t = %.6f: worst component %s (%s, weight %.3g, local error %.3g)\n",
                e.t(), w.name.c_str(), w.basis.c_str(), w.weight, w.local_error);
    std::printf("  %s\n", e.what());
    return 1;
  }
  int switches = 0, activations = 0;
  for (const auto& e : res.events) {
    switches += e.action == model::EventAction::Reinitialise;
    for (int w = 0; w < 8; ++w) activations += e.direction[static_cast<std::size_t>(8 + w)] < 0;
  }
  std::printf("  %s\n", res.stats.to_string().c_str());
  std::printf("  wall %.2f s -> %.1f wall s per simulated s\n", res.stats.wall_s,
              res.stats.wall_s / res.t);
  std::printf(
      "  events %zu, switches %d, activations %d, fold jumps %ld, candidate searches %ld, "
      "dropped loaded %ld, window moves %d, pattern revisions %lu (%ld for switches)\n",
      res.events.size(), switches, activations, sys.fold_jumps(), sys.candidate_searches(),
      sys.dropped_loaded_contacts(), sys.window_moves(),
      static_cast<unsigned long>(sys.pattern_revision()), sys.pattern_switches());
  std::printf("  linear system order %ld, LU factor nnz %ld (last), pattern nnz %ld (end)\n",
              res.stats.linear_system_size, res.stats.factor_nnz,
              static_cast<long>(sys.jacobian_pattern().nnz()));
  std::printf("  first flange load at t = %.4f s; max flange force %.1f N at %.2f deg\n", t_flange,
              n_flange, angle * 180 / M_PI);
  return 0;
}
