#pragma once
// A simulation of a railflex case for a fit (the same path as `railflex run`: io::load_run_case,
// the coupled system of run/system_factory.hpp, the case's integrator) with the fitted
// parameters applied as `--set key=value` overrides, sampling the observed channels at the
// observation times. Deterministic (the same parameter values give bit-identical predictions)
// and safe to call from several threads at once.
//
// Tolerances: rtol and atol, when given, are written as the overrides solver.rtol and
// solver.atol, so that the resolved case records exactly the tolerances the simulations use.

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "identification/fit.hpp"

namespace railflex::identification {

struct CaseSimulatorSpec {
  std::filesystem::path case_file;
  std::vector<std::string> sets;             // fixed overrides "key=value"
  std::vector<std::string> parameter_names;  // case keys of the fitted parameters
  std::optional<double> rtol, atol;          // solver.rtol, solver.atol (else the case's)
};

// The case key a fitted parameter sets: NAME itself, with "wheelset.mode[N]." written as the
// table key "wheelset.mode.N." (docs/identification.md, "Modal parameters").
std::string parameter_case_key(const std::string& name);

// Checks that a fitted parameter names a numeric case key (io/case_keys.hpp, in any of its
// concrete forms: "irregularity.irr1.amplitude", "wheelset.mode[3].frequency_hz"): throws
// InputError for an unknown key or one that is not a real number (an integer, a choice, ...).
void check_parameter_key(const std::string& name);

class CaseSimulator {
 public:
  // Loads the case once with `initial` values and checks every key and observed channel:
  // throws InputError naming the key or channel (before any fitting starts). The simulation
  // ends at the last observation time.
  CaseSimulator(CaseSimulatorSpec spec, std::span<const double> initial,
                const std::vector<Observation>& observations);
  ~CaseSimulator();
  CaseSimulator(CaseSimulator&&) noexcept;

  // The channels of `observations` at their times for parameters theta. Throws what went
  // wrong: InputError (the case rejected the values), ModelError, solvers::IntegrationError.
  void simulate(std::span<const double> theta, std::vector<std::vector<double>>& predicted) const;
  // simulate() and the sensitivities dpredicted[k][i * p + j] = d predicted[k][i] / d theta_j
  // from one IDAS run (identification/case_sensitivities.hpp). false when they do not apply:
  // another integrator than IDA, or an event during the run (a contact switch, a window shift
  // of the moving track); the reason is kept (sensitivity_note()) and later calls return false
  // at once. Throws like simulate() on a failed run.
  bool simulate_with_sensitivities(std::span<const double> theta,
                                   std::vector<std::vector<double>>& predicted,
                                   std::vector<std::vector<double>>& dpredicted) const;
  std::string sensitivity_note() const;
  // simulate() as a bool: false when it threw; last_failure() then says why.
  bool operator()(std::span<const double> theta, std::vector<std::vector<double>>& predicted) const;
  // "<kind>: <message>" of the last failed operator() call (kind: fit.hpp failure_kind()).
  std::string last_failure() const;
  // A copyable handle on this object (it must outlive it) that lets simulate()'s exceptions
  // through, so that fit() counts the failures by kind.
  Simulator simulator() const;

  // The `--set` overrides for theta (tolerances, spec sets, "key=value" with 17 digits).
  std::vector<std::string> overrides(std::span<const double> theta) const;
  // The resolved case (case.resolved.toml contents) at theta.
  std::string resolved_case(std::span<const double> theta) const;
  // The tolerances the simulations use (solver.rtol, solver.atol, solver.atol_velocity with its
  // default applied).
  double rtol() const;
  double atol() const;
  double atol_velocity() const;
  double t_end() const;
  long runs() const;  // simulations so far
  const CaseSimulatorSpec& spec() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace railflex::identification
