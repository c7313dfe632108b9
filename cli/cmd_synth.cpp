// `railflex synth`: a synthetic "measurement" for testing a fit design (docs/identification.md,
// "Synthetic records"): the case run at a tight tolerance, its channels sampled at the case's
// sample rate, plus seeded white Gaussian noise, optionally on a random track irregularity that
// a fit does not know.
//
//   railflex synth CASE.toml --channel ab1l_acc_z [--channel ...] [--set key=value ...]
//       [--noise SIGMA | --noise 3%] [--seed N] [--random-irregularity SPECTRUM]
//       [--irregularity-seed N] [--t-begin T] [--t-end T] [--rtol 1e-9] [--atol 1e-12]
//       --out FILE.csv
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <random>

#include "cli/command.hpp"
#include "cli/noise_level.hpp"
#include "identification/case_simulator.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"

namespace {

using railflex::InputError;
namespace id = railflex::identification;

struct Options {
  std::string case_file, out, noise = "0", random_irregularity;
  std::vector<std::string> channels, set;
  double t_begin = 0.0, t_end = 0.0, rtol = 1e-9, atol = 1e-12;
  unsigned long long seed = 1, irregularity_seed = 1;
};

int run(const Options& o) {
  if (o.channels.empty()) throw InputError("railflex synth: give at least one --channel");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0))
    throw InputError(fmt::format("--rtol {} and --atol {} must be > 0", o.rtol, o.atol));
  // --noise SIGMA (channel units) or R% of each channel's RMS.
  const auto noise = railflex::cli::parse_noise_level(o.noise, "--noise");
  // The case without the random irregularity (for its speed and start), whose keys a --set may
  // refine (e.g. irregularity.synth.components=vertical).
  std::vector<std::string> sets;
  for (const auto& s : o.set)
    if (o.random_irregularity.empty() || s.rfind("irregularity.synth.", 0) != 0) sets.push_back(s);
  const auto base = railflex::io::load_run_case(o.case_file, sets);
  sets = o.set;
  if (!o.random_irregularity.empty()) {
    // A PSD realisation over the whole run, tabulated (docs/excitations.md).
    const double x0 = base.system.start_position - 100.0;
    const double x1 = base.system.start_position + base.system.speed * base.run.t_end + 100.0;
    for (const auto& s : {fmt::format("irregularity.synth.type=\"psd\""),
                          fmt::format("irregularity.synth.spectrum=\"{}\"", o.random_irregularity),
                          fmt::format("irregularity.synth.seed={}", o.irregularity_seed),
                          std::string("irregularity.synth.tabulate_step=0.0125"),
                          fmt::format("irregularity.synth.x_begin={:.17g}", x0),
                          fmt::format("irregularity.synth.x_end={:.17g}", x1)})
      sets.insert(sets.begin(), s);  // before the user's sets: theirs win
  }
  const double t_end = o.t_end > 0.0 ? o.t_end : base.run.t_end;
  const double fs = base.run.sample_rate;
  std::vector<double> times;
  for (long k = 1; static_cast<double>(k) / fs <= t_end * (1 + 1e-12); ++k)
    if (static_cast<double>(k) / fs >= o.t_begin) times.push_back(static_cast<double>(k) / fs);
  if (times.empty()) throw InputError("railflex synth: no sample in [--t-begin, --t-end]");
  std::vector<id::Observation> obs;
  for (const auto& ch : o.channels) obs.push_back({ch, times, {}, 1.0});
  id::CaseSimulatorSpec spec;
  spec.case_file = o.case_file;
  spec.sets = sets;
  spec.rtol = o.rtol;
  spec.atol = o.atol;
  const id::CaseSimulator sim(spec, {}, obs);
  std::vector<std::vector<double>> y;
  sim.simulate({}, y);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<double> sigma;
  for (const auto& ch : y) sigma.push_back(noise.sigma(ch));
  for (std::size_t i = 0; i < times.size(); ++i)
    for (std::size_t k = 0; k < y.size(); ++k) y[k][i] += sigma[k] * unit(rng);
  railflex::io::AtomicFile f(o.out);
  std::vector<std::string> cols{"t"};
  cols.insert(cols.end(), o.channels.begin(), o.channels.end());
  railflex::io::write_csv_header(f.stream(), cols);
  std::vector<double> row(cols.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    row[0] = times[i];
    for (std::size_t k = 0; k < y.size(); ++k) row[k + 1] = y[k][i];
    railflex::io::write_csv_row(f.stream(), row);
  }
  f.commit();
  fmt::print("wrote {}: {} samples of {} channels at {} Hz, rtol {:g} atol {:g}, noise", o.out,
             times.size(), y.size(), fs, o.rtol, o.atol);
  for (std::size_t k = 0; k < y.size(); ++k)
    fmt::print("{} {} {:.4g}", k ? "," : "", o.channels[k], sigma[k]);
  fmt::print(" (seed {}){}\n", o.seed,
             o.random_irregularity.empty()
                 ? ""
                 : fmt::format(", random irregularity {} (seed {})", o.random_irregularity,
                               o.irregularity_seed));
  return 0;
}

const bool registered = railflex::cli::register_command(
    "synth", "Synthetic measured record: a tight-tolerance run plus seeded noise",
    [](CLI::App& app) -> railflex::cli::Runner {
      auto o = std::make_shared<Options>();
      app.add_option("case", o->case_file, "Run case (TOML)")->required();
      app.add_option("--channel,--channels", o->channels, "Channel (repeatable)");
      app.add_option("--set", o->set, "Override key=value (repeatable)");
      app.add_option("--noise", o->noise,
                     "White noise: SIGMA in the channel's unit, or R% of each channel's RMS")
          ->default_val("0");
      app.add_option("--seed", o->seed, "Seed of the noise")->default_val(1);
      app.add_option("--random-irregularity", o->random_irregularity,
                     "Add a random PSD irregularity irregularity.synth: german_low, german_high, "
                     "tbt3352, fra (refine it with --set irregularity.synth.KEY=VALUE)");
      app.add_option("--irregularity-seed", o->irregularity_seed, "Seed of its phases")
          ->default_val(1);
      app.add_option("--t-begin", o->t_begin, "First sample time [s]");
      app.add_option("--t-end", o->t_end, "Last sample time [s] (default: run.t_end)");
      app.add_option("--rtol", o->rtol, "Relative tolerance")->default_val(1e-9);
      app.add_option("--atol", o->atol, "Absolute tolerance [m]")->default_val(1e-12);
      app.add_option("--out", o->out, "Output CSV")->required();
      return [o] { return run(*o); };
    });

}  // namespace
