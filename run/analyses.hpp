#pragma once
// The computations behind `railflex modes`, `railflex contact` and `railflex receptance`, from
// their inputs to their tables, shared by the CLI (cli/cmd_*.cpp, which prints and writes them)
// and the Python module (python/, which returns them as arrays). Bad input throws InputError
// with the CLI's message (the option names are the CLI's).

#include <complex>
#include <filesystem>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/wheelset_file.hpp"
#include "model/contact/geometry_conicity.hpp"
#include "model/contact/geometry_track.hpp"
#include "model/track/track_params.hpp"
#include "model/wheelset/modes.hpp"

namespace railflex::run {

// --- railflex modes (docs/flexible-wheelset.md) --------------------------------------------------

struct WheelsetModesRun {
  io::WheelsetCase wheelset;  // the file as read, with fmax and harmonics applied
  model::wheelset::WheelsetModes modes;
  double seconds = 0.0;  // wall time of the modal solve
};

// Free-free modes of the wheelset file (overrides: "key=value" as its --set); fmax in
// (0, 20000] Hz replaces the file's modes.fmax_hz (0: the file's), non-empty harmonics (0..20)
// replace the file's. progress (non-null): a line saying what is solved, before the solve.
WheelsetModesRun wheelset_modes(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides = {}, double fmax = 0.0,
                                const std::vector<int>& harmonics = {},
                                std::ostream* progress = nullptr);

// --- railflex contact (docs/contact-geometry.md) -------------------------------------------------

// Track and wheelset geometry: a preset file (empty: none) under explicit values.
struct GeometrySpec {
  std::filesystem::path preset;
  std::optional<double> gauge, inclination, flange_back, tape_offset, r0;  // unset: preset/default
  double gap_tolerance = 1e-5;  // m, contacts within this gap of the touching one are counted
};
// The preset, then the explicit values, on the European defaults (model::TrackGeometry); checked.
model::TrackGeometry resolve_geometry(const GeometrySpec& spec);
// A --preset value: "european" and "crh" are cases_dir/geometry/<name>.toml, else an existing file.
std::filesystem::path geometry_preset_path(const std::string& preset,
                                           const std::filesystem::path& cases_dir);

struct ContactSweepSpec {
  GeometrySpec geometry;
  std::string wheel = "S1002", rail = "60E1";  // names or profile files (io/profile_files.hpp)
  std::optional<double> rail_file_inclination;
  double y_from = -0.010, y_to = 0.010, y_step = 0.0005;  // m
  double yaw_per_y = 0.0;                                 // rad/m, yaw = K y
  double amplitude = 0.003;  // m, of the EN 15302 equivalent conicity in the summary
};

struct ContactSweep {
  std::string wheel_name, rail_name;
  model::TrackGeometry track;
  std::vector<std::string> columns;                   // contact_sweep_columns()
  std::vector<std::vector<double>> rows;              // one per lateral shift, one value per column
  double dr_min = 0.0, dr_max = 0.0;                  // m
  std::optional<model::EquivalentConicity> conicity;  // EN 15302 at the amplitude ...
  std::string conicity_error;                         // ... or why it was not computed
  // First y > 0 with a right contact angle > 1 rad (flange contact), NaN: none.
  double flange_contact_y = std::numeric_limits<double>::quiet_NaN();
  int rows_with_two_contacts = 0;
  // Lateral shifts (m, between two rows) where the contact point jumps more than 2 mm on the wheel.
  std::vector<double> jumps_left, jumps_right;
};

// Quasi-static contact of a rigid wheelset over the lateral shifts.
ContactSweep contact_sweep(const ContactSweepSpec& spec);

// --- railflex receptance (docs/track.md) ---------------------------------------------------------

struct ReceptanceSpec {
  std::filesystem::path track;         // track file
  std::vector<std::string> overrides;  // "key=value" of the track file
  std::string at = "midspan";          // midspan (central bay) | sleeper (central sleeper)
  std::string dir = "vertical";        // vertical | lateral
  std::string rail = "left";           // left | right
  double f_from = 10.0, f_to = 3000.0, f_step = 2.0;  // Hz
  std::ostream* progress = nullptr;  // non-null: a progress line (frequencies done of all)
};

struct Receptance {
  model::TrackParams params;
  double x = 0.0;                           // m, where the force acts and the response is taken
  int dofs = 0;                             // of the track model
  std::vector<double> f;                    // Hz
  std::vector<std::complex<double>> alpha;  // m/N, u(x) / F
};

// (K - w^2 M + i w C) u = F at each frequency, alpha = u(x) / F.
Receptance track_receptance(const ReceptanceSpec& spec);

}  // namespace railflex::run
