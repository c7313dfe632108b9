#include "identification/case_simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <regex>

#include "identification/case_sensitivities.hpp"
#include "io/case_file.hpp"
#include "io/case_keys.hpp"
#include "io/run_case.hpp"
#include "model/common/errors.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "run/system_factory.hpp"
#include "solvers/ida_sensitivity.hpp"
#include "solvers/integrator_factory.hpp"

namespace railflex::identification {

std::string parameter_case_key(const std::string& name) {
  static const std::regex mode_index(R"(^wheelset\.mode\[(\d+)\]\.)");
  return std::regex_replace(name, mode_index, "wheelset.mode.$1.");
}

void check_parameter_key(const std::string& name) {
  const std::string key = parameter_case_key(name);
  const std::string notation = io::CaseFile().table_key(key);  // "<name>", "[]" forms
  const io::CaseKey* k = io::find_case_key(notation);
  if (!k)
    throw InputError(fmt::format(
        "--param {}: unknown case key (the keys are listed in docs/case-keys.md, `railflex keys`)",
        name));
  if (k->kind != io::KeyKind::kNumber)
    throw InputError(
        fmt::format("--param {}: the case key {} is not a real number ({}), it cannot be fitted",
                    name, notation, io::expected_form(*k)));
}

struct CaseSimulator::Impl {
  CaseSimulatorSpec spec;
  std::vector<Observation> observations;
  std::vector<double> times;  // sorted union of the observation times
  // For observation k, sample i: index in `times`.
  std::vector<std::vector<std::size_t>> slot;
  double t_end = 0.0;
  double rtol = 0.0, atol = 0.0, atol_velocity = 0.0;
  // The wheelset modes of the built-in FE, computed once when no fitted parameter changes the
  // wheelset FE (they depend on wheelset.fe.* and wheelset.fmax only).
  std::optional<model::wheelset::WheelsetModalData> modes;
  mutable std::atomic<long> runs{0};
  mutable std::atomic<bool> sensitivities_off{false};
  mutable std::string sensitivity_note;  // under failure_mutex
  mutable std::mutex failure_mutex;
  mutable std::string last_failure;

  std::vector<std::string> overrides(std::span<const double> theta) const {
    // The run's statistics window plays no part in a fit (and may exceed the fitted span).
    std::vector<std::string> sets{"run.transient=0"};
    if (spec.rtol) sets.push_back(fmt::format("solver.rtol={:.17g}", *spec.rtol));
    if (spec.atol) sets.push_back(fmt::format("solver.atol={:.17g}", *spec.atol));
    sets.insert(sets.end(), spec.sets.begin(), spec.sets.end());
    for (std::size_t j = 0; j < theta.size(); ++j)
      sets.push_back(
          fmt::format("{}={:.17g}", parameter_case_key(spec.parameter_names[j]), theta[j]));
    return sets;
  }

  io::RunCase load(std::span<const double> theta) const {
    return io::load_run_case(spec.case_file, overrides(theta), t_end);
  }

  model::SystemConfig config(const io::RunCase& c) const {
    if (modes && c.system.wheelset.model != model::WheelsetModel::kRigid &&
        !c.system.wheelset.modal) {
      model::SystemConfig s = c.system;
      s.wheelset.modal = *modes;
      return s;
    }
    return run::system_config(c);
  }

  // Column of each observed channel among the system's outputs ("name [unit]").
  std::vector<std::size_t> columns(const std::vector<std::string>& names) const {
    std::vector<std::size_t> column(observations.size());
    for (std::size_t k = 0; k < observations.size(); ++k) {
      const auto& ch = observations[k].channel;
      const auto it = std::find_if(names.begin(), names.end(), [&](const std::string& n) {
        return n == ch || n.rfind(ch + " [", 0) == 0;
      });
      if (it == names.end())
        throw InputError(fmt::format(
            "{}: the case has no output channel \"{}\" (channels are listed in docs/channels.md)",
            spec.case_file.string(), ch));
      column[k] = static_cast<std::size_t>(it - names.begin());
    }
    return column;
  }

  // Runs the case; fills predicted[k][i]. Throws on model/solver failure.
  void simulate(const io::RunCase& c, std::vector<std::vector<double>>& predicted) const {
    ++runs;
    auto system =
        run::for_integrator(std::make_unique<model::VehicleTrackSystem>(config(c)), c.solver.name);
    auto integrator =
        solvers::make_integrator(c.solver.name, run::integrator_options(c.solver, *system));
    const auto names = system->output_names();
    const auto column = columns(names);
    std::vector<std::vector<double>> sampled(times.size());
    std::vector<double> out(names.size());
    std::size_t next = 0;
    solvers::SolveRequest req;
    req.t_end = t_end;
    req.output_times = times;
    req.observer = [&](double t, std::span<const double> y, std::span<const double> yp) {
      system->outputs(t, y, yp, out);
      auto& row = sampled[next++];
      row.resize(observations.size());
      for (std::size_t k = 0; k < observations.size(); ++k) row[k] = out[column[k]];
      return true;
    };
    integrator->solve(*system, req);
    if (next != times.size()) throw ModelError("the simulation stopped before the last sample");
    unpack(sampled, 1, predicted);
  }

  // sampled[time][k * width + w] -> out[k][i * width + w] for observation k's samples i.
  void unpack(const std::vector<std::vector<double>>& sampled, std::size_t width,
              std::vector<std::vector<double>>& out) const {
    out.resize(observations.size());
    for (std::size_t k = 0; k < observations.size(); ++k) {
      out[k].resize(slot[k].size() * width);
      for (std::size_t i = 0; i < slot[k].size(); ++i)
        for (std::size_t w = 0; w < width; ++w)
          out[k][i * width + w] = sampled[slot[k][i]][k * width + w];
    }
  }

  // One IDAS run with the forward sensitivities of every fitted parameter.
  void simulate_sensitivities(std::span<const double> theta, std::vector<std::vector<double>>& y,
                              std::vector<std::vector<double>>& dy) const {
    const auto c = load(theta);
    if (c.solver.name != "ida")
      throw solvers::SensitivityUnavailable("forward sensitivities need solver.name = \"ida\"");
    ++runs;
    const std::size_t p = theta.size();
    std::vector<std::unique_ptr<model::VehicleTrackSystem>> perturbed;
    std::vector<double> h, scale;
    std::vector<std::vector<double>> s0;
    std::vector<double> tp(theta.begin(), theta.end());
    const auto static_at = [&](double value, std::size_t j) {
      tp[j] = value;
      const model::VehicleTrackSystem sys(config(load(tp)));
      tp[j] = theta[j];
      return std::vector<double>(sys.static_state().begin(), sys.static_state().end());
    };
    for (std::size_t j = 0; j < p; ++j) {
      const double s = std::abs(theta[j]) > 0 ? std::abs(theta[j]) : 1.0;
      scale.push_back(s);
      h.push_back(1e-6 * s);  // case_sensitivities.hpp: the steps and their errors
      tp[j] = theta[j] + h.back();
      perturbed.push_back(std::make_unique<model::VehicleTrackSystem>(config(load(tp))));
      tp[j] = theta[j];
      const double h0 = 1e-4 * s;
      auto plus = static_at(theta[j] + h0, j);
      const auto minus = static_at(theta[j] - h0, j);
      for (std::size_t i = 0; i < plus.size(); ++i) plus[i] = (plus[i] - minus[i]) / (2 * h0);
      s0.push_back(std::move(plus));
    }
    CaseParametricDae dae(std::make_unique<model::VehicleTrackSystem>(config(c)),
                          std::move(perturbed), h, std::move(s0), scale);
    auto& system = dae.system();
    const auto options = run::integrator_options(c.solver, system);
    const auto names = system.output_names();
    const auto column = columns(names);
    const std::size_t n = system.size(), m = observations.size();
    // Magnitude floors of the unknowns for the output differences: atol / rtol.
    std::vector<double> floor(n, options.atol / options.rtol);
    for (std::size_t i = 0; i < options.atol_vector.size(); ++i)
      floor[i] = options.atol_vector[i] / options.rtol;
    std::vector<std::vector<double>> sampled(times.size()), dsampled(times.size());
    std::vector<double> out(names.size()), dout(names.size());
    std::size_t next = 0;
    solvers::SensitivityRequest req;
    req.t_end = t_end;
    req.output_times = times;
    req.observer = [&](double t, std::span<const double> yv, std::span<const double> ypv,
                       std::span<const std::span<const double>> sv,
                       std::span<const std::span<const double>> spv) {
      system.outputs(t, yv, ypv, out);
      auto& row = sampled[next];
      auto& drow = dsampled[next++];
      row.resize(m);
      drow.resize(m * p);
      for (std::size_t k = 0; k < m; ++k) row[k] = out[column[k]];
      for (std::size_t j = 0; j < p; ++j) {
        dae.output_sensitivity(j, t, yv, ypv, sv[j], spv[j], out, floor, dout);
        for (std::size_t k = 0; k < m; ++k) drow[k * p + j] = dout[column[k]];
      }
      return true;
    };
    solvers::solve_with_sensitivities(dae, req, options);
    if (next != times.size()) throw ModelError("the simulation stopped before the last sample");
    unpack(sampled, 1, y);
    unpack(dsampled, p, dy);
  }
};

namespace {
bool changes_wheelset_fe(const std::string& key) {
  return key.rfind("wheelset.fe", 0) == 0 || key == "wheelset.fmax" || key == "wheelset.geometry" ||
         key == "wheelset.model" || key.rfind("vehicle.wheelset", 0) == 0 ||
         key.rfind("contact.", 0) == 0;
}
}  // namespace

CaseSimulator::CaseSimulator(CaseSimulatorSpec spec, std::span<const double> initial,
                             const std::vector<Observation>& observations)
    : impl_(new Impl) {
  auto& d = *impl_;
  d.spec = std::move(spec);
  d.observations = observations;
  if (initial.size() != d.spec.parameter_names.size())
    throw std::invalid_argument("CaseSimulator: one initial value per parameter name");
  for (const auto& o : observations) d.times.insert(d.times.end(), o.times.begin(), o.times.end());
  std::sort(d.times.begin(), d.times.end());
  d.times.erase(std::unique(d.times.begin(), d.times.end()), d.times.end());
  if (d.times.empty()) throw std::invalid_argument("CaseSimulator: no observation times");
  for (const auto& o : observations) {
    auto& s = d.slot.emplace_back();
    for (double t : o.times)
      s.push_back(static_cast<std::size_t>(std::lower_bound(d.times.begin(), d.times.end(), t) -
                                           d.times.begin()));
  }
  d.t_end = d.times.back();
  if (!(d.times.front() > 0.0))
    throw InputError(
        fmt::format("observation times must be > 0 (the start, t = 0, is the static "
                    "equilibrium); the first is {}",
                    d.times.front()));
  // Check the keys (InputError from the case loader) and the channels once, before any fit.
  const auto c = d.load(initial);
  d.rtol = c.solver.rtol;
  d.atol = c.solver.atol;
  d.atol_velocity =
      c.solver.atol_velocity > 0.0 ? c.solver.atol_velocity : c.solver.atol * 2.0 * M_PI * 1000.0;
  const bool cache = std::none_of(d.spec.parameter_names.begin(), d.spec.parameter_names.end(),
                                  [](const std::string& n) { return changes_wheelset_fe(n); });
  const auto config = run::system_config(c);
  if (cache && config.wheelset.model != model::WheelsetModel::kRigid && !c.system.wheelset.modal)
    d.modes = config.wheelset.modal;
  d.columns(model::VehicleTrackSystem(config).output_names());
}

CaseSimulator::~CaseSimulator() = default;
CaseSimulator::CaseSimulator(CaseSimulator&&) noexcept = default;

void CaseSimulator::simulate(std::span<const double> theta,
                             std::vector<std::vector<double>>& predicted) const {
  impl_->simulate(impl_->load(theta), predicted);
}

bool CaseSimulator::operator()(std::span<const double> theta,
                               std::vector<std::vector<double>>& predicted) const {
  try {
    simulate(theta, predicted);
    return true;
  } catch (const std::exception& e) {
    // Rejected values (InputError) or a failed run (ModelError, IntegrationError).
    const std::lock_guard lock(impl_->failure_mutex);
    impl_->last_failure = failure_kind(std::current_exception()) + ": " + e.what();
    return false;
  }
}

bool CaseSimulator::simulate_with_sensitivities(
    std::span<const double> theta, std::vector<std::vector<double>>& predicted,
    std::vector<std::vector<double>>& dpredicted) const {
  if (impl_->sensitivities_off) return false;
  try {
    impl_->simulate_sensitivities(theta, predicted, dpredicted);
    return true;
  } catch (const solvers::SensitivityUnavailable& e) {
    impl_->sensitivities_off = true;
    const std::lock_guard lock(impl_->failure_mutex);
    impl_->sensitivity_note = e.what();
    return false;
  }
}

std::string CaseSimulator::sensitivity_note() const {
  const std::lock_guard lock(impl_->failure_mutex);
  return impl_->sensitivity_note;
}

std::string CaseSimulator::last_failure() const {
  const std::lock_guard lock(impl_->failure_mutex);
  return impl_->last_failure;
}

Simulator CaseSimulator::simulator() const {
  return [this](std::span<const double> theta, std::vector<std::vector<double>>& out) {
    simulate(theta, out);
    return true;
  };
}

std::vector<std::string> CaseSimulator::overrides(std::span<const double> theta) const {
  return impl_->overrides(theta);
}

std::string CaseSimulator::resolved_case(std::span<const double> theta) const {
  return impl_->load(theta).resolved_toml;
}
double CaseSimulator::rtol() const { return impl_->rtol; }
double CaseSimulator::atol() const { return impl_->atol; }
double CaseSimulator::atol_velocity() const { return impl_->atol_velocity; }
double CaseSimulator::t_end() const { return impl_->t_end; }
long CaseSimulator::runs() const { return impl_->runs; }
const CaseSimulatorSpec& CaseSimulator::spec() const { return impl_->spec; }

}  // namespace railflex::identification
