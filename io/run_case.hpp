#pragma once
// Run case files (`railflex run <case.toml>`, cases/paper/*.toml): every table and
// key, its unit and default are listed in docs/run.md. The reader checks the whole
// case before any simulation starts: missing or mistyped keys (with their line),
// unknown keys (typos, with the probable intended key), speed <= 0, a vehicle
// longer than the track, a track too short for t_end, a modal file whose
// interface does not match the wheelset and vehicle.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/input_file.hpp"
#include "io/wheelset_file.hpp"
#include "model/contact/creep_laws.hpp"
#include "model/contact/geometry_track.hpp"
#include "model/contact/hertz.hpp"
#include "model/excitation/irregularity.hpp"
#include "model/track/track_params.hpp"
#include "model/vehicle/vehicle_params.hpp"
#include "model/wheelset/modal_data.hpp"

namespace railflex::io {

enum class TrackKind { kFiniteElement, kRigid };

struct TrackSettings {
  TrackKind kind = TrackKind::kFiniteElement;
  std::filesystem::path preset;  // the track file (cases/tracks/*.toml) or empty (inline)
  // The FE track with the case's overrides (FE, or rigid rails with an FE description).
  model::TrackParams params;
  double length = 0.0;    // m, rail length: FE (sleeper_count + 1) spacing; rigid: given
  double end_zone = 0.0;  // m, absorbing zone at each end the vehicle must stay out of
  // m, the FE end zone also on rigid rails derived from an FE description (default run.x_start)
  double start_zone = 0.0;
  int window_half_elements = 3;  // FE: rail elements each side of a contact in its node window
};

struct WheelsetSettings {
  int model = 1;           // 1 rigid, 2 umbrella, 3 bending, 4 both (paper §2.2)
  std::vector<int> modes;  // explicit 1-based mode numbers (overrides `model`), may be empty
  std::filesystem::path modal_file;  // modal JSON (railflex modes / imported), absolute, or empty
  std::filesystem::path geometry;    // the wheelset FE file [wheelset.fe] came from, or empty
  std::optional<WheelsetCase> fe;    // [wheelset.fe]: the built-in FE description, or none
  std::optional<double> damping_ratio;  // overrides every mode's damping ratio
  double fmax = 0.0;                    // Hz, modes above are dropped (0: keep all)
  bool spin = false;                    // spin perturbation DOF of each wheelset
  // Loaded when modal_file is given (and checked against the vehicle and contact geometry).
  std::optional<model::wheelset::WheelsetModalData> modal;
};

struct ContactSettings {
  std::string wheel_profile = "S1002";
  std::string rail_profile = "60E1";
  std::optional<double> rail_file_inclination;
  model::TrackGeometry geometry;  // gauge, inclination, flange back, tape offset, r0
  model::NormalContactOptions normal;
  model::CreepLaw creep = model::CreepLaw::kShe;  // Kalker + Shen-Hedrick-Elkins
  double friction = 0.3;
  double youngs_modulus = 2.1e11;  // Pa
  double poisson_ratio = 0.28;
  bool tangential = true;            // false: normal contact only (no creep forces)
  double second_point_gap = 1e-4;    // m, gap below which a candidate becomes an active point
  model::FastsimParameters fastsim;  // contact.fastsim.* (creep = "fastsim")
  model::PolachParameters polach;    // contact.polach.* (creep = "polach"); speed: run.speed
};

struct RunSettings {
  double speed = 0.0;                 // m/s, > 0
  double t_end = 0.0;                 // s
  double x_start = 0.0;               // m, track position of the vehicle centre at t = 0
  double transient = 0.0;             // s excluded from statistics
  double sample_rate = 0.0;           // Hz
  double lateral_acceleration = 0.0;  // m/s^2, uniform lateral load on every body from t = 0
  // m: the irregularities fade in (raised cosine) over this length from the leading wheel's
  // start position, so that the start is the static equilibrium on the undisturbed track.
  double fade_in = 2.0;
};

struct SolverSettings {
  std::string name = "ida";  // any name of solvers/integrator_factory.hpp
  double rtol = 1e-5;
  double atol = 1e-8;
  // Absolute tolerance of the velocity unknowns v [m/s, rad/s]; 0 = atol * 2 pi * 1 kHz
  // (the velocity of an atol-sized displacement at the top of the resolved band).
  double atol_velocity = 0.0;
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
  model::VehicleParams vehicle;
  TrackSettings track;
  WheelsetSettings wheelset;
  ContactSettings contact;
  std::shared_ptr<model::IrregularitySum> irregularity;  // sum of [irregularity.*] (may be empty)
  RunSettings run;
  SolverSettings solver;
  // The self-contained case: every override, preset and default applied (docs/run.md,
  // "Resolved case"); loading it gives this RunCase again.
  std::string resolved_toml;
  std::vector<InputFile> inputs;  // the case file, presets and data files, with their sha256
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
