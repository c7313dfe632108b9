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
#include "model/contact/geometry_conicity.hpp"
#include "model/contact/geometry_wheelset.hpp"

namespace railflex::cli {
namespace {

struct ContactOptions {
  GeometryOptions geometry;
  double y_from = -0.010, y_to = 0.010, y_step = 0.0005, yaw_per_y = 0.0, amplitude = 0.003;
  std::string out;
};

std::vector<std::string> columns() {
  std::vector<std::string> c = {"y", "yaw", "roll", "dz", "dr", "conicity_lin"};
  for (const char* side : {"left_", "right_"})
    for (const char* name : {"y_wheel", "y_rail", "r", "delta", "n_contacts", "y_wheel_2",
                             "y_rail_2", "r_2", "delta_2"})
      c.push_back(std::string(side) + name);
  return c;
}

void append_side(std::vector<double>& row, const model::ContactSet& set, int n) {
  const auto& p = set.points[0];
  row.insert(row.end(),
             {p.y_wheel, p.y_rail, p.rolling_radius, p.contact_angle, static_cast<double>(n)});
  if (n >= 2) {
    const auto& q = set.points[1];
    row.insert(row.end(), {q.y_wheel, q.y_rail, q.rolling_radius, q.contact_angle});
  } else {
    row.insert(row.end(), 4, std::numeric_limits<double>::quiet_NaN());
  }
}

int run_contact(const ContactOptions& o) {
  const model::TrackGeometry track = o.geometry.resolve();
  if (!(o.y_step > 0.0))
    throw InputError("--y-step must be positive (got " + fmt::format("{}", o.y_step) + ")");
  if (!(o.y_from <= o.y_to))
    throw InputError(fmt::format("--y-from {} must not exceed --y-to {}", o.y_from, o.y_to));
  if (std::abs(o.y_from) > 0.05 || std::abs(o.y_to) > 0.05)
    throw InputError("--y-from/--y-to: expected lateral shifts within ±0.05 m");
  if (std::abs(o.yaw_per_y) > 10.0)
    throw InputError("--yaw-per-y: expected |K| <= 10 rad/m (yaw = K y)");
  if (!(o.amplitude > 0.0)) throw InputError("--amplitude must be positive [m]");
  const model::WheelProfile wheel = io::load_wheel_profile(o.geometry.wheel);
  const model::RailProfile rail =
      io::load_rail_profile(o.geometry.rail, track.inclination, o.geometry.rail_file_inclination);
  const model::WheelsetGeometry ws = model::make_wheelset_geometry(wheel, rail, track);
  model::QuasiStaticOptions qo;
  qo.gap_tolerance = o.geometry.gap_tol;
  const auto rows = model::sweep_lateral(ws, o.y_from, o.y_to, o.y_step, o.yaw_per_y, qo);

  std::ostringstream csv;
  csv.precision(17);
  io::write_csv_header(csv, columns());
  std::vector<double> ys, drs;
  double flange_y = std::numeric_limits<double>::quiet_NaN();
  int two_point = 0;
  for (const auto& r : rows) {
    const auto& s = r.state;
    std::vector<double> row = {s.pose.y, s.pose.yaw, s.pose.roll, r.dz, s.dr(), r.conicity_lin};
    append_side(row, s.left, s.n_left);
    append_side(row, s.right, s.n_right);
    io::write_csv_row(csv, row);
    ys.push_back(s.pose.y);
    drs.push_back(s.dr());
    if (s.n_left > 1 || s.n_right > 1) ++two_point;
    if (std::isnan(flange_y) && s.pose.y > 0.0 && s.right.points[0].contact_angle > 1.0)
      flange_y = s.pose.y;
  }
  const bool to_stdout = o.out.empty() || io::is_stdout(o.out);
  io::write_file_atomically(to_stdout ? "-" : o.out, csv.str(), "--out");
  std::ostream& say = to_stdout ? std::cerr : std::cout;
  say << fmt::format(
      "railflex contact: wheel {} on rail {}; gauge {} m, inclination {}, flange-back {} m, "
      "r0 {} m\n",
      wheel.name, rail.name, track.gauge, track.inclination, track.flange_back, track.r0);
  say << fmt::format("rows = {} (y from {} to {} m, yaw = {} y)\n", rows.size(), o.y_from, o.y_to,
                     o.yaw_per_y);
  say << fmt::format("dr_min = {:.6g} m, dr_max = {:.6g} m\n",
                     *std::min_element(drs.begin(), drs.end()),
                     *std::max_element(drs.begin(), drs.end()));
  // Same method as `railflex conicity` (EN 15302, the oscillation about the
  // centring position); not computed when it leaves the sweep.
  try {
    const auto en = model::equivalent_conicity_en15302(ys, drs, o.amplitude);
    say << fmt::format(
        "equivalent_conicity_en15302 (A = {} m) = {:.6g} (centre {:.6g} m, turning points "
        "{:.6g}, {:.6g} m)\n",
        o.amplitude, en.conicity, en.centre, en.y_left, en.y_right);
  } catch (const InputError& e) {
    say << fmt::format("equivalent_conicity_en15302 (A = {} m): not computed: {}\n", o.amplitude,
                       e.what());
  }
  if (std::isnan(flange_y))
    say << "flange_contact_y: none (no right-wheel contact angle above 1 rad for y > 0)\n";
  else
    say << fmt::format(
        "flange_contact_y = {:.6g} m (first y > 0 with a right contact angle > 1 rad)\n", flange_y);
  say << fmt::format("rows_with_two_contacts = {}\n", two_point);
  // Contact-point jumps: the contact moves more than 2 mm on the wheel between rows.
  for (const char* side : {"left", "right"}) {
    std::string jumps;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const auto& a = side[0] == 'l' ? rows[i - 1].state.left : rows[i - 1].state.right;
      const auto& b = side[0] == 'l' ? rows[i].state.left : rows[i].state.right;
      if (std::abs(b.points[0].y_wheel - a.points[0].y_wheel) > 2e-3)
        jumps += fmt::format("{}{:.6g}", jumps.empty() ? "" : ", ",
                             0.5 * (rows[i - 1].state.pose.y + rows[i].state.pose.y));
    }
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
