#pragma once
// Builds the coupled vehicle-track DAE of a run case (the one place where the
// driver meets model::VehicleTrackSystem, model/system/**).

#include <functional>
#include <memory>
#include <string>

#include "io/run_case.hpp"
#include "model/dae/dae_system.hpp"
#include "model/system/system_config.hpp"
#include "run/run_driver.hpp"
#include "solvers/integrator.hpp"

namespace railflex::run {

// The case's model configuration (io::RunCase::system, filled by the reader); for a flexible
// wheelset given by its FE description, with the modes of the built-in FE (their interface
// checked against the case).
model::SystemConfig system_config(const io::RunCase& run_case);

// The coupled system of the case (model::VehicleTrackSystem); ModelError when not built in.
std::unique_ptr<model::DaeSystem> make_system(const io::RunCase& run_case);

// The system an integrator runs on: `system` itself, or, when the integrator (by factory name)
// needs the explicit form or the second-order layout y = [q, v, s] and the system lacks them, the
// system wrapped in solvers::SemiExplicitSystem (nested contact-point solve; num_positions from
// VehicleTrackSystem::num_q()). docs/solver-comparison.md, "Coupled cases".
std::unique_ptr<model::DaeSystem> for_integrator(std::unique_ptr<model::DaeSystem> system,
                                                 const std::string& solver);

// A factory of fresh coupled systems of the case for a given integrator name: the expensive part
// (profiles, wheelset FE modes) is done once, here; each call builds the system (assembly and
// static equilibrium) and wraps it as for_integrator() does. ModelError when not built in.
using SystemMaker = std::function<std::unique_ptr<model::DaeSystem>(const std::string& solver)>;
SystemMaker system_maker(const io::RunCase& run_case);

// The driver's options of `railflex run` for the case on `system` (its initial time): end time,
// sampling, transient, solver name, resolved case, inputs and the spectrum channels; out_dir as
// given. Progress, stop and sample hooks are left to the caller.
DriverOptions driver_options(const io::RunCase& run_case, const model::DaeSystem& system,
                             const std::filesystem::path& out_dir);

// Integrator options from the case's [solver] table.
solvers::IntegratorOptions integrator_options(const io::SolverSettings& solver);
// Same, with per-unknown absolute tolerances for the coupled model: atol on q and s,
// solver.atol_velocity on v.
solvers::IntegratorOptions integrator_options(const io::SolverSettings& solver,
                                              const model::DaeSystem& system);

}  // namespace railflex::run
