// The moving track window against the fixed track on a paper case (docs/track.md, "Moving
// window"): the first wheel's normal and lateral forces, their difference over the fixed
// track's dynamic amplitude, the sleeper-passing line, the line at the shift frequency V / L_s,
// run time and unknowns.
//
// Usage: railflex_bench_track_window [case=FILE] [t_end=0.4] [transient=0.2] [shifts=1,2,4]
//        [ahead=10] [behind=10] [zone=(the case's)] [rtol=(the case's)] [ref_margin=20]
// The reference is the case's fixed track lengthened to ref_margin behind the rear and
// ref_margin + 10 m ahead of the leading wheelset; the windows use zone and the margins.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "io/run_case.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "run/spectrum.hpp"
#include "run/system_factory.hpp"
#include "solvers/ida_integrator.hpp"

using namespace railflex;

namespace {

struct Series {
  std::vector<double> t, normal, lateral;
  solvers::SolverStatistics stats;
  std::size_t unknowns = 0;
  double wall_s = 0;
  long shifts = 0;
  solvers::SolverStatistics at_transient;  // at the last step before the transient's end
};

double transient_t = 0.0;

Series simulate(const model::SystemConfig& cfg, const io::RunCase& c, double t_end) {
  const auto t0 = std::chrono::steady_clock::now();
  model::VehicleTrackSystem sys(cfg);
  auto opts = run::integrator_options(c.solver, sys);
  opts.cpu_phase_timers = true;
  solvers::IdaIntegrator ida(opts);
  const auto names = sys.output_names();
  const auto in = static_cast<std::size_t>(
      std::find(names.begin(), names.end(), "w1l_normal_force") - names.begin());
  const auto il = static_cast<std::size_t>(
      std::find(names.begin(), names.end(), "w1l_lateral_force") - names.begin());
  Series s;
  std::vector<double> out(names.size());
  solvers::SolveRequest req;
  req.t_end = t_end;
  const double dt = 1.0 / c.run.sample_rate;
  for (long k = 1; static_cast<double>(k) * dt <= t_end + 1e-12; ++k)
    req.output_times.push_back(static_cast<double>(k) * dt);
  req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
    sys.outputs(t, y, yp, out);
    s.t.push_back(t), s.normal.push_back(out[in]), s.lateral.push_back(out[il]);
    return true;
  };
  // Statistics at the end of the transient, for the steady-state rate.
  req.step_statistics = [&](const solvers::SolverStatistics& st) {
    if (st.t <= transient_t) s.at_transient = st;
  };
  const auto r = ida.solve(sys, req);
  s.stats = r.stats;
  s.unknowns = sys.size();
  for (const auto& f : sys.model_figures())
    if (f.name == "track.window_shifts") s.shifts = static_cast<long>(f.value);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

// Over t >= transient: max |a - b| / (max b - min b), and b's peak-to-peak.
std::pair<double, double> difference(const std::vector<double>& t, const std::vector<double>& a,
                                     const std::vector<double>& b, double transient) {
  double dmax = 0, bmax = -1e300, bmin = 1e300;
  for (std::size_t i = 0; i < t.size() && i < a.size() && i < b.size(); ++i) {
    if (t[i] < transient) continue;
    dmax = std::max(dmax, std::abs(a[i] - b[i]));
    bmax = std::max(bmax, b[i]), bmin = std::min(bmin, b[i]);
  }
  return {dmax / (bmax - bmin), bmax - bmin};
}

// Amplitude of the spectrum line nearest f (largest bin within one resolution).
double line(const std::vector<double>& t, const std::vector<double>& x, double transient, double fs,
            double f) {
  std::vector<double> v;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= transient) v.push_back(x[i]);
  const auto sp = run::amplitude_spectrum(v, fs);
  double best = 0;
  for (std::size_t k = 0; k < sp.frequency.size(); ++k)
    if (std::abs(sp.frequency[k] - f) <= sp.resolution) best = std::max(best, sp.amplitude[k]);
  return best;
}

double per_step(const Series& s, double seconds) {
  return 1e3 * seconds / static_cast<double>(std::max(1L, s.stats.steps));
}

}  // namespace

int main(int argc, char** argv) {
  // key=value options.
  std::string file = std::string(RAILFLEX_SOURCE_DIR) + "/cases/paper/sleeper-300-model1.toml";
  double t_end = 0.4, transient = 0.2, ahead = 10.0, behind = 10.0, rtol = 0.0, zone = -1.0;
  double ref_margin = 20.0;
  bool with_reference = true;
  double cmax = -1.0;
  std::vector<int> shifts{1, 2, 4};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string k = a.substr(0, eq), v = eq == std::string::npos ? "" : a.substr(eq + 1);
    if (k == "case")
      file = v;
    else if (k == "t_end")
      t_end = std::stod(v);
    else if (k == "transient")
      transient = std::stod(v);
    else if (k == "ahead")
      ahead = std::stod(v);
    else if (k == "behind")
      behind = std::stod(v);
    else if (k == "rtol")
      rtol = std::stod(v);
    else if (k == "zone")
      zone = std::stod(v);
    else if (k == "ref_margin")
      ref_margin = std::stod(v);
    else if (k == "reference")
      with_reference = v != "0";
    else if (k == "cmax")
      cmax = std::stod(v);
    else if (k == "shifts") {
      shifts.clear();
      std::stringstream ss(v);
      for (std::string item; std::getline(ss, item, ',');) shifts.push_back(std::stoi(item));
    } else {
      fmt::print(stderr, "unknown option {}\n", a);
      return 2;
    }
  }
  std::vector<std::string> sets{fmt::format("run.transient={}", transient)};
  if (rtol > 0) {  // atol scaled with rtol (the case's atol / rtol ratio)
    const auto base = io::load_run_case(file, sets, t_end);
    sets.push_back(fmt::format("solver.rtol={}", rtol));
    sets.push_back(fmt::format("solver.atol={}", base.solver.atol / base.solver.rtol * rtol));
  }
  const auto c = io::load_run_case(file, sets, t_end);
  transient_t = transient;
  model::SystemConfig fixed = run::system_config(c);
  const double v = fixed.speed, bay = fixed.track.params.sleeper_spacing;
  // The reference: a fixed track with the case's end zones, ref_margin behind the rear
  // wheelset (the start moved by whole bays) and ref_margin + 10 m ahead of the leading
  // wheelset's last position.
  {
    const double half = io::vehicle_half_length(fixed.vehicle), z = fixed.track.params.ends.length;
    const double rear = fixed.start_position - half;
    if (rear < z + ref_margin)
      fixed.start_position += std::ceil((z + ref_margin - rear) / bay - 1e-9) * bay;
    const double lead_end = fixed.start_position + half + v * t_end;
    fixed.track.params.sleeper_count =
        static_cast<int>(std::ceil((lead_end + ref_margin + 10.0 + z) / bay)) - 1;
  }
  fmt::print("track window benchmark: {}, t_end {} s, statistics after {} s, V = {} m/s, rtol {}\n",
             file, t_end, transient, v, c.solver.rtol);
  // Without the reference (reference=0), the window is compared with itself (costs only).
  Series ref;
  if (with_reference) {
    ref = simulate(fixed, c, t_end);
  }
  const double fs_line = v / bay;
  if (with_reference)
    fmt::print(
        "fixed track: n = {}, {} steps, wall {:.1f} s ({:.1f} s per simulated s), "
        "line V/{} = {:.1f} Hz: normal {:.2f} N, lateral {:.2f} N\n",
        ref.unknowns, ref.stats.steps, ref.wall_s, ref.wall_s / t_end, bay, fs_line,
        line(ref.t, ref.normal, transient, c.run.sample_rate, fs_line),
        line(ref.t, ref.lateral, transient, c.run.sample_rate, fs_line));
  for (int k : shifts) {
    model::SystemConfig m = fixed;
    m.track.params.sleeper_count = 10;  // not used by a moving window
    m.track.window = model::TrackWindow::kMoving;
    m.track.window_shift_bays = k;
    m.track.window_ahead = ahead;
    m.track.window_behind = behind;
    if (zone >= 0) m.track.window_end_zone = zone;
    if (cmax >= 0) m.track.params.ends.max_damping = cmax;
    const Series s = simulate(m, c, t_end);
    if (!with_reference) ref = s;
    const auto [dn, ppn] = difference(s.t, s.normal, ref.normal, transient);
    const auto [dl, ppl] = difference(s.t, s.lateral, ref.lateral, transient);
    const double f_shift = v / (k * bay);
    fmt::print(
        "moving window, shift {} bays (every {:.2f} m, {:.1f} Hz), ahead {} m, behind {} m, end "
        "zones {} m: n = {}, {} shifts, {} steps, wall {:.1f} s ({:.1f} s per simulated s); "
        "after the transient: {:.0f} steps and {:.2f} CPU s per simulated s\n"
        "  max |difference| / fixed peak-to-peak: normal {:.3e} (of {:.1f} N), lateral {:.3e} "
        "(of {:.1f} N)\n"
        "  per step {:.3f} ms CPU: residual {:.3f}, Jacobian {:.3f}, factorisation {:.3f}, "
        "solve {:.3f}, IDA vector work + roots + outputs {:.3f}; Jacobians {}, symbolic {}, "
        "factorised order {}, LU non-zeros {}; Newton iterations per step {:.2f}, error-test "
        "failures {}, convergence failures {}\n"
        "  line V/{}: normal {:.2f} N ({:+.2f} %), lateral {:.2f} N ({:+.2f} %); "
        "line at the shift frequency: normal {:.3f} N (fixed {:.3f}), lateral {:.3f} N "
        "(fixed {:.3f})\n",
        k, k * bay, f_shift, ahead, behind, m.track.window_end_zone, s.unknowns, s.shifts,
        s.stats.steps, s.wall_s, s.wall_s / t_end,
        static_cast<double>(s.stats.steps - s.at_transient.steps) / (t_end - s.at_transient.t),
        (s.stats.cpu_s - s.at_transient.cpu_s) / (t_end - s.at_transient.t), dn, ppn, dl, ppl,
        per_step(s, s.stats.cpu_s), per_step(s, s.stats.residual_s),
        per_step(s, s.stats.jacobian_s), per_step(s, s.stats.setup_s), per_step(s, s.stats.solve_s),
        per_step(s, s.stats.cpu_s - s.stats.residual_s - s.stats.jacobian_s - s.stats.setup_s -
                        s.stats.solve_s),
        s.stats.jacobian_evals, s.stats.symbolic_factorisations, s.stats.linear_system_size,
        s.stats.factor_nnz,
        static_cast<double>(s.stats.nonlinear_iters) / static_cast<double>(s.stats.steps),
        s.stats.error_test_fails, s.stats.nonlinear_conv_fails, bay,
        line(s.t, s.normal, transient, c.run.sample_rate, fs_line),
        100 * (line(s.t, s.normal, transient, c.run.sample_rate, fs_line) /
                   line(ref.t, ref.normal, transient, c.run.sample_rate, fs_line) -
               1),
        line(s.t, s.lateral, transient, c.run.sample_rate, fs_line),
        100 * (line(s.t, s.lateral, transient, c.run.sample_rate, fs_line) /
                   line(ref.t, ref.lateral, transient, c.run.sample_rate, fs_line) -
               1),
        line(s.t, s.normal, transient, c.run.sample_rate, f_shift),
        line(ref.t, ref.normal, transient, c.run.sample_rate, f_shift),
        line(s.t, s.lateral, transient, c.run.sample_rate, f_shift),
        line(ref.t, ref.lateral, transient, c.run.sample_rate, f_shift));
  }
  return 0;
}
