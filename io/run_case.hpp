#pragma once
// Run case files (`railflex run <case.toml>`, cases/paper/*.toml). Every key, its unit, default
// and range is in the key table (io/case_keys.hpp, docs/case-keys.md). The reader fills the
// model's configuration (model::SystemConfig) directly and checks the whole case before any
// simulation starts: missing or mistyped keys (with their line), unknown keys (typos, with the
// probable intended key), values out of range, a vehicle longer than the track, a track too
// short for t_end, a modal file whose interface does not match the wheelset and vehicle.

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/input_file.hpp"
#include "io/wheelset_file.hpp"
#include "model/excitation/irregularity.hpp"
#include "model/system/system_config.hpp"
#include "model/wheelset/modal_data.hpp"

namespace railflex::io {

// The stretch of track the run uses (for the checks of the vehicle's path; rigid rails are
// unbounded in the model).
struct TrackExtent {
  double length = 0.0;    // m, rail length: FE (sleeper_count + 1) spacing; rigid: given
  double end_zone = 0.0;  // m, absorbing zone at each end the vehicle must stay out of
  // m, the FE end zone also on rigid rails derived from an FE description (default run.x_start)
  double start_zone = 0.0;
};

// Run settings outside the model (defaults: io/case_keys.cpp).
struct RunSettings {
  double t_end = 0.0;        // s
  double transient = 0.0;    // s excluded from statistics
  double sample_rate = 0.0;  // Hz
};

struct SolverSettings {
  std::string name = "ida";  // any name of solvers/integrator_factory.hpp
  double rtol = 1e-5;
  double atol = 1e-8;
  // Absolute tolerance of the velocity unknowns v [m/s, rad/s]; 0 = atol * 2 pi * 1 kHz
  // (the velocity of an atol-sized displacement at the top of the resolved band).
  double atol_velocity = 0.0;
  // Factor on the absolute tolerances of the FE track's unknowns inside its absorbing end
  // zones (positions and velocities; docs/track-window.md, "Tolerances in the end zones").
  double end_zone_atol_factor = 100.0;
  double max_step = 0.0;  // s, 0 = unlimited
  int max_order = 5;
  std::string linear_solver = "auto";  // auto | dense | klu | klu-reduced
  double step = 0.0;                   // s, fixed-step integrators (rk4, zhai, genalpha, newmark)
  double rho_inf = 0.9;                // generalized-alpha spectral radius at infinity, [0, 1]
  // Unknowns in the local error test: "differential" (q, v; the contact parameters s follow
  // from q through g = 0) or "all" (s too).
  std::string error_test = "differential";
};

struct RunCase {
  std::filesystem::path file;
  // The model's configuration as the case gives it: vehicle, track, profiles and geometry,
  // contact laws, wheelset model (with its modal data when they come from a modal file),
  // irregularities (faded in from the leading wheel's start, run.fade_in), speed and start
  // position. Only the modes of a built-in FE wheelset (wheelset_fe) are missing: they are
  // computed when the system is built (run::system_config).
  model::SystemConfig system;

  // Where parts of it came from (absolute paths, or empty).
  std::filesystem::path track_preset;       // the track file, or empty (inline tables)
  std::filesystem::path modal_file;         // wheelset.modal_file
  std::filesystem::path wheelset_geometry;  // the wheelset FE file [wheelset.fe] came from
  // [wheelset.fe]: the built-in FE description, its options set for this run (wheelset.fmax,
  // wheelset.damping_ratio), or none.
  std::optional<WheelsetCase> wheelset_fe;
  std::shared_ptr<model::IrregularitySum> irregularity;  // [irregularity.*] (may be empty)

  TrackExtent track;
  RunSettings run;
  SolverSettings solver;
  // The self-contained case: every override, preset and default applied (docs/run.md,
  // "Resolved case"); loading it gives this RunCase again.
  std::string resolved_toml;
  std::vector<InputFile> inputs;    // the case file, presets and data files, with their sha256
  std::set<std::string> keys_read;  // the keys the reader asked for (key-table notation)
};

// Loads and checks a case; `overrides` are --set "key=value"; t_end (if given) replaces
// run.t_end. Throws InputError naming the file, key and line.
RunCase load_run_case(const std::filesystem::path& path,
                      const std::vector<std::string>& overrides = {},
                      std::optional<double> t_end = std::nullopt);

// Throws InputError if the modal data's contact interface points are not on this case's
// tape circles (2 mm) or the mode selection does not fit them; `source` names the data.
void check_modal_interface(const RunCase& run_case, const model::wheelset::WheelsetModalData& modal,
                           const std::string& source);

// Integrator names a case may give as solver.name (those of solvers/integrator_factory.hpp), and
// whether one takes a fixed step (solver.step).
const std::vector<std::string>& solver_names();
bool is_solver_name(const std::string& name);
bool is_fixed_step_solver(const std::string& name);

// Half length of the vehicle between the outer wheelsets, l_c + l_t (m).
double vehicle_half_length(const model::VehicleParams& v);

}  // namespace railflex::io
