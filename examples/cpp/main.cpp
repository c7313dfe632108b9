// Builds a coupled vehicle-track case from C++, runs it with IDA and reads a channel, through
// the installed railflex package (docs/library.md). Usage: railflex_example CASE.toml [T_END]
//
// The case file gives the vehicle, track, contact and solver; overrides are the `--set` strings
// of `railflex run`. The check at the end is the static balance: at t = 0 (the static
// equilibrium) the eight wheels carry the weight of the vehicle.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <railflex/io/run_case.hpp>
#include <railflex/model/common/errors.hpp>
#include <railflex/model/system/vehicle_track_system.hpp>
#include <railflex/run/system_factory.hpp>
#include <railflex/solvers/ida_integrator.hpp>
#include <string>
#include <vector>

namespace rf = railflex;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CASE.toml [T_END]\n", argv[0]);
    return 2;
  }
  const double t_end = argc > 2 ? std::stod(argv[2]) : 0.05;
  try {
    // The case, with rigid wheelsets (Model I) instead of the file's model and no transient:
    // like `railflex run CASE --set wheelset.model=1 --set run.transient=0 --t-end T_END`.
    const rf::io::RunCase c =
        rf::io::load_run_case(argv[1], {"wheelset.model=1", "run.transient=0"}, t_end);
    rf::model::VehicleTrackSystem system(rf::run::system_config(c));
    rf::solvers::IdaIntegrator ida(rf::run::integrator_options(c.solver, system));

    // Channels by name (docs/channels.md): "w1l_vertical_force [N]" etc.
    const auto names = system.output_names();
    std::vector<std::size_t> vertical;  // the eight wheels' vertical forces on the rail
    std::size_t w1l_normal = names.size();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string n = names[i].substr(0, names[i].find(' '));
      if (n.size() == 18 && n.ends_with("_vertical_force")) vertical.push_back(i);
      if (n == "w1l_normal_force") w1l_normal = i;
    }
    if (vertical.size() != 8 || w1l_normal == names.size()) {
      std::fprintf(stderr, "unexpected channel list (%zu channels)\n", names.size());
      return 1;
    }

    // Output every 1 ms; the observer reads the channels at each output time.
    rf::solvers::SolveRequest request;
    const double t0 = system.initial_time();
    request.t_end = t0 + c.run.t_end;
    for (int k = 1; t0 + 1e-3 * k <= request.t_end + 1e-12; ++k)
      request.output_times.push_back(t0 + 1e-3 * k);
    std::vector<double> channels(names.size()), w1l;
    request.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
      system.outputs(t, y, yp, channels);
      w1l.push_back(channels[w1l_normal]);
      return true;  // false would stop the run
    };

    // Static balance at t0, before the run.
    std::vector<double> y0(system.size()), yp0(system.size());
    system.initial_guess(y0, yp0);
    system.outputs(t0, y0, yp0, channels);
    double load = 0.0;
    for (std::size_t i : vertical) load += channels[i];
    const auto& v = c.system.vehicle;
    const double weight = (v.carbody.mass + 2.0 * v.bogie.mass + 4.0 * v.wheelset.mass) * v.gravity;

    const auto result = ida.solve(system, request);
    const auto [lo, hi] = std::minmax_element(w1l.begin(), w1l.end());
    std::printf("railflex example: %s, %.3g s in %ld IDA steps\n", c.file.c_str(), c.run.t_end,
                result.stats.steps);
    std::printf("  w1l_normal_force: %zu samples, min %.1f N, max %.1f N\n", w1l.size(), *lo, *hi);
    std::printf("  wheel loads at t = 0: %.1f N; vehicle weight %.1f N (%.3f %%)\n", load, weight,
                100.0 * (load - weight) / weight);
    // Tolerance: 0.5 %, the static-load check of the coupled model's tests (docs/coupled-model.md).
    return std::abs(load - weight) <= 5e-3 * weight && w1l.size() == request.output_times.size()
               ? 0
               : 1;
  } catch (const rf::InputError& e) {
    std::fprintf(stderr, "railflex example: input error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "railflex example: failed: %s\n", e.what());
    return 1;
  }
}
