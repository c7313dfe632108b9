// `railflex receptance`: point receptance of a track preset (frequency domain).
//   (K - w^2 M + i w C) u = F, alpha = u(x) / F, written as f_hz,
//   receptance_m_per_n (magnitude), phase_rad.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/command.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/track_file.hpp"
#include "model/common/errors.hpp"
#include "run/analyses.hpp"

namespace {

using namespace railflex;

struct ReceptanceOptions {
  std::string track;
  std::string at = "midspan";
  std::string dir = "vertical";
  std::string rail = "left";
  double f_from = 10.0, f_to = 3000.0, f_step = 2.0;
  std::string out;
  std::vector<std::string> set;
};

int run_receptance(const ReceptanceOptions& o) {
  if (!o.out.empty()) io::check_output_file(o.out, "--out");
  const auto r = run::track_receptance(
      {o.track, o.set, o.at, o.dir, o.rail, o.f_from, o.f_to, o.f_step, &std::cerr});
  const auto& f = r.f;
  const auto& alpha = r.alpha;
  const auto& params = r.params;
  const double x = r.x;

  std::ostringstream text;
  text.precision(10);
  io::write_csv_header(text, {"f_hz", "receptance_m_per_n", "phase_rad"});
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double row[3] = {f[i], std::abs(alpha[i]), std::arg(alpha[i])};
    io::write_csv_row(text, row);
  }
  if (o.out.empty() || io::is_stdout(o.out)) {
    io::write_file_atomically("-", text.str());
  } else {
    io::write_file_atomically(o.out, text.str(), "--out");
    fmt::print(stderr,
               "railflex receptance: wrote {} ({} frequencies; track {}, {} rail, {}, x = {} m, {} "
               "DOFs)\n",
               o.out, f.size(), params.name, o.rail, o.dir, x, r.dofs);
  }
  return 0;
}

const bool registered = cli::register_command(
    "receptance", "Point receptance (m/N) of a track preset by a direct sparse complex solve",
    [](CLI::App& app) -> cli::Runner {
      auto o = std::make_shared<ReceptanceOptions>();
      app.add_option("--track", o->track, "track preset, e.g. cases/tracks/zhai-ballasted-0.6.toml")
          ->required();
      app.add_option("--at", o->at,
                     "midspan (of the central bay) or sleeper (above the central sleeper)");
      app.add_option("--dir", o->dir, "vertical or lateral force and response");
      app.add_option("--rail", o->rail, "left or right");
      app.add_option("--f-from", o->f_from, "first frequency [Hz]");
      app.add_option("--f-to", o->f_to, "last frequency [Hz]");
      app.add_option("--f-step", o->f_step, "frequency step [Hz]");
      app.add_option(
          "--out", o->out,
          "CSV file (f_hz, receptance_m_per_n, phase_rad); standard output if absent or -");
      app.add_option("--set", o->set, "override a track key, e.g. --set pad.kz=1.2e8");
      return [o] { return run_receptance(*o); };
    });

}  // namespace
