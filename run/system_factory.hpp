#pragma once
// Builds the coupled vehicle-track DAE of a run case (the one place where the
// driver meets model::VehicleTrackSystem, issue 7, model/system/**).

#include <memory>

#include "io/run_case.hpp"
#include "model/dae/dae_system.hpp"
#if __has_include("model/system/system_config.hpp")
#include "model/system/system_config.hpp"
#define RAILFLEX_HAVE_COUPLED_SYSTEM 1
#endif
#include "solvers/integrator.hpp"

namespace railflex::run {

// Whether model::VehicleTrackSystem (model/system/**, merged from branch `system`) is built in.
bool coupled_system_available();

// io::RunCase -> model::SystemConfig: loads the profiles and, for a flexible wheelset given
// by its FE file, computes the modes (and checks their interface against the case).
#ifdef RAILFLEX_HAVE_COUPLED_SYSTEM
model::SystemConfig system_config(const io::RunCase& run_case);
#endif

// The coupled system of the case (model::VehicleTrackSystem); ModelError when not built in.
std::unique_ptr<model::DaeSystem> make_system(const io::RunCase& run_case);

// Units of the system's channels (VehicleTrackSystem::output_units()), or empty.
std::vector<std::string> channel_units(const model::DaeSystem& system);

// Integrator options from the case's [solver] table.
solvers::IntegratorOptions integrator_options(const io::SolverSettings& solver);
// Same, with per-unknown absolute tolerances for the coupled model: atol on q and s,
// solver.atol_velocity on v.
solvers::IntegratorOptions integrator_options(const io::SolverSettings& solver,
                                              const model::DaeSystem& system);

}  // namespace railflex::run
