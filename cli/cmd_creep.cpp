// `railflex creep`: tangential contact forces of one Hertzian patch for given
// creepages, by one of the creep laws, optionally swept over a creepage range.
// Output columns: xi, eta [-], phi [1/m], fx, fy [N], mz [N m] (forces on the
// wheel in the contact frame; docs/contact-mechanics.md).

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "model/common/errors.hpp"
#include "model/contact/creep_laws.hpp"

namespace {

using railflex::InputError;
namespace model = railflex::model;

struct CreepOptions {
  double a = 0.0, b = 0.0, load = 0.0;
  double mu = 0.3;
  double xi = 0.0, eta = 0.0, phi = 0.0;
  std::string law = "she";
  std::vector<std::string> sweep;
  std::string out;
  std::string coefficients_out;
  double youngs = 2.1e11, nu = 0.28;
  int nx = 20, ny = 20;
  double k_a = 1.0, k_s = 1.0;
};

void require_positive(double v, const char* option, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError(fmt::format("{}: {} must be a number > 0, got {}", option, what, v));
}

double parse_number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    throw InputError(fmt::format("--sweep: '{}' in {} is not a number", text, what));
  return v;
}

// "--sweep xi|eta|phi START:STEP:STOP" -> (variable index, values).
std::pair<int, std::vector<double>> parse_sweep(const std::vector<std::string>& s) {
  const char* form = "expected --sweep xi|eta|phi START:STEP:STOP, e.g. --sweep xi 0:0.001:0.01";
  if (s.size() != 2) throw InputError(fmt::format("--sweep: {}", form));
  int var = -1;
  if (s[0] == "xi") var = 0;
  if (s[0] == "eta") var = 1;
  if (s[0] == "phi") var = 2;
  if (var < 0) throw InputError(fmt::format("--sweep: unknown creepage '{}'; {}", s[0], form));
  const std::string& r = s[1];
  const auto c1 = r.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : r.find(':', c1 + 1);
  if (c2 == std::string::npos || r.find(':', c2 + 1) != std::string::npos)
    throw InputError(fmt::format("--sweep: range '{}' malformed; {}", r, form));
  const double start = parse_number(r.substr(0, c1), r);
  const double step = parse_number(r.substr(c1 + 1, c2 - c1 - 1), r);
  const double stop = parse_number(r.substr(c2 + 1), r);
  if (!(step != 0.0) || (stop - start) / step < 0.0)
    throw InputError(fmt::format(
        "--sweep: step {} does not lead from {} to {}; the step must be non-zero and point "
        "from START to STOP",
        step, start, stop));
  const double count = std::floor((stop - start) / step + 1e-9) + 1.0;
  if (count > 1e6) throw InputError("--sweep: more than 1e6 points requested");
  std::vector<double> values;
  for (int i = 0; i < static_cast<int>(count); ++i) values.push_back(start + i * step);
  return {var, values};
}

int run_creep(const CreepOptions& o) {
  require_positive(o.a, "--a", "the semi-axis in the rolling direction [m]");
  require_positive(o.b, "--b", "the lateral semi-axis [m]");
  require_positive(o.load, "--load", "the normal load [N]");
  require_positive(o.mu, "--mu", "the friction coefficient");
  require_positive(o.youngs, "--E", "Young's modulus [Pa]");
  // A Hertzian wheel-rail patch is millimetres; Kalker's table covers a/b in [0.1, 10]
  // (extrapolated to 0.01 ... 100).
  for (const auto& [v, name] : {std::pair{o.a, "--a"}, {o.b, "--b"}})
    if (!(v <= 0.1))
      throw InputError(fmt::format(
          "{}: a semi-axis must lie in (0, 0.1] m (a wheel-rail patch is a few mm), got {}", name,
          v));
  if (!(o.a / o.b >= 0.01 && o.a / o.b <= 100.0))
    throw InputError(fmt::format(
        "--a/--b: the ratio a/b = {:.4g} must lie in [0.01, 100] (Kalker's coefficients)",
        o.a / o.b));
  if (!(o.load <= 1e7))
    throw InputError(fmt::format("--load: the normal load must lie in (0, 1e7] N, got {}", o.load));
  if (!(o.mu <= 1.0))
    throw InputError(fmt::format(
        "--mu: the friction coefficient must lie in (0, 1] (as contact.friction), got {}", o.mu));
  if (!(o.nu > 0.0 && o.nu < 0.5))
    throw InputError(fmt::format(
        "--nu: Poisson's ratio must lie in (0, 0.5) (as contact.poisson_ratio), got {}", o.nu));
  model::CreepLaw law;
  if (!model::parse_creep_law(o.law.c_str(), law))
    throw InputError(fmt::format(
        "--law: unknown creep law '{}'; expected kalker, she, fastsim or polach", o.law));
  if (o.nx < 1 || o.ny < 1 || o.nx > 2000 || o.ny > 2000)
    throw InputError(fmt::format(
        "--nx/--ny: the FASTSIM grid needs 1..2000 cells per direction, got {} x {}", o.nx, o.ny));
  if (!(o.k_a > 0.0 && o.k_a <= 1.0) || !(o.k_s > 0.0 && o.k_s <= 1.0))
    throw InputError(fmt::format(
        "--ka/--ks: Polach's reduction factors must lie in (0, 1], got {} / {}", o.k_a, o.k_s));
  // Creepages: |xi|, |eta| <= 1 (full slip is 1), |phi| <= 100 1/m (flange contact ~ 2 1/m).
  for (const auto& [v, name, lim] :
       {std::tuple{o.xi, "--xi", 1.0}, {o.eta, "--eta", 1.0}, {o.phi, "--phi", 100.0}})
    if (!(std::abs(v) <= lim))
      throw InputError(fmt::format("{}: expected a creepage within ±{:g}{}, got {}", name, lim,
                                   lim > 1.0 ? " 1/m" : "", v));

  std::vector<model::Creepages> points;
  if (o.sweep.empty()) {
    points.push_back({o.xi, o.eta, o.phi});
  } else {
    const auto [var, values] = parse_sweep(o.sweep);
    for (double v : values) {
      model::Creepages c{o.xi, o.eta, o.phi};
      (var == 0 ? c.xi : var == 1 ? c.eta : c.phi) = v;
      points.push_back(c);
    }
  }

  const model::CreepPatch patch = model::make_creep_patch(o.a, o.b, o.load, o.youngs, o.nu, o.mu);
  model::FastsimParameters fastsim;
  fastsim.nx = o.nx;
  fastsim.ny = o.ny;
  model::PolachParameters polach;
  polach.k_a = o.k_a;
  polach.k_s = o.k_s;

  std::vector<std::array<double, 6>> rows;
  for (const auto& c : points)
    if (!(std::abs(c.xi) <= 1.0 && std::abs(c.eta) <= 1.0 && std::abs(c.phi) <= 100.0))
      throw InputError(fmt::format(
          "--sweep: the creepages (xi {}, eta {}, phi {} 1/m) leave |xi|, |eta| <= 1, |phi| <= "
          "100 1/m",
          c.xi, c.eta, c.phi));
  for (const auto& c : points) {
    const auto f = model::creep_forces(law, c, patch, false, fastsim, polach);
    rows.push_back({c.xi, c.eta, c.phi, f.fx, f.fy, f.mz});
  }

  if (railflex::io::is_stdout(o.out) && railflex::io::is_stdout(o.coefficients_out))
    throw InputError("--out - and --coefficients-out -: only one of them can be standard output");
  if (!o.coefficients_out.empty()) {
    // Kalker C_ij over a/b = 0.01 ... 100 (401 points, log-spaced) at --nu.
    std::ostringstream text;
    text.precision(17);
    railflex::io::write_csv_header(text, {"a_over_b", "c11", "c22", "c23", "c33"});
    for (int i = 0; i <= 400; ++i) {
      const double r = std::pow(10.0, -2.0 + 4.0 * i / 400.0);
      const auto k = model::kalker_coefficients(r, o.nu);
      railflex::io::write_csv_row(text, std::array<double, 5>{r, k.c11, k.c22, k.c23, k.c33});
    }
    railflex::io::write_file_atomically(o.coefficients_out, text.str(), "--coefficients-out");
  }
  if (!o.out.empty()) {
    std::ostringstream text;
    text.precision(17);
    railflex::io::write_csv_header(text, {"xi", "eta", "phi", "fx", "fy", "mz"});
    for (const auto& r : rows) railflex::io::write_csv_row(text, r);
    railflex::io::write_file_atomically(o.out, text.str(), "--out");
  }
  // The table goes to stderr when a CSV owns stdout.
  std::FILE* say = railflex::io::is_stdout(o.out) || railflex::io::is_stdout(o.coefficients_out)
                       ? stderr
                       : stdout;
  fmt::print(say,
             "# law {}  a {:.6g} m  b {:.6g} m  N {:.6g} N  mu {:.4g}  E {:.4g} Pa  nu {:.4g}\n",
             model::creep_law_name(law), o.a, o.b, o.load, o.mu, o.youngs, o.nu);
  fmt::print(say, "# C11 {:.4f}  C22 {:.4f}  C23 {:.4f}  C33 {:.4f}  (Kalker, a/b = {:.4g})\n",
             patch.kalker.c11, patch.kalker.c22, patch.kalker.c23, patch.kalker.c33, o.a / o.b);
  fmt::print(say, "{:>13} {:>13} {:>13} {:>13} {:>13} {:>13}\n", "xi", "eta", "phi[1/m]", "fx[N]",
             "fy[N]", "mz[Nm]");
  for (const auto& r : rows)
    fmt::print(say, "{:13.6g} {:13.6g} {:13.6g} {:13.6g} {:13.6g} {:13.6g}\n", r[0], r[1], r[2],
               r[3], r[4], r[5]);
  return 0;
}

const bool registered = railflex::cli::register_command(
    "creep", "Creep forces of a Hertzian patch (Kalker, SHE, FASTSIM, Polach)",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<CreepOptions>();
      app.add_option("--a", o->a, "semi-axis in the rolling direction [m]")->required();
      app.add_option("--b", o->b, "lateral semi-axis [m]")->required();
      app.add_option("--load", o->load, "normal load N [N]")->required();
      app.add_option("--mu", o->mu, "friction coefficient")->capture_default_str();
      app.add_option("--xi", o->xi, "longitudinal creepage [-]")->capture_default_str();
      app.add_option("--eta", o->eta, "lateral creepage [-]")->capture_default_str();
      app.add_option("--phi", o->phi, "spin creepage [1/m]")->capture_default_str();
      app.add_option("--law", o->law, "kalker | she | fastsim | polach")->capture_default_str();
      app.add_option("--sweep", o->sweep, "sweep one creepage: xi|eta|phi START:STEP:STOP")
          ->expected(2);
      app.add_option("--out", o->out,
                     "write the rows as CSV (xi,eta,phi,fx,fy,mz; - : standard output)");
      app.add_option("--coefficients-out", o->coefficients_out,
                     "also write Kalker C11..C33 over a/b = 0.01..100 at --nu as CSV "
                     "(a_over_b,c11,c22,c23,c33)");
      app.add_option("--E", o->youngs, "Young's modulus [Pa]")->capture_default_str();
      app.add_option("--nu", o->nu, "Poisson's ratio")->capture_default_str();
      app.add_option("--nx", o->nx, "FASTSIM elements per strip")->capture_default_str();
      app.add_option("--ny", o->ny, "FASTSIM strips")->capture_default_str();
      app.add_option("--ka", o->k_a, "Polach reduction factor k_A (stick)")->capture_default_str();
      app.add_option("--ks", o->k_s, "Polach reduction factor k_S (slip)")->capture_default_str();
      return [o] { return run_creep(*o); };
    });

}  // namespace
