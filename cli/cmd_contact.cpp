// `railflex contact`: quasi-static wheel-rail contact geometry of a rigid
// wheelset over a range of lateral shifts (docs/contact-geometry.md).

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <vector>

#include "cli/command.hpp"
#include "cli/contact_setup.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace railflex::cli {
namespace {

struct ContactOptions {
  GeometryOptions geometry;
  double y_from = -0.010, y_to = 0.010, y_step = 0.0005, yaw_per_y = 0.0, amplitude = 0.003;
  std::string out;
};

int run_contact(const ContactOptions& o) {
  run::ContactSweepSpec spec;
  spec.geometry = o.geometry.spec();
  spec.wheel = o.geometry.wheel;
  spec.rail = o.geometry.rail;
  spec.rail_file_inclination = o.geometry.rail_file_inclination;
  spec.y_from = o.y_from;
  spec.y_to = o.y_to;
  spec.y_step = o.y_step;
  spec.yaw_per_y = o.yaw_per_y;
  spec.amplitude = o.amplitude;
  const run::ContactSweep sweep = run::contact_sweep(spec);
  const auto& track = sweep.track;

  std::ostringstream csv;
  csv.precision(17);
  io::write_csv_header(csv, sweep.columns);
  for (const auto& row : sweep.rows) io::write_csv_row(csv, row);
  const bool to_stdout = o.out.empty() || io::is_stdout(o.out);
  io::write_file_atomically(to_stdout ? "-" : o.out, csv.str(), "--out");
  std::ostream& say = to_stdout ? std::cerr : std::cout;
  say << fmt::format(
      "railflex contact: wheel {} on rail {}; gauge {} m, inclination {}, flange-back {} m, "
      "r0 {} m\n",
      sweep.wheel_name, sweep.rail_name, track.gauge, track.inclination, track.flange_back,
      track.r0);
  say << fmt::format("rows = {} (y from {} to {} m, yaw = {} y)\n", sweep.rows.size(), o.y_from,
                     o.y_to, o.yaw_per_y);
  say << fmt::format("dr_min = {:.6g} m, dr_max = {:.6g} m\n", sweep.dr_min, sweep.dr_max);
  if (const auto& en = sweep.conicity)
    say << fmt::format(
        "equivalent_conicity_en15302 (A = {} m) = {:.6g} (centre {:.6g} m, turning points "
        "{:.6g}, {:.6g} m)\n",
        o.amplitude, en->conicity, en->centre, en->y_left, en->y_right);
  else
    say << fmt::format("equivalent_conicity_en15302 (A = {} m): not computed: {}\n", o.amplitude,
                       sweep.conicity_error);
  if (std::isnan(sweep.flange_contact_y))
    say << "flange_contact_y: none (no right-wheel contact angle above 1 rad for y > 0)\n";
  else
    say << fmt::format(
        "flange_contact_y = {:.6g} m (first y > 0 with a right contact angle > 1 rad)\n",
        sweep.flange_contact_y);
  say << fmt::format("rows_with_two_contacts = {}\n", sweep.rows_with_two_contacts);
  // Contact-point jumps: the contact moves more than 2 mm on the wheel between rows.
  for (const char* side : {"left", "right"}) {
    std::string jumps;
    for (double y : side[0] == 'l' ? sweep.jumps_left : sweep.jumps_right)
      jumps += fmt::format("{}{:.6g}", jumps.empty() ? "" : ", ", y);
    say << fmt::format("contact_jumps_{} (y, m) = {}\n", side, jumps.empty() ? "none" : jumps);
  }
  if (!to_stdout) say << fmt::format("output = {}\n", o.out);
  return 0;
}

const bool registered = register_command(
    "contact", "Wheel-rail contact geometry of a wheelset over a lateral-shift range",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<ContactOptions>();
      o->geometry.add(app);
      app.add_option("--y-from", o->y_from, "first lateral shift [m]")->capture_default_str();
      app.add_option("--y-to", o->y_to, "last lateral shift [m]")->capture_default_str();
      app.add_option("--y-step", o->y_step, "lateral shift step [m]")->capture_default_str();
      app.add_option("--yaw-per-y", o->yaw_per_y, "yaw = K y [rad/m]")->capture_default_str();
      app.add_option("--amplitude", o->amplitude,
                     "amplitude for the summary's equivalent conicity [m]")
          ->capture_default_str();
      app.add_option("--out", o->out, "CSV output file (default: standard output)");
      return [o] { return run_contact(*o); };
    });

}  // namespace
}  // namespace railflex::cli
