#pragma once
// Plain, model-side configuration of the coupled vehicle-track system (VehicleTrackSystem,
// model/system/vehicle_track_system.hpp). SI units throughout. Filled by io/ (the case-file
// reader of `railflex run`) or directly by tests; the model never reads files.
// docs/coupled-model.md describes every field and its default.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/contact/creep_laws.hpp"
#include "model/contact/geometry_track.hpp"
#include "model/contact/hertz.hpp"
#include "model/profiles/profile.hpp"
#include "model/track/track_params.hpp"
#include "model/vehicle/vehicle_params.hpp"
#include "model/wheelset/modal_data.hpp"

namespace railflex::model {

class Irregularity;

// Which wheelset model (paper, Zhong et al. 2016, Table 2): I rigid, II umbrella modes only,
// III bending modes only, IV both; kExplicit = the modes listed in WheelsetConfig::modes.
enum class WheelsetModel { kRigid = 1, kUmbrella = 2, kBending = 3, kFull = 4, kExplicit = 5 };

struct WheelsetConfig {
  WheelsetModel model = WheelsetModel::kRigid;
  // Modal data (built-in FE or imported); required unless model == kRigid. The same data
  // serve all four wheelsets.
  std::optional<wheelset::WheelsetModalData> modal;
  // kExplicit: indices into modal->modes (0-based).
  std::vector<int> modes;
  // Modal damping ratio zeta applied to every retained mode; < 0 keeps each mode's
  // own damping_ratio from the modal data.
  double damping_ratio = -1.0;
  // Upper bound of the selected modes' frequencies [Hz] (modes above are dropped); <= 0: none.
  // From a case: wheelset.fmax, the cut-off that the built-in FE's solve also uses.
  double max_frequency_hz = 0.0;
  // Per-mode overrides of the modal data (a case's [wheelset.mode.N] tables, N 1-based): the
  // mode's frequency (its modal stiffness m omega^2 scaled by (f / f_0)^2; the shape and the
  // modal mass stay) and its damping ratio (before damping_ratio, which applies to the others).
  struct ModeOverride {
    int mode = 0;  // index into modal->modes (0-based)
    std::optional<double> frequency_hz, damping_ratio;
  };
  std::vector<ModeOverride> mode_overrides;
};

enum class TrackKind { kRigid, kFlexible };

// The FE track fixed in space (it must hold the whole run) or a window that travels with the
// vehicle (docs/track.md, "Moving window").
enum class TrackWindow { kFixed, kMoving };

struct TrackConfig {
  TrackKind kind = TrackKind::kRigid;
  TrackParams params;  // kFlexible only (FE ballasted track, model/track)
  // Half width, in rail elements, of each contact's rail-node window (Jacobian pattern).
  int window_half_elements = 3;
  // Moving window: the FE track is params with as many sleepers as the window needs (its
  // sleeper_count is not used): the end zones, then `window_behind` of track behind the rear
  // wheelset, the vehicle, `window_ahead` ahead of the leading wheelset and the travel of one
  // shift. Whenever the vehicle has advanced `window_shift_bays` sleeper bays, the track state
  // moves back by as many bays (the bays left behind are dropped, new bays ahead start from
  // the undisturbed track); sleepers, irregularities and outputs keep absolute coordinates.
  // (A case file defaults to the moving window, io/case_keys.cpp; a configuration built in
  // code keeps the fixed track unless it asks.) Defaults from the measurements of
  // docs/track.md, "Moving window".
  TrackWindow window = TrackWindow::kFixed;
  int window_shift_bays = 2;
  double window_ahead = 5.0;   // m
  double window_behind = 5.0;  // m
  // Length of the window's absorbing end zones (params.ends.length is the fixed track's) [m].
  double window_end_zone = 5.0;
};

struct ContactConfig {
  NormalContactOptions normal;          // Hertz (default) / Zhai; optional Hunt-Crossley
  CreepLaw creep_law = CreepLaw::kShe;  // Kalker linear + Shen-Hedrick-Elkins saturation
  FastsimParameters fastsim;
  PolachParameters polach;
  double friction = 0.3;           // mu [-], > 0 (no friction: tangential = false)
  bool tangential = true;          // false: normal contact only, no creep forces (energy checks)
  double youngs_modulus = 2.1e11;  // wheel and rail steel [Pa]
  double poisson_ratio = 0.28;     // [-]
  // Second contact points (docs/coupled-model.md, "Contact events"): a candidate point
  // becomes the wheel's second active point when its normal gap falls below this (h_on) and
  // leaves when its gap rises above twice this (h_off) [m]; > 0.
  double second_point_gap = 1e-4;
  // FE track: half-length [m] of the line load by which a wheel loads its rail,
  // 3/(4a) (1 - s^2/a^2) (the elliptic Hertz pressure integrated across the patch; Johnson
  // 1985 sec. 4.2; TrackModel::rail_point, docs/track.md "Load patch"); >= 0, at most 0.45
  // rail elements are used. CHOSEN 5 mm, about the longitudinal semi-axis of the paper
  // cases' 68.7 kN wheel on S1002/60E1 (5.8 mm, `railflex patch --preset crh`).
  double rail_load_patch = 0.005;
  // FE track: half-length [m] over which the torque M_x of a wheel's rail load is spread, with
  // the same Hertz weight and the double-averaged compliance (TrackModel::set_torque_patch,
  // docs/track.md "Torque patch"); values below rail_load_patch mean the load patch. CHOSEN
  // 20 mm: it smooths the torque's nodal loads as a wheel crosses a rail node (Model IV sleeper
  // case: 20 % less CPU time), while the warping rail's twist varies on its warping length
  // 1/lambda = 0.15 m and on torsional wavelengths >= 0.66 m up to 2 kHz, which the patch's
  // weight filters by (k a)^2/10 <= 0.4 %.
  double rail_torque_patch = 0.02;
  // Jacobian pattern of a frozen extra point: true reserves its full block (window coupling
  // included), so a switch never changes the pattern; false reserves only its diagonal and a
  // switch rebuilds the pattern (pattern_revision() + 1). Measured on the 60-sleeper FE
  // flange case (docs/coupled-model.md): false shrinks the pattern by 16 % and the LU
  // factors by 5 % at no measurable speed-up, and the extra symbolic analyses change KLU's
  // pivoting, which the identification twin test (tests/cli/identify_test.cpp) sees as
  // 74 instead of 34 simulations; hence true by default.
  bool reserve_frozen_points = true;
};

struct SystemConfig {
  VehicleParams vehicle;
  bool wheelset_spin = false;  // add the spin perturbation DOF to each wheelset

  TrackConfig track;
  WheelsetConfig wheelset;

  // Profiles and their placement.
  WheelProfile wheel_profile;
  RailProfile rail_profile;
  TrackGeometry geometry;

  ContactConfig contact;

  // Sum of all irregularities (may be null: none). Shared so that the case reader can keep it.
  std::shared_ptr<const Irregularity> irregularity;

  // Uniform lateral acceleration load [m/s^2]: every body gets the constant force m a_y on
  // its lateral DOF (+y right) from t = 0 on, e.g. a cant-deficiency or wind load; it is not
  // part of the static equilibrium (under gravity only); 0 = none.
  double lateral_acceleration = 0.0;

  double speed = 0.0;  // V > 0 [m/s]
  // Track x of the vehicle centre at t = 0 [m]; wheelset k sits at start_position + its
  // offset (ws1 leads, +x). On the FE track the wheels must stay on the rail until t_end.
  double start_position = 0.0;

  std::string name;  // for output
};

// Throws InputError naming the field (dotted key) on an inconsistent configuration, e.g.
// speed <= 0, a wheelbase longer than the FE track, a modal file whose interface does not
// match the wheelset geometry, an explicit mode index out of range.
void validate(const SystemConfig& config);

}  // namespace railflex::model
