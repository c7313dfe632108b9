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
#include "model/track/receptance.hpp"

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

  if (!o.out.empty()) io::check_output_file(o.out, "--out");
  const model::TrackParams params = io::read_track_file(o.track, o.set);
  const model::TrackModel track(params);
  const model::Rail rail = o.rail == "left" ? model::Rail::left : model::Rail::right;
  const double x =
      o.at == "midspan" ? model::central_midspan_x(track) : model::central_sleeper_x(track);
  std::vector<double> f;
  for (int i = 0; i < static_cast<int>(count); ++i) f.push_back(o.f_from + i * o.f_step);
  // In batches, with a progress line on stderr (one sparse complex solve per frequency).
  std::vector<std::complex<double>> alpha;
  const auto dir = o.dir == "vertical" ? model::ReceptanceDirection::vertical
                                       : model::ReceptanceDirection::lateral;
  const std::size_t batch = std::max<std::size_t>(1, f.size() / 20);
  for (std::size_t i = 0; i < f.size(); i += batch) {
    const std::vector<double> part(
        f.begin() + static_cast<std::ptrdiff_t>(i),
        f.begin() + static_cast<std::ptrdiff_t>(std::min(f.size(), i + batch)));
    const auto a = model::point_receptance(track, rail, x, dir, part);
    alpha.insert(alpha.end(), a.begin(), a.end());
    fmt::print(stderr, "\rreceptance: {} / {} frequencies ({} DOFs)", alpha.size(), f.size(),
               track.size());
  }
  fmt::print(stderr, "\n");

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
               o.out, f.size(), params.name, o.rail, o.dir, x, track.size());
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
