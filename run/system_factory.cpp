#include "run/system_factory.hpp"

#include <fmt/format.h>

#include <cmath>

#include "model/common/errors.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "model/wheelset/modes.hpp"
#include "solvers/integrator_factory.hpp"
#include "solvers/semi_explicit_system.hpp"

namespace railflex::run {

model::SystemConfig system_config(const io::RunCase& c) {
  model::SystemConfig s = c.system;
  // A flexible wheelset described by its FE: the modes of the built-in axisymmetric FE
  // (docs/flexible-wheelset.md), options as the case set them (wheelset.fmax, damping_ratio).
  if (s.wheelset.model != model::WheelsetModel::kRigid && !s.wheelset.modal) {
    const auto& fe = *c.wheelset_fe;
    s.wheelset.modal =
        model::wheelset::compute_wheelset_modes(fe.geometry, fe.material, fe.options).data;
    io::check_modal_interface(c, *s.wheelset.modal,
                              c.wheelset_geometry.empty()
                                  ? std::string("[wheelset.fe]")
                                  : "[wheelset.fe] from " + c.wheelset_geometry.string());
  }
  return s;
}

std::unique_ptr<model::DaeSystem> make_system(const io::RunCase& c) {
  return std::make_unique<model::VehicleTrackSystem>(system_config(c));
}

SystemMaker system_maker(const io::RunCase& c) {
  auto config = std::make_shared<const model::SystemConfig>(system_config(c));
  return [config](const std::string& solver) {
    return for_integrator(std::make_unique<model::VehicleTrackSystem>(*config), solver);
  };
}

std::unique_ptr<model::DaeSystem> for_integrator(std::unique_ptr<model::DaeSystem> system,
                                                 const std::string& solver) {
  const auto traits = solvers::make_integrator(solver)->traits();
  const bool explicit_missing = traits.needs_explicit_form && !system->has_explicit_form();
  const bool layout_missing = traits.needs_second_order && !system->second_order_methods_apply();
  if (!explicit_missing && !layout_missing) return system;
  solvers::SemiExplicitSystem::Options o;
  o.num_positions = system->second_order_positions();
  return std::make_unique<solvers::SemiExplicitSystem>(std::move(system), o);
}

DriverOptions driver_options(const io::RunCase& c, const model::DaeSystem& system,
                             const std::filesystem::path& out_dir) {
  DriverOptions d;
  d.out_dir = out_dir;
  d.t_end = system.initial_time() + c.run.t_end;
  d.sample_rate = c.run.sample_rate;
  d.transient = c.run.transient;
  d.solver_name = c.solver.name;
  d.resolved_case_toml = c.resolved_toml;
  d.inputs = c.inputs;
  d.spectrum_channels = {"w1l_normal_force", "w1l_vertical_force", "w1l_lateral_force"};
  return d;
}

solvers::IntegratorOptions integrator_options(const io::SolverSettings& s,
                                              const model::DaeSystem& system) {
  solvers::IntegratorOptions o = integrator_options(s);
  // Per-unknown absolute tolerances on the layout y = [q, v, s]: atol on q and s,
  // solver.atol_velocity on v (default: the velocity of an atol-sized displacement at 1 kHz).
  const std::size_t m = system.second_order_positions();
  if (m > 0) {
    const double atol_v = s.atol_velocity > 0.0 ? s.atol_velocity : s.atol * 2.0 * M_PI * 1000.0;
    o.atol_vector.assign(system.size(), s.atol);
    for (std::size_t i = m; i < 2 * m; ++i) o.atol_vector[i] = atol_v;
    // The FE track's absorbing end zones: looser, so that the error test does not follow the
    // zones' own transients (a window shift moves the graded dashpots under moving rail).
    if (const auto* vts = dynamic_cast<const model::VehicleTrackSystem*>(&system))
      for (const int i : vts->end_zone_positions()) {
        const auto k = static_cast<std::size_t>(i);
        o.atol_vector[k] *= s.end_zone_atol_factor, o.atol_vector[m + k] *= s.end_zone_atol_factor;
      }
  }
  return o;
}

solvers::IntegratorOptions integrator_options(const io::SolverSettings& s) {
  solvers::IntegratorOptions o;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_step = s.max_step;
  o.max_order = s.max_order;
  o.fixed_step = s.step;
  o.rho_inf = s.rho_inf;
  o.error_control = s.error_test == "all" ? solvers::ErrorControl::ExcludeIndex2
                                          : solvers::ErrorControl::ExcludeAlgebraic;
  o.linear_solver = s.linear_solver == "dense"         ? solvers::LinearSolverKind::Dense
                    : s.linear_solver == "klu"         ? solvers::LinearSolverKind::Klu
                    : s.linear_solver == "klu-reduced" ? solvers::LinearSolverKind::KluReduced
                                                       : solvers::LinearSolverKind::Auto;
  return o;
}

}  // namespace railflex::run
