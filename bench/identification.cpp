// Cost of parameter identification on the FE track (docs/identification.md, "Performance"):
// a twin experiment per scenario, the "measurement" a tight-tolerance run of the case plus
// seeded noise, the fit with central differences on `jobs` threads. Prints runs, wall time,
// the share of sensitivity and plain runs, the estimates against the truth.
//
// Usage: railflex_bench_identification [scenario=pad|track3] [jobs=2] [rtol=1e-7] [atol=1e-10]
//        [sensitivities=0|1] [noise_floor=1|0] [probe=0|1]
//   pad:    the rail-pad stiffness from 0.03 s of axle-box accelerations under sleeper passing
//           (cases/paper/sleeper-300-model1.toml, 2 % noise), time-domain residuals;
//   track3: pad, ballast and subgrade stiffness from 1 s of axle-box spectra (log-PSD bands,
//           20-1000 Hz) under a random irregularity whose phases the fit does not know
//           (cases/paper/psd-300-model1.toml, vertical component only, measured with another
//           seed).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <thread>

#include "identification/case_simulator.hpp"
#include "identification/fit.hpp"
#include "identification/residuals.hpp"

using namespace railflex;
namespace id = railflex::identification;

namespace {

std::map<std::string, std::string> args(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq != std::string::npos) a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return a;
}

struct Scenario {
  std::string case_file;
  std::vector<std::string> sets, truth_sets;  // fit overrides; extra overrides of the record
  std::vector<id::FitParameter> params;
  std::vector<double> truth;
  std::vector<std::string> channels;
  double t0 = 0.0, t1 = 0.0, fs = 0.0, noise = 0.0;  // noise: fraction of each channel's RMS
  id::ResidualKind kind = id::ResidualKind::kTime;
};

id::FitParameter param(std::string name, double initial) {
  id::FitParameter p;
  p.name = std::move(name);
  p.initial = initial, p.lower = 0.0;
  return p;
}

Scenario scenario(const std::string& name) {
  Scenario s;
  if (name == "pad") {
    s.case_file = RAILFLEX_SOURCE_DIR "/cases/paper/sleeper-300-model1.toml";
    s.params = {param("track.pad.kz", 5e7)};
    s.truth = {6.5e7};
    s.channels = {"ab1l_acc_z"};
    s.t0 = 0.005, s.t1 = 0.03, s.fs = 5000, s.noise = 0.02;
  } else {
    s.case_file = RAILFLEX_SOURCE_DIR "/cases/paper/psd-300-model1.toml";
    // Vertical irregularity only: the vertical track stiffnesses are fitted from vertical
    // axle-box accelerations, and the lateral components bring two-point tread contact, on which
    // the case fails at present (docs/identification.md, "Performance").
    s.sets = {"irregularity.rough.components=\"vertical\""};
    s.truth_sets = {"irregularity.rough.seed=7"};
    s.params = {param("track.pad.kz", 5e7), param("track.ballast.kz", 1.2e8),
                param("track.subgrade.kz", 1.0e8)};
    s.truth = {6.5e7, 142.644e6, 85.330e6};
    s.channels = {"ab1l_acc_z", "ab1r_acc_z"};
    s.t0 = 0.1, s.t1 = 1.0, s.fs = 4000, s.noise = 0.03;
    s.kind = id::ResidualKind::kLogPsd;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  auto a = args(argc, argv);
  const std::string name = a.count("scenario") ? a["scenario"] : "pad";
  const int jobs = a.count("jobs") ? std::stoi(a["jobs"]) : 2;
  const double rtol = a.count("rtol") ? std::stod(a["rtol"]) : 1e-7;
  const double atol = a.count("atol") ? std::stod(a["atol"]) : 1e-10;
  const auto s = scenario(name);
  id::Experiment e;
  e.label = name;
  e.spec.case_file = s.case_file;
  e.spec.sets = s.sets;
  for (const auto& p : s.params) e.spec.parameter_names.push_back(p.name);
  e.channels = s.channels;
  for (long k = static_cast<long>(std::ceil(s.t0 * s.fs)); k <= std::lround(s.t1 * s.fs); ++k)
    e.times.push_back(static_cast<double>(k) / s.fs);
  // The record: the truth at rtol 1e-9 (atol 1e-12) with seeded noise.
  const auto w0 = std::chrono::steady_clock::now();
  {
    auto spec = e.spec;
    spec.sets.insert(spec.sets.end(), s.truth_sets.begin(), s.truth_sets.end());
    spec.rtol = 1e-9, spec.atol = 1e-12;
    std::vector<id::Observation> obs;
    for (const auto& ch : s.channels) obs.push_back({ch, e.times, {}, 1.0});
    const id::CaseSimulator truth(spec, s.truth, obs);
    truth.simulate(s.truth, e.measured);
  }
  const double record_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (auto& ch : e.measured) {
    double s2 = 0;
    for (double v : ch) s2 += v * v;
    const double sigma = s.noise * std::sqrt(s2 / static_cast<double>(ch.size()));
    for (double& v : ch) v += sigma * unit(rng);
    e.sigma.push_back(sigma);
  }
  // Spectra: the record's white noise is known here (as a sensor's noise floor would be): its
  // density 2 sigma^2 / f_s is added to the simulated PSD (docs/identification.md).
  if (s.kind != id::ResidualKind::kTime && !(a.count("noise_floor") && a["noise_floor"] == "0"))
    e.noise_floor = e.sigma;
  e.spec.rtol = rtol, e.spec.atol = atol;
  std::vector<double> initial;
  for (const auto& p : s.params) initial.push_back(p.initial);
  id::SpectralOptions spectral;
  spectral.f_min = 20.0, spectral.f_max = 1000.0, spectral.band_hz = 20.0;
  spectral.welch = {0.1, 0.5};
  const id::ExperimentResiduals model(e, s.kind, spectral, initial);
  id::FitOptions o;
  o.jobs = jobs;
  o.sensitivities = a.count("sensitivities") && a["sensitivities"] == "1";
  o.progress = [](const id::FitProgress& p) {
    fmt::print("  iteration {:2d}  cost {:.6g}  runs {}  step {:.3g} sigma  {:.0f} s\n",
               p.iteration, p.cost, p.evaluations, p.step_sigma, p.elapsed_s);
    std::fflush(stdout);
  };
  fmt::print(
      "identification benchmark '{}': {} parameters, {} residuals ({}), rtol {:g} atol {:g}, "
      "{} jobs; record {:.1f} s\n",
      name, s.params.size(), model.size(), id::residual_kind_name(s.kind), rtol, atol, jobs,
      record_s);
  if (a.count("probe") && a["probe"] == "1") {
    // The cost surface near the start and at the truth, without fitting: the cost at the truth
    // (about half the residual count if the noise model holds), and along the first parameter
    // at relative steps 1e-3 and 1e-2 (smooth and quadratic if the central differences of the
    // fit see the cost's slope, erratic if they see the simulation's jitter).
    std::vector<std::pair<std::string, std::vector<double>>> points{{"start", initial},
                                                                    {"truth", s.truth}};
    for (const double f : {-1e-3, 1e-3}) {
      auto th = initial;
      th[0] *= 1.0 + f;
      points.push_back({fmt::format("start, {} x (1 {:+g})", s.params[0].name, f), th});
    }
    std::vector<std::vector<double>> res(points.size(), std::vector<double>(model.size()));
    std::vector<std::thread> pool;
    std::atomic<std::size_t> next{0};
    for (int w = 0; w < jobs; ++w)
      pool.emplace_back([&] {
        for (std::size_t k; (k = next++) < points.size();)
          model.residuals(points[k].second, res[k]);
      });
    for (auto& t : pool) t.join();
    for (std::size_t k = 0; k < points.size(); ++k) {
      double c = 0, dmax = 0;
      for (std::size_t i = 0; i < res[k].size(); ++i)
        c += 0.5 * res[k][i] * res[k][i], dmax = std::max(dmax, std::abs(res[k][i] - res[0][i]));
      fmt::print("  {:40s} cost {:.6g}  max |r - r(start)| {:.4g}\n", points[k].first, c, dmax);
    }
    fmt::print("  residuals at the truth, in order:");
    for (std::size_t i = 0; i < res[1].size(); ++i) fmt::print("{}{:.1f}", i % 20 ? " " : "\n    ", res[1][i]);
    fmt::print("\n");
    return 0;
  }
  const auto r = id::fit(s.params, model, o);
  fmt::print(
      "{}: {} iterations, {} runs ({} failed), wall {:.1f} s; Jacobians {} by sensitivities "
      "({:.1f} s), {} by central differences; plain runs {:.1f} s\n",
      r.termination, r.iterations, r.simulations, r.failed_simulations, r.wall_s,
      r.jacobian_sensitivity, r.sensitivity_s, r.jacobian_differences, r.plain_s);
  for (std::size_t j = 0; j < s.params.size(); ++j)
    fmt::print("  {} = {:.6g} +- {:.3g} (truth {:.6g}: {:+.2f} standard errors)\n",
               s.params[j].name, r.estimate[j], r.std_error[j], s.truth[j],
               (r.estimate[j] - s.truth[j]) / r.std_error[j]);
  fmt::print("  reduced chi-square {:.3g}; {}\n", r.reduced_chi2, r.identifiability.message);
  return 0;
}
