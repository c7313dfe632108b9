#include "run/analyses.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <ostream>

#include "io/profile_files.hpp"
#include "io/track_file.hpp"
#include "model/common/errors.hpp"
#include "model/contact/geometry_wheelset.hpp"
#include "model/track/receptance.hpp"
#include "model/track/track_model.hpp"

namespace railflex::run {

WheelsetModesRun wheelset_modes(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides, double fmax,
                                const std::vector<int>& harmonics, std::ostream* progress) {
  WheelsetModesRun r;
  r.wheelset = io::load_wheelset_case(file, overrides);
  auto& c = r.wheelset;
  if (fmax != 0) {
    if (!(fmax > 0 && fmax <= 2e4))
      throw InputError(fmt::format(
          "--fmax {}: expected a frequency in (0, 20000] Hz (as wheelset.fe.modes.fmax_hz)", fmax));
    c.options.fmax_hz = fmax;
  }
  if (!harmonics.empty()) c.options.harmonics = harmonics;
  for (int h : c.options.harmonics)
    if (h < 0 || h > 20)
      throw InputError(fmt::format("--harmonics: {} is not a harmonic in 0..20", h));
  if (progress)
    *progress << fmt::format(
                     "modes: solving the axisymmetric FE of '{}' for harmonics {} up to {} Hz...\n",
                     c.name, fmt::join(c.options.harmonics, ","), c.options.fmax_hz)
              << std::flush;
  const auto t0 = std::chrono::steady_clock::now();
  r.modes = model::wheelset::compute_wheelset_modes(c.geometry, c.material, c.options);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

model::TrackGeometry resolve_geometry(const GeometrySpec& s) {
  model::TrackGeometry g;
  if (!s.preset.empty()) g = io::load_track_geometry(s.preset);
  if (s.gauge) g.gauge = *s.gauge;
  if (s.inclination) g.inclination = *s.inclination;
  if (s.flange_back) g.flange_back = *s.flange_back;
  if (s.tape_offset) g.tape_offset = *s.tape_offset;
  if (s.r0) g.r0 = *s.r0;
  g.validate("options (--gauge, --inclination, --flange-back, --tape-offset, --r0)");
  if (!(s.gap_tolerance >= 0.0 && s.gap_tolerance < 1e-3))
    throw InputError("--gap-tol " + std::to_string(s.gap_tolerance) +
                     ": expected a gap tolerance in m between 0 and 0.001");
  return g;
}

std::filesystem::path geometry_preset_path(const std::string& preset,
                                           const std::filesystem::path& cases_dir) {
  if (preset == "european" || preset == "crh") return cases_dir / "geometry" / (preset + ".toml");
  if (!std::filesystem::exists(preset))
    throw InputError("--preset " + preset + ": expected european, crh, or an existing TOML file");
  return preset;
}

namespace {

std::vector<std::string> contact_columns() {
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

}  // namespace

ContactSweep contact_sweep(const ContactSweepSpec& o) {
  ContactSweep out;
  out.track = resolve_geometry(o.geometry);
  const auto& track = out.track;
  if (!(o.y_step > 0.0))
    throw InputError("--y-step must be positive (got " + fmt::format("{}", o.y_step) + ")");
  if (!(o.y_from <= o.y_to))
    throw InputError(fmt::format("--y-from {} must not exceed --y-to {}", o.y_from, o.y_to));
  if (std::abs(o.y_from) > 0.05 || std::abs(o.y_to) > 0.05)
    throw InputError("--y-from/--y-to: expected lateral shifts within ±0.05 m");
  if (std::abs(o.yaw_per_y) > 10.0)
    throw InputError("--yaw-per-y: expected |K| <= 10 rad/m (yaw = K y)");
  if (!(o.amplitude > 0.0)) throw InputError("--amplitude must be positive [m]");
  const model::WheelProfile wheel = io::load_wheel_profile(o.wheel);
  const model::RailProfile rail =
      io::load_rail_profile(o.rail, track.inclination, o.rail_file_inclination);
  out.wheel_name = wheel.name;
  out.rail_name = rail.name;
  const model::WheelsetGeometry ws = model::make_wheelset_geometry(wheel, rail, track);
  model::QuasiStaticOptions qo;
  qo.gap_tolerance = o.geometry.gap_tolerance;
  const auto rows = model::sweep_lateral(ws, o.y_from, o.y_to, o.y_step, o.yaw_per_y, qo);

  out.columns = contact_columns();
  std::vector<double> ys, drs;
  for (const auto& r : rows) {
    const auto& s = r.state;
    std::vector<double> row = {s.pose.y, s.pose.yaw, s.pose.roll, r.dz, s.dr(), r.conicity_lin};
    append_side(row, s.left, s.n_left);
    append_side(row, s.right, s.n_right);
    out.rows.push_back(std::move(row));
    ys.push_back(s.pose.y);
    drs.push_back(s.dr());
    if (s.n_left > 1 || s.n_right > 1) ++out.rows_with_two_contacts;
    if (std::isnan(out.flange_contact_y) && s.pose.y > 0.0 && s.right.points[0].contact_angle > 1.0)
      out.flange_contact_y = s.pose.y;
  }
  out.dr_min = *std::min_element(drs.begin(), drs.end());
  out.dr_max = *std::max_element(drs.begin(), drs.end());
  // Same method as `railflex conicity` (EN 15302, the oscillation about the centring
  // position); not computed when it leaves the sweep.
  try {
    out.conicity = model::equivalent_conicity_en15302(ys, drs, o.amplitude);
  } catch (const InputError& e) {
    out.conicity_error = e.what();
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double y = 0.5 * (rows[i - 1].state.pose.y + rows[i].state.pose.y);
    if (std::abs(rows[i].state.left.points[0].y_wheel - rows[i - 1].state.left.points[0].y_wheel) >
        2e-3)
      out.jumps_left.push_back(y);
    if (std::abs(rows[i].state.right.points[0].y_wheel -
                 rows[i - 1].state.right.points[0].y_wheel) > 2e-3)
      out.jumps_right.push_back(y);
  }
  return out;
}

Receptance track_receptance(const ReceptanceSpec& o) {
  if (o.at != "midspan" && o.at != "sleeper")
    throw InputError(fmt::format("--at '{}': expected midspan or sleeper", o.at));
  if (o.dir != "vertical" && o.dir != "lateral")
    throw InputError(fmt::format("--dir '{}': expected vertical or lateral", o.dir));
  if (o.rail != "left" && o.rail != "right")
    throw InputError(fmt::format("--rail '{}': expected left or right", o.rail));
  if (!(o.f_from > 0.0))
    throw InputError(fmt::format("--f-from {}: expected a frequency > 0 Hz", o.f_from));
  if (!(o.f_to >= o.f_from))
    throw InputError(
        fmt::format("--f-to {}: expected a frequency >= --f-from ({} Hz)", o.f_to, o.f_from));
  if (!(o.f_step > 0.0))
    throw InputError(fmt::format("--f-step {}: expected a step > 0 Hz", o.f_step));
  const double count = std::floor((o.f_to - o.f_from) / o.f_step + 1e-9) + 1.0;
  if (count > 1e6)
    throw InputError(fmt::format("--f-step {}: more than 1e6 frequencies", o.f_step));

  Receptance r;
  r.params = io::read_track_file(o.track, o.overrides);
  const model::TrackModel track(r.params);
  const model::Rail rail = o.rail == "left" ? model::Rail::left : model::Rail::right;
  r.x = o.at == "midspan" ? model::central_midspan_x(track) : model::central_sleeper_x(track);
  r.dofs = track.size();
  for (int i = 0; i < static_cast<int>(count); ++i) r.f.push_back(o.f_from + i * o.f_step);
  const auto dir = o.dir == "vertical" ? model::ReceptanceDirection::vertical
                                       : model::ReceptanceDirection::lateral;
  // In batches of a twentieth, for the progress line (one sparse complex solve per frequency).
  const std::size_t batch =
      o.progress ? std::max<std::size_t>(1, r.f.size() / 20) : std::max<std::size_t>(1, r.f.size());
  r.alpha.reserve(r.f.size());
  for (std::size_t i = 0; i < r.f.size(); i += batch) {
    const std::vector<double> part(
        r.f.begin() + static_cast<std::ptrdiff_t>(i),
        r.f.begin() + static_cast<std::ptrdiff_t>(std::min(r.f.size(), i + batch)));
    const auto a = model::point_receptance(track, rail, r.x, dir, part);
    r.alpha.insert(r.alpha.end(), a.begin(), a.end());
    if (o.progress)
      *o.progress << fmt::format("\rreceptance: {} / {} frequencies ({} DOFs)", r.alpha.size(),
                                 r.f.size(), r.dofs)
                  << std::flush;
  }
  if (o.progress) *o.progress << "\n";
  return r;
}

}  // namespace railflex::run
