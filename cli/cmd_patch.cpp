// `railflex patch`: Hertz contact patch and Kalker creep coefficients of both
// wheels of a rigid wheelset at a lateral shift y, for a given normal load per
// contact (docs/contact-mechanics.md). Geometry as for `railflex contact`.
// CSV columns (SI): side, y_wheel, y_rail [m], delta [rad], a, b [m],
// approach [m], p_max [Pa], c_hertz [N/m^1.5], f11, f22 [N], f23 [N m], f33 [N m^2].

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/contact_setup.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "model/contact/geometry_wheelset.hpp"
#include "model/contact/hertz.hpp"
#include "model/contact/kalker.hpp"

namespace railflex::cli {
namespace {

struct PatchOptions {
  GeometryOptions geometry;
  double y = 0.0, yaw = 0.0;
  double load = 0.0;
  double youngs = 2.1e11, nu = 0.28;
  std::string out;
};

int run_patch(const PatchOptions& o) {
  if (!(o.load > 0.0 && o.load <= 1e7))
    throw InputError(fmt::format(
        "--load: the normal load per contact must lie in (0, 1e7] N (a static wheel load is "
        "about 1e5 N), got {}",
        o.load));
  if (!(o.youngs > 0.0) || !std::isfinite(o.youngs))
    throw InputError(fmt::format("--E: Young's modulus must be a number > 0 Pa, got {}", o.youngs));
  if (!(o.nu > 0.0 && o.nu < 0.5))
    throw InputError(fmt::format(
        "--nu: Poisson's ratio must lie in (0, 0.5) (as contact.poisson_ratio of a run case), "
        "got {}",
        o.nu));
  if (!(std::abs(o.y) <= 0.05))
    throw InputError(fmt::format("--y: expected a lateral shift within ±0.05 m, got {}", o.y));
  if (!(std::abs(o.yaw) <= 0.1))
    throw InputError(fmt::format("--yaw: expected a yaw angle within ±0.1 rad, got {}", o.yaw));
  const model::TrackGeometry track = o.geometry.resolve();
  const model::WheelProfile wheel = io::load_wheel_profile(o.geometry.wheel);
  const model::RailProfile rail =
      io::load_rail_profile(o.geometry.rail, track.inclination, o.geometry.rail_file_inclination);
  const model::WheelsetGeometry ws = model::make_wheelset_geometry(wheel, rail, track);
  model::QuasiStaticOptions qo;
  qo.gap_tolerance = o.geometry.gap_tol;
  const model::QuasiStaticState state = model::solve_quasi_static(ws, o.y, o.yaw, qo);

  const double estar = model::effective_modulus(o.youngs, o.nu);
  const double g = model::shear_modulus(o.youngs, o.nu);
  std::ostringstream csv;
  csv.precision(17);
  io::write_csv_header(csv, {"side", "y_wheel", "y_rail", "delta", "a", "b", "approach", "p_max",
                             "c_hertz", "f11", "f22", "f23", "f33"});
  std::FILE* say = io::is_stdout(o.out) ? stderr : stdout;  // the CSV may own stdout
  fmt::print(say,
             "railflex patch: wheel {} on rail {}, y = {} m, yaw = {} rad, N = {} N per contact, "
             "E = {} Pa, nu = {}\n",
             wheel.name, rail.name, o.y, o.yaw, o.load, o.youngs, o.nu);
  for (const auto side : {model::Side::left, model::Side::right}) {
    const bool left = side == model::Side::left;
    const model::ContactSet& set = left ? state.left : state.right;
    const int n_contacts = left ? state.n_left : state.n_right;
    const model::ContactPoint& p = set.points[0];
    // Curvatures: wheel rolling cos(delta_w)/r, transverse profile curvatures
    // (positive = convex), rail longitudinal 0 (model/contact/hertz.hpp).
    const model::RelativeCurvatures c = model::relative_curvatures(
        p.rolling_radius, p.wheel_contact_angle, p.wheel_curvature_transverse,
        p.rail_curvature_transverse, p.rail_curvature_longitudinal);
    if (!(c.b > 0.0))
      throw ModelError(fmt::format(
          "{} wheel: the contact at y_wheel = {:.4f} m is conformal or concave (B = {:.4g} 1/m); "
          "Hertz theory does not apply",
          left ? "left" : "right", p.y_wheel, c.b));
    const model::HertzConstants h = model::hertz_constants(c.a, c.b, estar);
    const model::HertzPatch patch = model::hertz_patch(h, o.load);
    // Hertz theory needs a patch small against the bodies' radii of curvature.
    if (!(std::max(patch.a, patch.b) <= 0.1 * p.rolling_radius))
      throw InputError(fmt::format(
          "--load {} N: the {} patch (a = {:.3g} m, b = {:.3g} m) is not small against the "
          "rolling radius {:.3g} m (Hertz theory needs a, b below a tenth of it); give a smaller "
          "load",
          o.load, left ? "left" : "right", patch.a, patch.b, p.rolling_radius));
    const model::KalkerCoefficients k = model::kalker_coefficients(patch.a / patch.b, o.nu);
    const model::CreepCoefficients f = model::creep_coefficients(patch.a, patch.b, g, k);
    fmt::print(say,
               "{:>5}: contact y_wheel {:.6g} m, y_rail {:.6g} m, delta {:.6g} rad, r {:.6g} m{}\n",
               left ? "left" : "right", p.y_wheel, p.y_rail, p.contact_angle, p.rolling_radius,
               n_contacts > 1
                   ? fmt::format(" ({} contacts within the gap tolerance; first shown)", n_contacts)
                   : "");
    fmt::print(say,
               "       A {:.6g} 1/m, B {:.6g} 1/m: a {:.6g} m, b {:.6g} m, approach {:.6g} m, "
               "p_max {:.6g} Pa, C_H {:.6g} N/m^1.5\n",
               c.a, c.b, patch.a, patch.b, patch.approach, patch.p_max, h.c_hertz);
    fmt::print(say,
               "       Kalker C11 {:.4f} C22 {:.4f} C23 {:.4f} C33 {:.4f}: f11 {:.6g} N, "
               "f22 {:.6g} N, f23 {:.6g} N m, f33 {:.6g} N m^2\n",
               k.c11, k.c22, k.c23, k.c33, f.f11, f.f22, f.f23, f.f33);
    csv << (left ? "left" : "right") << ',';
    const std::vector<double> row = {p.y_wheel, p.y_rail,       p.contact_angle, patch.a,
                                     patch.b,   patch.approach, patch.p_max,     h.c_hertz,
                                     f.f11,     f.f22,          f.f23,           f.f33};
    io::write_csv_row(csv, row);
  }
  if (!o.out.empty()) {
    io::write_file_atomically(o.out, csv.str(), "--out");
    if (!io::is_stdout(o.out)) fmt::print("output = {}\n", o.out);
  }
  return 0;
}

const bool registered = register_command(
    "patch", "Hertz patch and Kalker creep coefficients of both wheels at a lateral shift",
    [](CLI::App& app) -> Runner {
      auto o = std::make_shared<PatchOptions>();
      o->geometry.add(app);
      app.add_option("--y", o->y, "lateral shift of the wheelset [m]")->capture_default_str();
      app.add_option("--yaw", o->yaw, "yaw angle of the wheelset [rad]")->capture_default_str();
      app.add_option("--load", o->load, "normal load N of each contact [N]")->required();
      app.add_option("--E", o->youngs, "Young's modulus [Pa]")->capture_default_str();
      app.add_option("--nu", o->nu, "Poisson's ratio")->capture_default_str();
      app.add_option("--out", o->out, "write one row per wheel as CSV (- : standard output)");
      return [o] { return run_patch(*o); };
    });

}  // namespace
}  // namespace railflex::cli
