#pragma once
// Reference solutions with an error bar (docs/reference-solutions.md): a ladder of runs that
// refine one thing at a time (the integrator's tolerance, or a discretisation parameter: rail
// elements per bay, the track window, the wheelset modes kept, the FASTSIM grid), the channels
// sampled at common output times, and per channel the estimated error of the finest run.
//
// Estimator. With the refinement parameter h_k of level k (rtol, or an element length)
// shrinking by a constant ratio rho = h_{k+1} / h_k < 1, and e_k = C h_k^q the error of level k,
// the changes d_k = ||y_k - y_{k+1}|| (RMS or max over the window) satisfy
// d_{k+1} / d_k = rho^q, i.e. log d_k = q log h_{k+1} + const. The order q is observed (not
// assumed): the least-squares slope of log d_k against log h_{k+1} over the ladder (with three
// levels, the one observed order); it is confirmed when q > kMinOrder and the last change is
// the smallest. Then the error of the finest level is the remaining tail of
// the geometric series, e = d_last rho^q / (1 - rho^q) (Richardson extrapolation; q capped at
// LadderOptions::max_order_used), times a safety
// factor F_s (Roache's grid-convergence index uses F_s = 1.25 with a confirmed order): the
// estimate is meant to bound the true error and to stay within a documented factor of it. An
// unconfirmed order gives e = F_s d_last and the channel is not converged.

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "solvers/integrator.hpp"

namespace railflex::study {

// Channels sampled at common output times.
struct Samples {
  std::vector<double> t;
  std::vector<std::string> channels, units;
  std::vector<std::vector<double>> values;  // [channel][sample]
};

struct LadderLevel {
  std::string label;  // e.g. "rtol = 1e-08", "track.rail.elements_per_bay = 6"
  double h = 0.0;     // refinement parameter, decreasing along the ladder (rtol, 1 / elements)
  std::function<std::unique_ptr<model::DaeSystem>()> make_system;
  solvers::IntegratorOptions options;
  std::string integrator = "ida";
  // Levels with the same non-empty key are the same run (e.g. a discretisation ladder's first
  // level, the case's default, is the previous ladder's finest run): with
  // LadderOptions::runs_by_key, the first one's result is reused.
  std::string reuse_key;
};

struct LevelRun {
  std::string label;
  double h = 0.0;
  bool ok = false;
  std::string message;  // why it failed
  double cpu_s = 0.0;   // 0 for a reused run
  long steps = 0;
  bool reused = false;  // the result of an earlier level with the same key
  Samples samples;
};

inline constexpr double kNoEstimate = std::numeric_limits<double>::quiet_NaN();

struct ChannelEstimate {
  std::string channel, unit;
  // Standard deviation of the finest level's channel over the window: its dynamic part, the
  // scale of the relative figures (a wheel force carries a large static mean).
  double scale = 0.0;
  std::vector<double> change_rms, change_max;  // d_k between levels k and k + 1 [unit]
  std::vector<double> orders;  // observed orders of consecutive level triples (diagnostics)
  double order = kNoEstimate;  // the observed order (least-squares slope, see above)
  bool order_confirmed = false;
  double error_rms = kNoEstimate, error_max = kNoEstimate;  // of the finest level [unit]
  bool converged = false;  // order confirmed and error_rms <= target * scale
};

struct LadderOptions {
  double target = 1e-3;       // error over the channel's dynamic scale that counts as converged
  double window_begin = 0.0;  // samples with t >= window_begin enter the estimates [s]
  double safety = 1.25;       // F_s
  // Largest order the extrapolation uses. A tolerance ladder caps it at 1: an integrator's
  // global error falls about in proportion to its tolerance (tolerance proportionality), and a
  // faster fall seen between two levels is the luck of one step-size sequence, which the next
  // level need not repeat (measured on the exact oscillator and the Bari wheelset,
  // docs/reference-solutions.md).
  double max_order_used = std::numeric_limits<double>::infinity();
  double max_cpu_s = 0.0;           // CPU budget of the whole ladder (0: none)
  bool stop_when_converged = true;  // stop once every channel converged (after 3 levels)
  // Runs by LadderLevel::reuse_key, shared by the ladders of one computation (may be null).
  std::map<std::string, LevelRun>* runs_by_key = nullptr;
};

struct LadderResult {
  std::vector<LevelRun> runs;  // in ladder order; the last ok one is the finest
  std::vector<ChannelEstimate> channels;
  bool converged = false;
  std::string message;  // what stopped the ladder, or which channel did not converge
};

inline constexpr double kMinOrder = 0.5;

// Integrates one level, sampling the channels at the output times.
LevelRun run_level(const LadderLevel& level, const std::vector<std::string>& channels,
                   const std::vector<double>& output_times, double t_end);

// The estimator above on ok runs of one ladder (the h of each, the samples of each).
std::vector<ChannelEstimate> estimate_errors(const std::vector<LevelRun>& runs,
                                             const LadderOptions& options);

// Runs the levels in order until every channel converged (after at least three levels), the
// levels run out, a level fails or the budget is spent.
LadderResult run_ladder(const std::vector<LadderLevel>& levels,
                        const std::vector<std::string>& channels,
                        const std::vector<double>& output_times, double t_end,
                        const LadderOptions& options,
                        const std::function<void(const LevelRun&)>& progress = {});

}  // namespace railflex::study
