#include "io/run_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/case_file.hpp"
#include "io/case_keys.hpp"
#include "io/excitation_file.hpp"
#include "io/irregularity_file.hpp"
#include "io/modal_file.hpp"
#include "io/profile_files.hpp"
#include "io/track_file.hpp"
#include "io/vehicle_file.hpp"
#include "io/wheelset_file.hpp"
#include "model/common/errors.hpp"
#include "model/wheelset/rigid_body_check.hpp"

namespace railflex::io {
namespace fs = std::filesystem;

const std::vector<std::string>& solver_names() {
  // The choices of solver.name (io/case_keys.cpp): the names of solvers/integrator_factory.hpp
  // (io does not link solvers; a test checks that the two lists agree).
  return case_key("solver.name").choices;
}

bool is_solver_name(const std::string& name) {
  const auto& n = solver_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

bool is_fixed_step_solver(const std::string& name) {
  return name == "rk4" || name == "zhai" || name == "genalpha" || name == "newmark";
}

double vehicle_half_length(const model::VehicleParams& v) {
  return v.semi_bogie_centres + v.semi_wheelbase;
}

namespace {

// Keys, units, defaults and ranges: io/case_keys.cpp; what follows reads them and checks what
// involves several keys.

fs::path resolve(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : base / path;
}

// Loads the preset file named by `key` of table `t` (relative to base), removes the reference and
// merges the file into the table `into` (the case's keys win), naming it above the table.
fs::path expand_preset(CaseFile& file, const CaseTable& t, std::string_view key,
                       const std::string& into, const fs::path& base, const std::string& role) {
  const fs::path path = resolve(base, t.get<std::string>(key));
  if (!fs::exists(path))
    throw InputError(fmt::format("{}: {}: {} '{}' not found", t.where(key), t.full_key(key), role,
                                 path.string()));
  CaseFile preset = CaseFile::load(path);
  const InputFile& in = file.record_input(role, path);
  file.erase(t.full_key(key));
  file.merge(into, std::move(preset), "",
             fmt::format("{}: keys the case does not set are from {}\n  {}\n  (sha256 {})", into,
                         role, in.path.string(), in.sha256));
  return in.path;
}

// track.kind = "rigid" with an FE description (a preset or inline tables): the FE track is still
// read and checked, gives the default rigid length and start zone, and stays in the resolved
// case, so switching the kind is one --set either way (docs/run.md, "Switching track.kind").
void read_track(CaseFile& file, const fs::path& base, RunCase& c) {
  const CaseTable t = file.ensure_table("track");
  model::TrackConfig& tr = c.system.track;
  TrackExtent& ext = c.track;
  tr.kind = t.get<std::string>("kind") == "rigid" ? model::TrackKind::kRigid
                                                  : model::TrackKind::kFlexible;
  const bool has_fe = t.has("preset") || t.has("rail");
  for (const char* k : {"window_half_elements", "window", "window_shift_bays", "window_ahead",
                        "window_behind", "window_end_zone"})
    t.allow(k);  // read for the FE track only
  if (tr.kind == model::TrackKind::kRigid && !has_fe) {
    ext.length = t.get<double>("length");
    ext.end_zone = ext.start_zone = 0.0;
    return;
  }
  fs::path section_base = base;
  if (t.has("preset")) {
    c.track_preset = expand_preset(file, t, "preset", "track", base, "track preset");
    section_base = c.track_preset.parent_path();  // rail.section is relative to the track file
  } else if (!has_fe) {
    throw InputError(fmt::format(
        "{}: track.kind = \"fe\" needs track.preset (a track file, cases/tracks/*.toml) or the "
        "track tables inline ([track.rail], [track.sleeper], [track.pad], ...; docs/track.md)",
        t.where()));
  }
  expand_rail_section(file, "track", section_base);
  // The FE description also on rigid rails (the model ignores it there).
  tr.params = read_track_tables(file.ensure_table("track"), "track");
  const double fe_length =
      static_cast<double>(tr.params.sleeper_count + 1) * tr.params.sleeper_spacing;
  ext.start_zone = tr.params.ends.length;
  if (tr.kind == model::TrackKind::kRigid) {
    ext.length = t.get<double>("length", fe_length);
    ext.end_zone = 0.0;
    return;
  }
  ext.length = fe_length;
  ext.end_zone = tr.params.ends.length;
  tr.window_half_elements = t.get<int>("window_half_elements");
  tr.window = t.get<std::string>("window") == "moving" ? model::TrackWindow::kMoving
                                                       : model::TrackWindow::kFixed;
  tr.window_shift_bays = t.get<int>("window_shift_bays");
  tr.window_ahead = t.get<double>("window_ahead");
  tr.window_behind = t.get<double>("window_behind");
  tr.window_end_zone = t.get<double>("window_end_zone");
  if (tr.window == model::TrackWindow::kMoving) {
    // The window is sized by the model; the vehicle stays out of the window's end zones.
    ext.length = std::numeric_limits<double>::infinity();
    ext.end_zone = 0.0;
  }
  // A length left from a rigid variant must be the FE rail's.
  if (const auto given = t.find<double>("length");
      given && std::abs(*given - fe_length) > 1e-9 * fe_length)
    throw InputError(fmt::format(
        "{}: track.length = {} m applies to rigid rails; the FE track is (sleeper.count + 1) x "
        "sleeper.spacing = {} m long (change track.sleeper.count, or remove track.length)",
        t.where("length"), *given, fe_length));
}

// A profile given by name (S1002, 60E1, cone-1:40) stays; a file becomes an absolute path with
// its hash.
std::string profile_spec(const CaseTable& t, const char* key, const fs::path& base,
                         const char* role) {
  const std::string spec = t.get<std::string>(key);
  const bool is_file = spec.find('.') != std::string::npos || spec.find('/') != std::string::npos;
  if (is_file) return t.data_file(key, base, role).string();
  const std::string hash_key = std::string(key) + "_sha256";
  if (t.find<std::string>(hash_key))
    throw InputError(fmt::format("{}: {} applies to a profile file; '{}' is a built-in profile",
                                 t.where(hash_key), t.full_key(hash_key), spec));
  return spec;
}

void read_contact(CaseFile& file, const fs::path& base, RunCase& rc) {
  const CaseTable t = file.ensure_table("contact");
  const model::VehicleParams& v = rc.system.vehicle;
  model::TrackGeometry& g = rc.system.geometry;
  model::ContactConfig& c = rc.system.contact;
  if (const auto preset = t.find<std::string>("geometry")) {
    // The preset's values enter under the contact keys (the case's own keys win).
    const fs::path path = resolve(base, *preset);
    const model::TrackGeometry pg = load_track_geometry(path);
    const InputFile& in = file.record_input("contact geometry preset", path);
    file.erase("contact.geometry");
    const std::pair<const char*, double> values[] = {{"gauge", pg.gauge},
                                                     {"inclination", pg.inclination},
                                                     {"flange_back", pg.flange_back},
                                                     {"tape_offset", pg.tape_offset},
                                                     {"r0", pg.r0}};
    for (const auto& [key, value] : values)
      if (!t.has(key))
        file.set_value(std::string("contact.") + key, toml::value<double>(value),
                       "geometry preset");
    file.annotate("contact",
                  fmt::format("contact: gauge, inclination, flange_back, tape_offset, r0 (unless "
                              "the case sets them) from geometry preset\n  {}\n  (sha256 {})",
                              in.path.string(), in.sha256));
  }
  g.gauge = t.get<double>("gauge");
  g.inclination = t.get<double>("inclination");
  g.tape_offset = t.get<double>("tape_offset");
  // Without a preset, the flange back follows the vehicle's tape-circle spacing and r0 its
  // wheel radius.
  g.flange_back = t.get<double>("flange_back", 2.0 * (v.tape_circle_semi_spacing - g.tape_offset));
  g.r0 = t.get<double>("r0", v.wheel_radius);
  g.validate(t.where().c_str());
  const std::string wheel = profile_spec(t, "wheel_profile", base, "wheel profile");
  const std::string rail = profile_spec(t, "rail_profile", base, "rail profile");
  const auto rail_file_inclination = t.find<double>("rail_file_inclination");
  try {
    rc.system.wheel_profile = load_wheel_profile(wheel);
    rc.system.rail_profile = load_rail_profile(rail, g.inclination, rail_file_inclination);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", t.where(), e.what()));
  }
  model::parse_normal_model(t.get<std::string>("normal").c_str(), c.normal.model);
  c.normal.hunt_crossley_chi = t.get<double>("hunt_crossley_chi");
  model::parse_creep_law(t.get<std::string>("creep").c_str(), c.creep_law);
  c.tangential = t.get<bool>("tangential");
  c.second_point_gap = t.get<double>("second_point_gap");
  c.rail_load_patch = t.get<double>("rail_load_patch");
  c.rail_torque_patch = t.get<double>("rail_torque_patch");
  c.friction = t.get<double>("friction");
  c.youngs_modulus = t.get<double>("youngs_modulus");
  c.poisson_ratio = t.get<double>("poisson_ratio");
}

// The parameter table `name` of a creep law ([contact.fastsim], [contact.polach]): when the law
// is used, absent keys take their defaults (written into the resolved case); when not, the table
// may still be there (to switch laws by --set) and its keys are checked but nothing is added.
struct LawTable {
  std::optional<CaseTable> t;
  bool used;
  template <typename T>
  void read(const char* key, T& out) const {
    if (!t) return;
    if (used)
      out = t->get<T>(key);
    else if (auto v = t->find<T>(key))
      out = *v;
  }
  template <typename T>
  void read(const char* key, T& out, const T& derived) const {
    out = derived;
    if (!t) return;
    if (used)
      out = t->get<T>(key, derived);
    else if (auto v = t->find<T>(key))
      out = *v;
  }
};

LawTable law_table(CaseFile& file, const CaseTable& contact, const char* name, bool used) {
  contact.allow(name);
  if (used) return {file.ensure_table(std::string("contact.") + name), true};
  return {contact.has(name) ? std::optional<CaseTable>(contact.table(name)) : std::nullopt, false};
}

// contact.fastsim.{nx, ny} and contact.polach.{k_a, k_s, mu_ratio, mu_decay, speed}; the
// Polach speed defaults to run.speed.
void read_creep_parameters(CaseFile& file, model::SystemConfig& s) {
  const CaseTable contact = file.ensure_table("contact");
  auto& c = s.contact;
  const LawTable f = law_table(file, contact, "fastsim", c.creep_law == model::CreepLaw::kFastsim);
  f.read("nx", c.fastsim.nx);
  f.read("ny", c.fastsim.ny);
  const LawTable p = law_table(file, contact, "polach", c.creep_law == model::CreepLaw::kPolach);
  auto& q = c.polach;
  p.read("k_a", q.k_a);
  p.read("k_s", q.k_s, std::min(q.k_s, q.k_a));  // at most k_a
  p.read("mu_ratio", q.mu_ratio);
  p.read("mu_decay", q.mu_decay);
  p.read("speed", q.speed, s.speed);
  if (p.t && !(q.k_s <= q.k_a))
    throw InputError(
        fmt::format("{}: contact.polach.k_s = {} must be <= contact.polach.k_a = {} "
                    "(the slip-area reduction does not exceed the stick-area one)",
                    p.t->where("k_s"), q.k_s, q.k_a));
}

// [wheelset.mode.N]: frequency and damping overrides of mode N (1-based); whether the model
// keeps mode N is checked where the modes are selected (model/system/wheelset_modes.cpp).
void read_mode_overrides(const CaseTable& wheelset, model::WheelsetConfig& w) {
  const auto modes = wheelset.optional_table("mode");
  if (!modes) return;
  for (const auto& [key, node] : modes->raw()) {
    const std::string name(key.str());
    char* end = nullptr;
    const long number = std::strtol(name.c_str(), &end, 10);
    if (!node.is_table() || name.empty() || *end != '\0' || number < 1)
      throw InputError(fmt::format(
          "{}: '{}' must be a table [wheelset.mode.N] with N a 1-based mode number, e.g. "
          "wheelset.mode.3.frequency_hz = 520",
          modes->where(name), modes->full_key(name)));
    const CaseTable m = modes->table(name);
    model::WheelsetConfig::ModeOverride o;
    o.mode = static_cast<int>(number) - 1;
    o.frequency_hz = m.find<double>("frequency_hz");
    o.damping_ratio = m.find<double>("damping_ratio");
    w.mode_overrides.push_back(o);
  }
}

void read_wheelset(CaseFile& file, const fs::path& base, RunCase& c) {
  const CaseTable t = file.ensure_table("wheelset");
  model::WheelsetConfig& w = c.system.wheelset;
  const int model_number = t.get<int>("model");
  w.model = static_cast<model::WheelsetModel>(model_number);
  if (const auto modes = t.find<std::vector<int>>("modes"); modes && !modes->empty()) {
    w.model = model::WheelsetModel::kExplicit;
    for (std::size_t i = 0; i < modes->size(); ++i) {
      const int k = (*modes)[i];
      for (std::size_t j = 0; j < i; ++j)
        if ((*modes)[j] == k)
          throw InputError(fmt::format(
              "{}: wheelset.modes lists mode {} twice (positions {} and {}); each mode can be "
              "listed once (a repeated mode would count its participation twice)",
              t.where("modes"), k, j + 1, i + 1));
      w.modes.push_back(k - 1);  // case: 1-based; model: 0-based
    }
  }
  if (t.has("modal_file")) c.modal_file = t.data_file("modal_file", base, "modal file");
  t.allow("modal_file");
  t.allow("geometry");
  t.allow("fe");
  if (t.has("geometry") && t.has("fe") && !t.raw().get("fe")->is_table())
    throw InputError(fmt::format("{}: wheelset.fe must be a table (the wheelset FE description)",
                                 t.where("fe")));
  if (t.has("geometry"))
    c.wheelset_geometry = expand_preset(file, t, "geometry", "wheelset.fe", base, "wheelset file");
  if (t.has("fe"))
    c.wheelset_fe = read_wheelset_tables(t.table("fe"), c.wheelset_geometry.empty()
                                                            ? "wheelset"
                                                            : c.wheelset_geometry.stem().string());
  const auto damping = t.find<double>("damping_ratio");
  w.damping_ratio = damping.value_or(w.damping_ratio);
  // wheelset.fmax is the one mode cut-off of the run: the built-in FE solves up to it and the
  // model keeps the modes up to it; 0 = none (a modal file's modes all; the FE solves up to
  // its own wheelset.fe.modes.fmax_hz, and the model keeps what it gives).
  const double fmax = t.get<double>("fmax");
  c.system.wheelset_spin = t.get<bool>("spin");
  const bool flexible = w.model != model::WheelsetModel::kRigid;
  if (flexible && c.modal_file.empty() && !c.wheelset_fe)
    throw InputError(
        fmt::format("{}: wheelset.model = {} is flexible: give wheelset.modal_file "
                    "(modal JSON) or wheelset.geometry (wheelset FE file; or its tables inline "
                    "as [wheelset.fe])",
                    t.where(), model_number));
  if (!c.modal_file.empty() && c.wheelset_fe)
    throw InputError(fmt::format(
        "{}: give either wheelset.modal_file or wheelset.geometry ([wheelset.fe]), not both",
        t.where()));
  if (c.wheelset_fe) {
    auto& o = c.wheelset_fe->options;
    if (fmax > 0.0) o.fmax_hz = fmax;
    if (damping) o.damping_ratio = *damping;
    w.max_frequency_hz = o.fmax_hz;
  } else {
    w.max_frequency_hz = fmax;
  }
  if (!c.modal_file.empty()) w.modal = read_modal_file(c.modal_file);
  read_mode_overrides(t, w);
}

}  // namespace

// The modal data's interface must be this wheelset's: contact points on the tape
// circles at the rolling radius of the contact geometry.
void check_modal_interface(const RunCase& c, const model::wheelset::WheelsetModalData& m,
                           const std::string& source) {
  const auto& s = c.system;
  const double e0 = s.geometry.tape_circle_y(), r0 = s.geometry.r0;
  // 2 mm: the modal interface point is a mesh node of the rim section; the FE meshes of
  // cases/wheelsets place it within 1 mm of the tape circle.
  constexpr double tol = 2e-3;
  for (const auto& [p, side, sign] :
       {std::tuple{m.contact_left, "left", -1.0}, std::tuple{m.contact_right, "right", 1.0}}) {
    if (std::abs(p[1] - sign * e0) > tol || std::abs(p[2] - r0) > tol)
      throw InputError(fmt::format(
          "{}: the {} contact interface point of modal data {} is at y = {:.4f} m, r = {:.4f} m; "
          "the wheelset's tape circle is at y = {:.4f} m, r0 = {:.4f} m (vehicle wheelset radius, "
          "contact geometry): the modal data belong to another wheelset",
          c.file.string(), side, source, p[1], p[2], sign * e0, r0));
  }
  // The primary suspension acts at the modal bearing points (axle-box centres): they must be
  // where the vehicle's primary springs are (same 2 mm, the FE axle section's node spacing).
  const double yb = s.vehicle.primary_semi_spacing;
  for (const auto& [p, side, sign] :
       {std::tuple{m.bearing_left, "left", -1.0}, std::tuple{m.bearing_right, "right", 1.0}}) {
    if (std::abs(p[1] - sign * yb) > tol)
      throw InputError(fmt::format(
          "{}: the {} bearing interface point of modal data {} is at y = {:.4f} m; the vehicle's "
          "primary suspension acts at y = {:.4f} m (vehicle.primary.semi_spacing): the modal "
          "data belong to another wheelset",
          c.file.string(), side, source, p[1], sign * yb));
  }
  const auto& modes = m.modes;
  for (int k : s.wheelset.modes)
    if (k >= static_cast<int>(modes.size()))
      throw InputError(
          fmt::format("{}: wheelset.modes lists mode {}, but modal data {} has {} modes",
                      c.file.string(), k + 1, source, modes.size()));
  using model::WheelsetModel;
  if (s.wheelset.model == WheelsetModel::kUmbrella || s.wheelset.model == WheelsetModel::kBending) {
    // umbrella: harmonic 0, bending: harmonic 1
    const int want = s.wheelset.model == WheelsetModel::kUmbrella ? 0 : 1;
    bool any = false;
    for (const auto& md : modes) any = any || md.harmonic == want;
    if (!any)
      throw InputError(fmt::format(
          "{}: wheelset.model = {} needs {} modes (harmonic {}), modal data {} has none; "
          "list the modes explicitly with wheelset.modes",
          c.file.string(), static_cast<int>(s.wheelset.model), want == 0 ? "umbrella" : "bending",
          want, source));
  }
  // Rigid-body mass and inertias against the vehicle's rigid wheelset (docs/flexible-wheelset.md).
  const auto& w = s.vehicle.wheelset;
  if (!model::wheelset::check_rigid_body_properties(m, {w.mass, {w.ixx, w.iyy, w.izz}},
                                                    c.file.string(), source))
    fmt::print(stderr,
               "railflex: warning: modal data {} give no wheelset mass: not checked "
               "against vehicle.wheelset.mass/ixx/iyy/izz\n",
               source);
}

namespace {

void check_geometry(const RunCase& c, const CaseTable& run) {
  const double half = vehicle_half_length(c.system.vehicle);
  const bool moving = c.system.track.kind == model::TrackKind::kFlexible &&
                      c.system.track.window == model::TrackWindow::kMoving;
  const double L = c.track.length, zone = c.track.end_zone;
  const double x_start = c.system.start_position, speed = c.system.speed;
  if (!moving && 2.0 * half >= L - 2.0 * zone)
    throw InputError(fmt::format(
        "{}: the vehicle's wheelbase (outer axles {:.3f} m apart: 2 (semi_bogie_centres + "
        "semi_wheelbase)) is longer than the usable track ({:.3f} m of rail minus two {:.3f} m end "
        "zones)",
        c.file.string(), 2.0 * half, L, zone));
  const double rear = x_start - half;
  if (!moving && rear < zone)
    throw InputError(fmt::format(
        "{}: run.x_start = {:.3f} m puts the rear wheelset at x = {:.3f} m, before the usable "
        "track (starts at {:.3f} m); use run.x_start >= {:.3f}",
        run.where("x_start"), x_start, rear, zone, zone + half));
  if (!moving && x_start + half > L - zone)
    throw InputError(fmt::format(
        "{}: run.x_start = {:.3f} m puts the leading wheelset at x = {:.3f} m, beyond the usable "
        "track (ends at {:.3f} m); use run.x_start <= {:.3f} minus the run's travel (speed x "
        "t_end = {:.3f} m)",
        run.where("x_start"), x_start, x_start + half, L - zone, L - zone - half,
        speed * c.run.t_end));
  const double front_end = x_start + half + speed * c.run.t_end;
  if (!moving && front_end > L - zone)
    throw InputError(fmt::format(
        "{}: the track is too short for run.t_end = {} s: at {} m/s the leading wheelset reaches "
        "x = {:.3f} m but the usable track ends at {:.3f} m; shorten t_end to <= {:.4g} s or "
        "lengthen the track (track.sleeper.count / track.length)",
        c.file.string(), c.run.t_end, speed, front_end, L - zone,
        (L - zone - x_start - half) / speed));
  if (c.irregularity) {
    const double xe = c.irregularity->x_end();
    if (std::isfinite(xe) && front_end > xe)
      throw InputError(
          fmt::format("{}: the irregularity data end at x = {:.3f} m, before the "
                      "leading wheelset's last position {:.3f} m",
                      c.file.string(), xe, front_end));
  }
}

void read_solver(CaseFile& file, SolverSettings& s) {
  const CaseTable t = file.ensure_table("solver");
  s.name = t.get<std::string>("name");
  s.rtol = t.get<double>("rtol");
  s.atol = t.get<double>("atol");
  if (is_fixed_step_solver(s.name)) {
    if (!t.has("step"))
      throw InputError(fmt::format(
          "{}: solver.step is required for the fixed-step integrator \"{}\" (the step in s, "
          "e.g. step = 1e-5)",
          t.where("name"), s.name));
    s.step = t.get<double>("step");
  } else if (t.has("step")) {
    throw InputError(fmt::format(
        "{}: solver.step applies only to the fixed-step integrators rk4, zhai, genalpha and "
        "newmark, not to \"{}\" (its step is adaptive: set solver.rtol/atol)",
        t.where("step"), s.name));
  }
  t.allow("step");
  s.rho_inf = t.get<double>("rho_inf");
  s.atol_velocity = t.get<double>("atol_velocity");
  s.end_zone_atol_factor = t.get<double>("end_zone_atol_factor");
  s.max_step = t.get<double>("max_step");
  s.max_order = t.get<int>("max_order");
  s.linear_solver = t.get<std::string>("linear_solver");
  s.error_test = t.get<std::string>("error_test");
}

}  // namespace

RunCase load_run_case(const fs::path& path, const std::vector<std::string>& overrides,
                      std::optional<double> t_end) {
  CaseFile file = CaseFile::load(path);
  std::vector<std::string> all = overrides;
  if (t_end) all.push_back(fmt::format("run.t_end={}", *t_end));  // shortest exact form
  file.apply_overrides(all);
  const fs::path base = path.parent_path();
  const InputFile self = file.record_input("case", path);
  RunCase c;
  c.file = path;
  model::SystemConfig& s = c.system;
  s.name = path.stem().string();
  CaseTable root = file.root();
  s.vehicle = read_case_vehicle(file, base);
  read_track(file, base, c);
  read_contact(file, base, c);
  read_wheelset(file, base, c);
  c.irregularity = std::shared_ptr<model::IrregularitySum>(read_case_irregularities(root, base));

  const CaseTable run = root.table("run");
  s.speed = run.get<double>("speed");
  c.run.t_end = run.get<double>("t_end");
  c.run.transient = run.get<double>("transient");
  if (!(c.run.transient < c.run.t_end))
    throw InputError(fmt::format("{}: run.transient = {} s must be shorter than run.t_end = {} s",
                                 run.where("transient"), c.run.transient, c.run.t_end));
  c.run.sample_rate = run.get<double>("sample_rate");
  const double fade_in = run.get<double>("fade_in");
  s.lateral_acceleration = run.get<double>("lateral_acceleration");
  read_creep_parameters(file, s);
  // Default start: the rear wheelset 5 m (8 sleeper bays) past the end zone (of the FE track,
  // also when it runs as rigid rails, so that both kinds start at the same place).
  s.start_position =
      run.get<double>("x_start", c.track.start_zone + vehicle_half_length(s.vehicle) + 5.0);
  // Irregularities start at the leading wheel's position at t = 0 (raised-cosine fade over
  // run.fade_in): every wheel starts on the undisturbed track, where the static equilibrium
  // is solved; the wheelsets behind enter them one after another.
  if (c.irregularity->size() > 0)
    s.irregularity = std::make_shared<model::FadedIrregularity>(
        c.irregularity, s.start_position + vehicle_half_length(s.vehicle), fade_in);
  read_solver(file, c.solver);
  if (is_fixed_step_solver(c.solver.name)) {
    const double interval = 1.0 / c.run.sample_rate;
    if (c.solver.step > c.run.t_end)
      throw InputError(fmt::format(
          "solver.step = {} s is longer than the run (run.t_end = {} s): the integrator would "
          "take at most one step; give a step below the output interval 1/run.sample_rate = {} s",
          c.solver.step, c.run.t_end, interval));
    if (c.solver.step > interval * (1.0 + 1e-9))
      throw InputError(fmt::format(
          "solver.step = {} s is longer than the output interval 1/run.sample_rate = {} s: the "
          "outputs between two steps would only be interpolated; give solver.step <= {} s or a "
          "lower run.sample_rate",
          c.solver.step, interval, interval));
  }
  file.check_all_used();

  // Cross-checks of the whole case.
  if (std::abs(s.geometry.tape_circle_y() - s.vehicle.tape_circle_semi_spacing) > 1e-3 ||
      std::abs(s.geometry.r0 - s.vehicle.wheel_radius) > 1e-3)
    throw InputError(fmt::format(
        "{}: contact geometry (tape circles at +-{:.4f} m, r0 {:.4f} m) does not match the "
        "vehicle (vehicle.wheelset.tape_circle_semi_spacing {:.4f} m, radius {:.4f} m); "
        "1 mm tolerance",
        path.string(), s.geometry.tape_circle_y(), s.geometry.r0,
        s.vehicle.tape_circle_semi_spacing, s.vehicle.wheel_radius));
  if (s.wheelset.modal) check_modal_interface(c, *s.wheelset.modal, c.modal_file.string());
  check_geometry(c, run);

  std::string set_list;
  for (const auto& a : all) set_list += " --set " + a;
  const std::string header = fmt::format(
      "railflex {}: resolved run case (docs/run.md, \"Resolved case\")\n"
      "from {}\n  (sha256 {})\noverrides:{}\n"
      "Self-contained: presets are expanded inline (the file each came from is named above its\n"
      "table), applied defaults are written out (# default), data files are named by absolute\n"
      "path with their sha256, which is checked when this file is run.",
      RAILFLEX_IO_VERSION, self.path.string(), self.sha256, set_list.empty() ? " none" : set_list);
  c.resolved_toml = file.resolved_text(
      header, {"vehicle", "track", "contact", "wheelset", "irregularity", "run", "solver"});
  c.inputs = file.inputs();
  c.keys_read = file.keys_read();
  return c;
}

}  // namespace railflex::io
