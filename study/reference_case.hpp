#pragma once
// Reference solutions of a case (`railflex reference`, docs/reference-solutions.md): a tolerance
// ladder at the case's discretisation, then one ladder per discretisation parameter at the
// finest tolerance (each with the ladders before it at their finest values), and the reference:
// the finest run of all, with per channel its estimated error split into the time-integration
// and the discretisation parts (study/reference.hpp gives the estimator).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "io/run_case.hpp"
#include "study/reference.hpp"

namespace railflex::study {

// A discretisation ladder: the case keys it sets at each level (values as TOML text) and the
// level's refinement parameter h (decreasing).
struct Refinement {
  std::string name;                            // e.g. "rail elements per bay"
  std::vector<std::vector<std::string>> sets;  // per level: "key=value" overrides
  std::vector<double> h;
  bool asymptotic = true;  // h is a length scale with a convergence order (else: no order)
};

struct ReferencePlan {
  std::vector<double> tolerances;  // rtol of the tolerance ladder, decreasing
  std::vector<Refinement> refinements;
  std::vector<std::string> channels;
  double target = 1e-3;       // relative to each channel's dynamic scale (its standard deviation)
  double window_begin = 0.0;  // [s] from t0 (default: the case's run.transient)
  double max_cpu_s = 0.0;     // budget of the whole computation (0: none)
};

// The default plan of a case: the tolerance ladder 1e-6 ... 1e-9 (atol scaled by the case's
// atol / rtol), rail elements per bay x1, x2, x4 (FE track), the moving window's margins and
// end zones x1, x2, x4, the wheelset's modes up to fmax x1, x1.5, x2 (flexible wheelset), the
// FASTSIM grid x1, x2, x4 (creep law fastsim); channels w1l_normal_force, w1l_lateral_force,
// ab1l_acc_z.
ReferencePlan default_plan(const io::RunCase& run_case);

struct ChannelError {
  std::string channel, unit;
  double scale = 0.0;                     // standard deviation over the window [unit]
  double time_rms = 0.0, time_max = 0.0;  // time-integration part [unit]
  struct Part {
    std::string refinement;
    double rms = 0.0, max = 0.0, order = kNoEstimate;
    bool order_confirmed = false;
  };
  std::vector<Part> discretisation;
  double total_rms = 0.0, total_max = 0.0;  // sums of the parts [unit]
  bool converged = false;
};

struct ReferenceSolution {
  LadderResult tolerance;
  std::vector<LadderResult> refinements;
  std::vector<std::string> refinement_names;
  Samples reference;  // the finest run
  std::string finest_label;
  std::vector<ChannelError> errors;
  bool converged = false;
  std::string message;
  double cpu_s = 0.0;
};

// The plan's runs, one line each, with a rough cost estimate (a calibration run of the coarsest
// level over min(t_end, 0.02 s), scaled by the tolerance and the refinement).
std::vector<std::string> describe_plan(const std::filesystem::path& case_file,
                                       const std::vector<std::string>& overrides,
                                       const ReferencePlan& plan, double t_end);

ReferenceSolution compute_reference_solution(
    const std::filesystem::path& case_file, const std::vector<std::string>& overrides,
    const ReferencePlan& plan, double t_end,
    const std::function<void(const std::string& ladder, const LevelRun&)>& progress = {});

// DIR/reference.csv (t and the channels at full precision), DIR/reference.json (format
// "railflex-reference": the case, the plan, per channel the error split, the ladders' runs)
// and DIR/ladder.csv (one row per run).
void write_reference(const std::filesystem::path& dir, const ReferenceSolution& ref,
                     const ReferencePlan& plan, const io::RunCase& run_case);

// A reference written by write_reference (compare --reference FILE).
struct StoredReference {
  Samples samples;
  std::vector<ChannelError> errors;
  std::string case_sha256;
};
StoredReference read_reference(const std::filesystem::path& json_file);

}  // namespace railflex::study
