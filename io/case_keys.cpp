#include "io/case_keys.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>

#include "io/run_case.hpp"
#include "model/contact/creep_laws.hpp"
#include "model/contact/geometry_track.hpp"
#include "model/contact/hertz.hpp"
#include "model/excitation/harmonic.hpp"
#include "model/excitation/psd_irregularity.hpp"
#include "model/system/system_config.hpp"
#include "model/track/track_params.hpp"
#include "model/vehicle/vehicle_params.hpp"
#include "model/wheelset/geometry.hpp"
#include "model/wheelset/material.hpp"
#include "model/wheelset/modes.hpp"

namespace railflex::io {

// --- ranges and defaults ------------------------------------------------------------------------

bool KeyRange::contains(double v) const {
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

bool KeyRange::bounded() const { return std::isfinite(lo) || std::isfinite(hi); }

std::string KeyRange::text() const {
  const bool l = std::isfinite(lo), h = std::isfinite(hi);
  if (l && h) return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (l) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (h) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return "";
}

std::string default_text(const KeyDefault& d) {
  if (const auto* v = std::get_if<double>(&d)) {
    char buf[32];  // shortest text that reads back as the same double
    return std::string(buf, std::to_chars(buf, buf + sizeof(buf), *v).ptr);
  }
  if (const auto* v = std::get_if<std::int64_t>(&d)) return fmt::format("{}", *v);
  if (const auto* v = std::get_if<bool>(&d)) return *v ? "true" : "false";
  if (const auto* v = std::get_if<std::string>(&d)) return fmt::format("\"{}\"", *v);
  return "";
}

namespace {

// A kind's name in the key reference and its phrase in messages ("a number").
struct KindWords {
  const char* name;
  const char* phrase;
};

KindWords kind_words(KeyKind k) {
  switch (k) {
    case KeyKind::kNumber:
      return {"number", "a number"};
    case KeyKind::kInteger:
      return {"integer", "an integer"};
    case KeyKind::kBoolean:
      return {"boolean", "true or false"};
    case KeyKind::kString:
      return {"string", "a string"};
    case KeyKind::kChoice:
      return {"choice", "one of"};
    case KeyKind::kPath:
      return {"path", "a file path (a string)"};
    case KeyKind::kNumberArray:
      return {"number array", "an array of numbers"};
    case KeyKind::kIntegerArray:
      return {"integer array", "an array of integers"};
    case KeyKind::kNumberOrArray:
      return {"number or number array", "a number or an array of numbers"};
    case KeyKind::kTable:
      return {"table", "a table"};
    case KeyKind::kTableArray:
      return {"array of tables", "an array of tables"};
    case KeyKind::kTableMap:
      return {"table of named tables", "a table of named tables"};
  }
  return {"", ""};
}

}  // namespace

std::string expected_form(const CaseKey& k) {
  // fmt, not "literal" + std::string: GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string s = kind_words(k.kind).phrase;
  if (k.kind == KeyKind::kChoice) return fmt::format("{} {}", s, fmt::join(k.choices, ", "));
  if (k.range.bounded()) s += fmt::format(" {}", k.range.text());
  if (!k.unit.empty() && k.unit != "1" && k.kind != KeyKind::kInteger &&
      k.kind != KeyKind::kIntegerArray)
    s += fmt::format(" in {}", k.unit);
  return s;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

KeyRange any() { return {}; }
KeyRange gt(double a) { return {a, kInf, true, false}; }
KeyRange ge(double a) { return {a, kInf, false, false}; }
KeyRange closed(double a, double b) { return {a, b, false, false}; }
KeyRange open(double a, double b) { return {a, b, true, true}; }
KeyRange closed_open(double a, double b) { return {a, b, false, true}; }  // [a, b)
KeyRange open_closed(double a, double b) { return {a, b, true, false}; }  // (a, b]

struct P {
  Presence presence;
  KeyDefault value;
  std::string note;
};
P required(std::string note = {}) { return {Presence::kRequired, {}, std::move(note)}; }
P def(double v) { return {Presence::kDefault, v, {}}; }
P def(int v) { return {Presence::kDefault, std::int64_t{v}, {}}; }
P def(std::uint64_t v) { return {Presence::kDefault, static_cast<std::int64_t>(v), {}}; }
P def(bool v) { return {Presence::kDefault, v, {}}; }
P def(const char* v) { return {Presence::kDefault, std::string(v), {}}; }
P def(const std::string& v) { return {Presence::kDefault, v, {}}; }
P derived(std::string note) { return {Presence::kDerived, {}, std::move(note)}; }
P optional(std::string note = {}) { return {Presence::kOptional, {}, std::move(note)}; }

class Table {
 public:
  // Keys added while `when` is set carry that condition.
  void when(std::string condition) { when_ = std::move(condition); }

  void number(std::string key, std::string unit, P p, KeyRange r, std::string d) {
    if (auto* i = std::get_if<std::int64_t>(&p.value)) p.value = static_cast<double>(*i);
    add(std::move(key), KeyKind::kNumber, std::move(unit), std::move(p), r, std::move(d));
  }
  void integer(std::string key, P p, KeyRange r, std::string d) {
    if (auto* x = std::get_if<double>(&p.value)) p.value = static_cast<std::int64_t>(*x);
    add(std::move(key), KeyKind::kInteger, "1", std::move(p), r, std::move(d));
  }
  void boolean(std::string key, P p, std::string d) {
    add(std::move(key), KeyKind::kBoolean, "", std::move(p), any(), std::move(d));
  }
  void string(std::string key, P p, std::string d) {
    add(std::move(key), KeyKind::kString, "", std::move(p), any(), std::move(d));
  }
  void path(std::string key, P p, std::string d) {
    add(std::move(key), KeyKind::kPath, "", std::move(p), any(), std::move(d));
  }
  // The content hash of the data file `key` (CaseTable::data_file).
  void hash(const std::string& key) {
    string(key + "_sha256", optional("written by the resolved case; checked when present"),
           fmt::format("SHA-256 (64 hex digits) of the file {}: another file is refused", key));
  }
  void choice(std::string key, std::string noun, std::vector<std::string> choices, P p,
              std::string d) {
    CaseKey& k = add(std::move(key), KeyKind::kChoice, "", std::move(p), any(), std::move(d));
    k.choices = std::move(choices);
    k.noun = std::move(noun);
  }
  void array(std::string key, KeyKind kind, std::string unit, P p, KeyRange r, std::string d) {
    add(std::move(key), kind, std::move(unit), std::move(p), r, std::move(d));
  }
  void table(std::string key, P p, std::string d, KeyKind kind = KeyKind::kTable) {
    add(std::move(key), kind, "", std::move(p), any(), std::move(d));
  }

  std::vector<CaseKey> take() { return std::move(keys_); }

 private:
  CaseKey& add(std::string key, KeyKind kind, std::string unit, P p, KeyRange r, std::string d) {
    CaseKey k;
    k.key = std::move(key);
    k.kind = kind;
    k.unit = std::move(unit);
    k.presence = p.presence;
    k.default_value = std::move(p.value);
    k.note = std::move(p.note);
    k.range = r;
    k.when = when_;
    k.description = std::move(d);
    keys_.push_back(std::move(k));
    return keys_.back();
  }
  std::vector<CaseKey> keys_;
  std::string when_;
};

// --- vehicle (docs/vehicle.md) ------------------------------------------------------------------

void vehicle_keys(Table& t) {
  const model::VehicleParams v;
  const model::SpringParams s;
  t.table("vehicle", required(), "the vehicle: car body, two bogies, four wheelsets");
  t.path("vehicle.preset", optional(),
         "vehicle file (cases/vehicles/*.toml) whose [vehicle] table is merged in; the case's "
         "vehicle.* keys override it");
  t.string("vehicle.name", def("vehicle"), "label");
  t.number("vehicle.gravity", "m/s^2", def(v.gravity), gt(0), "gravitational acceleration");
  const auto body = [&](const std::string& b, const std::string& what) {
    const std::string p = "vehicle." + b;
    t.table(p, required(), fmt::format("rigid-body properties of {}", what));
    t.number(p + ".mass", "kg", required(), gt(0), fmt::format("mass of {}", what));
    t.number(p + ".ixx", "kg m^2", required(), gt(0), "roll inertia about the centre of mass");
    t.number(
        p + ".iyy", "kg m^2", required(), gt(0),
        b == "wheelset" ? "spin inertia about the axle" : "pitch inertia about the centre of mass");
    t.number(p + ".izz", "kg m^2", required(), gt(0), "yaw inertia about the centre of mass");
  };
  const auto springs = [&](const std::string& n, const std::string& what) {
    const std::string p = "vehicle." + n;
    t.table(p, required(), fmt::format("{} suspension, {}", n, what));
    t.number(p + ".kx", "N/m", required(), ge(0), "longitudinal stiffness");
    t.number(p + ".ky", "N/m", required(), ge(0), "lateral stiffness");
    t.number(p + ".kz", "N/m", required(), gt(0), "vertical stiffness");
    t.number(p + ".cx", "N s/m", def(s.cx), ge(0), "longitudinal damping");
    t.number(p + ".cy", "N s/m", def(s.cy), ge(0), "lateral damping");
    t.number(p + ".cz", "N s/m", def(s.cz), ge(0), "vertical damping");
  };
  body("carbody", "the car body");
  t.number("vehicle.carbody.cg_height", "m", required(), gt(0),
           "car-body centre of mass above the rail top");
  t.number("vehicle.carbody.cg_x", "m", def(v.carbody_cg_x), any(),
           "car-body centre of mass forward of the vehicle centre, 0: symmetric");
  body("bogie", "each bogie frame");
  t.number("vehicle.bogie.cg_height", "m", required(), gt(0),
           "bogie centre of mass above the rail top");
  t.number("vehicle.bogie.semi_spacing", "m", required(), gt(0),
           "l_c: half the distance between the bogie centres");
  body("wheelset", "each wheelset");
  t.number("vehicle.wheelset.radius", "m", required(), gt(0),
           "r0: nominal rolling radius, the height of the wheelset centre");
  t.number("vehicle.wheelset.semi_wheelbase", "m", required(), gt(0),
           "l_t: half the bogie wheelbase");
  t.number("vehicle.wheelset.tape_circle_semi_spacing", "m", required(), gt(0),
           "e0: half the lateral distance of the tape circles");
  springs("primary", "per axle box, wheelset to bogie");
  t.number("vehicle.primary.semi_spacing", "m", required(), gt(0),
           "b1: half the lateral distance of the axle-box springs");
  t.number("vehicle.primary.height", "m", derived("vehicle.wheelset.radius"), gt(0),
           "height of the primary springs above the rail top");
  springs("secondary", "per air spring, bogie to car body");
  t.number("vehicle.secondary.semi_spacing", "m", required(), gt(0),
           "b2: half the lateral distance of the air springs");
  t.number("vehicle.secondary.height", "m", required(), gt(0),
           "height of the air springs above the rail top");
  t.number("vehicle.secondary.yaw_stiffness", "N m/rad", def(v.secondary_yaw_stiffness), ge(0),
           "bogie yaw restraint per bogie");
  t.table("vehicle.lateral_damper", optional("none"),
          "secondary lateral dampers, one per side of each bogie");
  t.number("vehicle.lateral_damper.c", "N s/m", required(), ge(0), "damping per damper");
  t.number("vehicle.lateral_damper.semi_spacing", "m", def(v.lateral_damper_semi_spacing), ge(0),
           "half the lateral distance of the dampers");
  t.number("vehicle.lateral_damper.height", "m", derived("vehicle.secondary.height"), gt(0),
           "damper height above the rail top");
  t.table("vehicle.yaw_damper", optional("none"),
          "longitudinal (yaw) dampers, one per side of each bogie");
  t.number("vehicle.yaw_damper.c", "N s/m", required(), ge(0), "damping per damper");
  t.number("vehicle.yaw_damper.semi_spacing", "m", required(), gt(0),
           "half the lateral distance of the dampers");
  t.number("vehicle.yaw_damper.height", "m", derived("vehicle.secondary.height"), gt(0),
           "damper height above the rail top");
  t.table("vehicle.anti_roll_bar", optional("none"), "anti-roll bar between bogie and car body");
  t.number("vehicle.anti_roll_bar.k_roll", "N m/rad", required(), ge(0),
           "roll stiffness per bogie");
}

// --- track (docs/track.md) ----------------------------------------------------------------------

void track_keys(Table& t) {
  const model::TrackParams tp;
  const model::TrackConfig tc;
  t.table("track", required(), "the track: FE ballasted track or rigid rails");
  t.choice("track.kind", "track kind", {"fe", "rigid"}, def("fe"),
           "fe: FE ballasted track (docs/track.md); rigid: rigid rails with the same profiles "
           "and irregularities");
  t.path("track.preset", optional("the track tables inline"),
         "track file (cases/tracks/*.toml) merged into [track]; its keys are overridable as "
         "track.<table>.<key>");
  t.number("track.length", "m",
           derived("fe: (track.sleeper.count + 1) track.sleeper.spacing (must equal it if "
                   "given); rigid: the same with an FE description, else required"),
           gt(0), "rail length");
  t.string("track.name", derived("the track file's name (\"track\" inline)"), "label");

  t.table("track.rail", required("with an FE description"), "the two rails (FE beams)");
  t.path("track.rail.section", optional("the section keys inline"),
         "rail section file (cases/tracks/rails/*.toml), relative to the track file (to the "
         "case without one), merged into [track.rail]");
  t.string("track.rail.name", required(), "rail section name");
  const struct {
    const char* key;
    const char* unit;
    KeyRange range;
    const char* what;
  } section[] = {
      {"youngs_modulus", "Pa", gt(0), "Young's modulus E of the rail steel"},
      {"poisson_ratio", "1", open(0, 0.5), "Poisson ratio nu, G = E / (2 (1 + nu))"},
      {"mass_per_length", "kg/m", gt(0), "mass per length"},
      {"area", "m^2", gt(0), "cross-section area"},
      {"i_vertical", "m^4", gt(0), "second moment of area for vertical bending"},
      {"i_lateral", "m^4", gt(0), "second moment of area for lateral bending"},
      {"torsion_constant", "m^4", gt(0), "St Venant torsion constant J"},
      {"warping_constant", "m^6", gt(0), "warping constant I_w (Vlasov torsion)"},
      {"polar_moment", "m^4", gt(0), "polar moment of area I_p, for the torsional inertia"},
      {"shear_coefficient_vertical", "1", gt(0), "Timoshenko shear coefficient, vertical"},
      {"shear_coefficient_lateral", "1", gt(0), "Timoshenko shear coefficient, lateral"},
      {"centroid_height", "m", ge(0), "centroid above the rail foot, the pad plane"},
      {"height", "m", ge(0), "rail height, foot to crown"},
  };
  for (const auto& s : section)
    t.number(std::string("track.rail.") + s.key, s.unit, required(), s.range, s.what);
  t.number("track.rail.half_spacing", "m", required(), gt(0),
           "lateral distance of each rail axis from the track centre");
  t.number("track.rail.loss_factor", "1", def(tp.rail_loss_factor), ge(0),
           "rail loss factor eta of a stiffness-proportional damping; 0 = undamped");
  t.number("track.rail.loss_frequency", "Hz", def(tp.rail_loss_frequency), gt(0),
           "frequency at which the rail's modal damping ratio is eta / 2");
  t.choice("track.rail.beam", "rail beam", {"timoshenko", "euler-bernoulli"}, def("timoshenko"),
           "rail beam theory");
  t.number("track.rail.element_length", "m", optional("give this or track.rail.elements_per_bay"),
           gt(0), "rail element length; must divide track.sleeper.spacing");
  t.integer("track.rail.elements_per_bay", def(tp.elements_per_bay), ge(1),
            "rail elements between two sleepers, unless track.rail.element_length is given");

  t.table("track.sleeper", required("with an FE description"), "the sleepers (rigid bodies)");
  t.number("track.sleeper.spacing", "m", required(), gt(0), "sleeper spacing (bay length)");
  t.integer("track.sleeper.count", required(), closed(2, 10000),
            "number of sleepers (at most 10 000: the FE track's size and the work of a run or "
            "a receptance grow with it); the rail overhangs one bay beyond the end sleepers");
  t.number("track.sleeper.mass", "kg", required(), gt(0), "mass of a whole sleeper");
  t.number("track.sleeper.roll_inertia", "kg m^2", required(), gt(0),
           "sleeper roll inertia about the track axis");

  const struct {
    const char* table;
    const char* k;
    const char* c;
    const char* ku;
    const char* cu;
    const char* what;
  } springs[] = {
      {"pad", "kz", "cz", "N/m", "N s/m", "rail pad, vertical, per rail seat"},
      {"pad", "ky", "cy", "N/m", "N s/m", "rail pad, lateral, per rail seat"},
      {"pad", "k_roll", "c_roll", "N m/rad", "N m s/rad", "rail pad, rail roll to sleeper roll"},
      {"ballast", "kz", "cz", "N/m", "N s/m", "ballast block to sleeper seat, vertical"},
      {"ballast", "shear_k", "shear_c", "N/m", "N s/m",
       "shear between neighbouring ballast blocks along the track"},
      {"ballast", "transverse_shear_k", "transverse_shear_c", "N/m", "N s/m",
       "shear between the two ballast blocks of a sleeper"},
      {"ballast", "ky", "cy", "N/m", "N s/m", "lateral ballast resistance per sleeper"},
      {"subgrade", "kz", "cz", "N/m", "N s/m", "subgrade under each ballast block, vertical"},
  };
  const std::pair<std::string, std::string> tables[] = {
      {"pad", "rail pads"},
      {"ballast", "ballast blocks, one under each rail seat"},
      {"subgrade", "subgrade"}};
  for (const auto& [name, what] : tables) {
    t.table("track." + name, required("with an FE description"), what);
    if (name == "ballast")
      t.number("track.ballast.mass", "kg", required(), gt(0), "mass of one ballast block");
    for (const auto& s : springs) {
      if (s.table != name) continue;
      const std::string p = "track." + name + ".";
      t.number(p + s.k, s.ku, required(), ge(0), std::string(s.what) + ": stiffness");
      t.number(p + s.c, s.cu, required(), ge(0), std::string(s.what) + ": damping");
    }
  }
  t.table("track.ends", required("with an FE description"),
          "absorbing end zones: graded dashpots on the rails");
  t.number("track.ends.damping_zone_length", "m", required(), ge(0),
           "length of the absorbing zone at each end");
  t.number("track.ends.max_damping", "N s/m^2", required(), ge(0),
           "dashpot per rail length at the very end");
  t.when("track.kind = \"fe\"");
  t.integer("track.window_half_elements", def(tc.window_half_elements), ge(2),
            "rail elements each side of a contact whose nodes it couples to");
  t.choice("track.window", "track window", {"moving", "fixed"}, def("moving"),
           "moving: the FE track is a window that travels with the vehicle, constant size "
           "whatever the run length; fixed: the whole track, as long as the run "
           "(docs/track.md, \"Moving window\")");
  t.integer("track.window_shift_bays", def(tc.window_shift_bays), ge(1),
            "moving window: sleeper bays per shift (the track state moves back this many bays "
            "whenever the vehicle has advanced as far)");
  t.number("track.window_ahead", "m", def(tc.window_ahead), ge(0),
           "moving window: track ahead of the leading wheelset, before the end zone");
  t.number("track.window_behind", "m", def(tc.window_behind), ge(0),
           "moving window: track behind the rear wheelset, before the end zone");
  t.number("track.window_end_zone", "m", def(tc.window_end_zone), ge(0),
           "moving window: length of its absorbing end zones (the fixed track uses "
           "track.ends.damping_zone_length)");
  t.when("");
}

// --- contact (docs/contact-mechanics.md) --------------------------------------------------------

void contact_keys(Table& t) {
  const model::TrackGeometry g;
  const model::ContactConfig c;
  const model::NormalContactOptions n;
  const model::FastsimParameters f;
  const model::PolachParameters q;
  t.table("contact", optional("all defaults"), "wheel-rail contact: geometry, profiles, laws");
  t.path("contact.geometry", optional(),
         "track and wheelset geometry file (cases/geometry/*.toml): sets gauge, inclination, "
         "flange_back, tape_offset and r0 unless the case does");
  t.number("contact.gauge", "m", def(g.gauge), open(0.5, 2.5),
           "gauge between the gauge faces 14 mm below the rail top");
  t.number("contact.inclination", "1", def(g.inclination), closed(-0.1, 0.1),
           "rail cant as a slope, 0.025 = 1:40");
  t.number("contact.tape_offset", "m", def(g.tape_offset), closed_open(0, 0.2),
           "tape circle from the wheel back");
  t.number("contact.flange_back", "m",
           derived("2 (vehicle.wheelset.tape_circle_semi_spacing - contact.tape_offset)"),
           open(0.4, 2.5), "back-to-back distance of the wheels");
  t.number("contact.r0", "m", derived("vehicle.wheelset.radius"), open(0.1, 1.5),
           "nominal rolling radius of the profiles");
  t.string("contact.wheel_profile", def("S1002"),
           "S1002, cone-1:40, cone-1:20, cone:<slope>, or a profile file relative to the case");
  t.hash("contact.wheel_profile");
  t.string("contact.rail_profile", def("60E1"), "60E1, 60E2, or a rail profile file");
  t.hash("contact.rail_profile");
  t.number("contact.rail_file_inclination", "1", optional("needed with a rail profile file"), any(),
           "inclination the rail profile file already has; 0: upright head");
  t.choice("contact.normal", "normal contact model", {"hertz", "zhai-conical", "zhai-worn"},
           def("hertz"), "normal contact law");
  t.number("contact.hunt_crossley_chi", "s/m", def(n.hunt_crossley_chi), ge(0),
           "Hunt-Crossley contact damping; 0 = none");
  t.choice("contact.creep", "creep law", {"kalker", "she", "fastsim", "polach"}, def("she"),
           "tangential law: Kalker linear, Kalker + Shen-Hedrick-Elkins, FASTSIM, Polach");
  t.number("contact.friction", "1", def(c.friction), open_closed(0, 1),
           "friction coefficient mu (wheel-rail: about 0.05 wet to 0.6 dry); for a frictionless "
           "study set contact.tangential = false");
  t.boolean("contact.tangential", def(c.tangential), "false: normal contact only, no creep forces");
  t.number("contact.second_point_gap", "m", def(c.second_point_gap), gt(0),
           "a candidate becomes a wheel's extra contact point below this gap, leaves above "
           "twice it");
  t.number("contact.rail_load_patch", "m", def(c.rail_load_patch), ge(0),
           "FE track: half-length of the Hertz line load of a wheel on its rail (at most 0.45 "
           "rail elements are used)");
  t.number("contact.rail_torque_patch", "m", def(c.rail_torque_patch), ge(0),
           "FE track: half-length over which the torque of that load is spread, with the "
           "double-averaged compliance (at least rail_load_patch; with rail_load_patch = 0 the "
           "torque stays a point too; at most 0.45 rail elements are used)");
  t.number("contact.youngs_modulus", "Pa", def(c.youngs_modulus), gt(0),
           "Young's modulus of wheel and rail steel");
  t.number("contact.poisson_ratio", "1", def(c.poisson_ratio), open(0, 0.5),
           "Poisson ratio of wheel and rail steel");
  t.when("contact.creep = \"fastsim\"; with another law the keys given are only checked");
  t.table("contact.fastsim", optional("defaults"), "FASTSIM discretisation");
  t.integer("contact.fastsim.nx", def(f.nx), closed(1, 10000),
            "elements per strip in the rolling direction");
  t.integer("contact.fastsim.ny", def(f.ny), closed(1, 10000), "strips across the patch");
  t.when("contact.creep = \"polach\"; with another law the keys given are only checked");
  t.table("contact.polach", optional("defaults"), "Polach reduction factors, falling friction");
  t.number("contact.polach.k_a", "1", def(q.k_a), open_closed(0, 1),
           "reduction of the Kalker slope in the stick area");
  t.number("contact.polach.k_s", "1", derived("min(1, contact.polach.k_a)"), open_closed(0, 1),
           "reduction in the slip area; <= k_a");
  t.number("contact.polach.mu_ratio", "1", def(q.mu_ratio), gt(0),
           "A = mu_inf / mu_0; 1: constant friction");
  t.number("contact.polach.mu_decay", "s/m", def(q.mu_decay), ge(0),
           "B: mu = mu_0 [(1 - A) exp(-B w) + A], w the slip velocity");
  t.number("contact.polach.speed", "m/s", derived("run.speed"), ge(0),
           "vehicle speed in the falling-friction law");
  t.when("");
}

// --- wheelset (docs/flexible-wheelset.md) -------------------------------------------------------

void wheelset_keys(Table& t) {
  const model::SystemConfig sc;
  const model::wheelset::Material m;
  const model::wheelset::MeshOptions mesh;
  const model::wheelset::ModeOptions modes;
  const model::wheelset::WheelsetGeometry geo;
  t.table("wheelset", optional("rigid wheelsets"), "wheelset model (Zhong et al. 2016, Table 2)");
  t.integer("wheelset.model", def(static_cast<int>(sc.wheelset.model)), closed(1, 4),
            "1 rigid, 2 umbrella modes, 3 bending modes, 4 both");
  t.array("wheelset.modes", KeyKind::kIntegerArray, "1", optional("the modes of wheelset.model"),
          ge(1), "explicit 1-based mode numbers of the modal data; they override wheelset.model");
  t.path("wheelset.modal_file", optional("needed by a flexible model without wheelset.fe"),
         "modal JSON (railflex modes or imported); not with wheelset.geometry");
  t.hash("wheelset.modal_file");
  t.path("wheelset.geometry", optional(),
         "wheelset FE file (cases/wheelsets/*.toml) merged into [wheelset.fe]");
  t.number("wheelset.damping_ratio", "1", optional("each mode's own damping ratio"),
           closed_open(0, 1), "modal damping ratio of every mode");
  t.table("wheelset.mode", optional("the modal data's frequencies and damping"),
          "per-mode overrides, one table per 1-based mode number of the modal data "
          "([wheelset.mode.3]; identify also takes wheelset.mode[3].frequency_hz)",
          KeyKind::kTableMap);
  t.table("wheelset.mode.<name>", optional(), "overrides of the mode numbered <name>");
  t.number("wheelset.mode.<name>.frequency_hz", "Hz", optional("the modal data's frequency"), gt(0),
           "natural frequency: the modal stiffness scaled by (f / f_0)^2, shape and mass kept");
  t.number("wheelset.mode.<name>.damping_ratio", "1",
           optional("wheelset.damping_ratio, else the modal data's"), closed_open(0, 1),
           "modal damping ratio of this mode");
  t.number("wheelset.fmax", "Hz", def(sc.wheelset.max_frequency_hz), closed(0, 2e4),
           "mode cut-off: the run keeps the modes up to this frequency and the built-in FE "
           "solves up to it; 0 = no cut-off (a modal file's modes all, the FE's up to "
           "wheelset.fe.modes.fmax_hz)");
  t.boolean("wheelset.spin", def(sc.wheelset_spin),
            "add the spin perturbation about the axle to each wheelset");

  t.when(
      "wheelset.geometry or [wheelset.fe] is given (the built-in FE computes the modes of a "
      "flexible wheelset.model; with a rigid one the keys are only checked)");
  t.table("wheelset.fe", optional("none (the modes come from wheelset.modal_file)"),
          "axisymmetric FE description of the wheelset: the keys of a wheelset file");
  t.string("wheelset.fe.name", derived("the wheelset file's name (\"wheelset\" inline)"), "label");
  t.table("wheelset.fe.material", optional("defaults"), "wheel and axle steel");
  t.number("wheelset.fe.material.youngs_modulus", "Pa", def(m.youngs_modulus), gt(0),
           "Young's modulus");
  t.number("wheelset.fe.material.poisson_ratio", "1", def(m.poisson_ratio), open(-1, 0.5),
           "Poisson ratio");
  t.number("wheelset.fe.material.density", "kg/m^3", def(m.density), gt(0), "density");
  t.table("wheelset.fe.axle", required(), "the axle");
  t.number("wheelset.fe.axle.bore_radius", "m", def(geo.bore_radius), ge(0),
           "bore of a hollow axle; 0 = solid");
  t.boolean("wheelset.fe.axle.symmetric", def(true),
            "true: the segments run from the centre outward and are mirrored, the first is the "
            "half body");
  t.table("wheelset.fe.axle.segments", required(), "axle segments, left to right (or mirrored)",
          KeyKind::kTableArray);
  t.string("wheelset.fe.axle.segments[].name", def("segment"), "label");
  t.number("wheelset.fe.axle.segments[].length", "m", required(), gt(0), "axial length");
  t.number("wheelset.fe.axle.segments[].radius", "m", required(), gt(0), "outer radius");
  t.table("wheelset.fe.bearings", required(), "axle boxes");
  t.number("wheelset.fe.bearings.y", "m", required(), gt(0), "axle-box centres at +-y on the axis");

  t.table("wheelset.fe.attachments", optional("none"),
          "bodies carried by the wheelset, mass only: brake discs, gears, axle boxes");
  t.table("wheelset.fe.attachments.ring", optional("none"),
          "rigid bodies of revolution on the axle: brake disc, gear wheel", KeyKind::kTableArray);
  const std::string ring = "wheelset.fe.attachments.ring[].";
  t.string(ring + "name", def("ring"), "label");
  t.array(ring + "y", KeyKind::kNumberOrArray, "m", required(), any(),
          "axial centre position(s): one body at each");
  t.number(ring + "seat_length", "m", def(model::wheelset::RingAttachment{}.seat_length), ge(0),
           "axial length of the seat on the axle; 0: one section");
  t.number(ring + "mass", "kg", optional("give mass or density"), gt(0), "mass of each body");
  t.number(ring + "density", "kg/m^3", optional("give mass or density (with the annulus)"), gt(0),
           "density of the equivalent annulus");
  t.number(ring + "inner_radius", "m", optional("with outer_radius and width: the annulus"), ge(0),
           "inner radius of the equivalent uniform annulus");
  t.number(ring + "outer_radius", "m", optional("with the annulus"), gt(0),
           "outer radius of the equivalent annulus");
  t.number(ring + "width", "m", optional("with the annulus"), gt(0),
           "axial width of the equivalent annulus");
  t.number(ring + "polar_inertia", "kg m^2", optional("from the annulus"), ge(0),
           "inertia about the axle");
  t.number(ring + "diametral_inertia", "kg m^2", optional("from the annulus"), ge(0),
           "inertia about a diameter through the centre");
  t.table("wheelset.fe.attachments.point_mass", optional("none"),
          "translational lumped masses on an axle section: axle box", KeyKind::kTableArray);
  const std::string point = "wheelset.fe.attachments.point_mass[].";
  t.string(point + "name", def("point mass"), "label");
  t.array(point + "y", KeyKind::kNumberOrArray, "m", required(), any(),
          "axial position(s): one mass at each");
  t.number(point + "mass", "kg", required(), gt(0), "mass of each");
  t.table("wheelset.fe.attachments.web_mass", optional("none"),
          "non-structural mass spread over a wheel web: wheel-mounted brake discs",
          KeyKind::kTableArray);
  const std::string web = "wheelset.fe.attachments.web_mass[].";
  t.string(web + "name", def("web mass"), "label");
  t.choice(web + "wheels", "wheel", {"both", "left", "right"}, def("both"),
           "which wheels carry it");
  t.number(web + "mass", "kg", required(), gt(0), "mass per wheel");
  t.number(web + "inner_radius", "m", required(), gt(0), "inner radius of the band of the web");
  t.number(web + "outer_radius", "m", required(), gt(0), "outer radius of the band of the web");

  t.table("wheelset.fe.wheel", required(), "the wheel section (the right one; mirrored)");
  t.table("wheelset.fe.wheel.rim", required(), "rim");
  const std::string rim = "wheelset.fe.wheel.rim.";
  t.number(rim + "back_face_y", "m", required(), gt(0), "inner (back) face of the rim");
  t.number(rim + "width", "m", required(), gt(0), "axial width");
  t.number(rim + "thickness", "m", required(), gt(0), "radial thickness");
  t.number(rim + "outer_radius", "m", required(), gt(0), "tread radius of the meshed rim");
  t.number(rim + "tape_circle_y", "m", required(), gt(0), "axial position of the contact point");
  t.number(rim + "rolling_radius", "m", derived("wheelset.fe.wheel.rim.outer_radius"), gt(0),
           "radius of the contact point");
  t.table("wheelset.fe.wheel.web", required(), "web");
  const std::string w = "wheelset.fe.wheel.web.";
  t.number(w + "thickness", "m", required(), gt(0), "thickness at the hub");
  t.number(w + "thickness_at_rim", "m", derived("wheelset.fe.wheel.web.thickness"), gt(0),
           "thickness at the rim, linear taper");
  t.number(w + "offset", "m", def(geo.wheel.web_offset), any(),
           "web mid-plane from the rim mid-plane, + outward");
  t.number(w + "curve", "m", def(geo.wheel.web_curve), any(),
           "half-sine axial bulge of the web mid-surface");
  t.table("wheelset.fe.wheel.hub", required(), "hub");
  const std::string hub = "wheelset.fe.wheel.hub.";
  t.number(hub + "length", "m", required(), gt(0), "axial length");
  t.number(hub + "outer_radius", "m", required(), gt(0), "outer radius (= web inner radius)");
  t.number(hub + "offset", "m", def(geo.wheel.hub_offset), any(),
           "hub centre from the rim centre, + outward");

  t.table("wheelset.fe.mesh", optional("defaults"), "mesh of 9-node elements");
  t.number("wheelset.fe.mesh.element_size", "m", def(mesh.element_size), closed(0.002, 0.2),
           "target edge length (at least 2 mm: the equations grow as 1/size^2)");
  t.integer("wheelset.fe.mesh.min_web_layers", def(mesh.min_web_layers), closed(1, 20),
            "elements through the web thickness");
  t.integer("wheelset.fe.mesh.refine", def(mesh.refine), closed(1, 8),
            "multiplies every division count, for nested meshes");
  t.table("wheelset.fe.modes", optional("defaults"), "modal solve");
  t.number("wheelset.fe.modes.damping_ratio", "1", def(modes.damping_ratio), closed_open(0, 1),
           "damping ratio given to every mode; wheelset.damping_ratio overrides it");
  t.number("wheelset.fe.modes.fmax_hz", "Hz", def(modes.fmax_hz), open_closed(0, 2e4),
           "upper frequency of the modal solve; wheelset.fmax > 0 overrides it");
  t.array("wheelset.fe.modes.harmonics", KeyKind::kIntegerArray, "1",
          optional(fmt::format("[{}]", fmt::join(modes.harmonics, ", "))), closed(0, 20),
          "Fourier harmonics about the axle to solve");
  t.when("");
}

// --- irregularity (docs/excitations.md) ---------------------------------------------------------

void irregularity_keys(Table& t) {
  const model::HarmonicParams h;
  const model::PsdParams p;
  t.table("irregularity", optional("a smooth track"),
          "track irregularities, one named table each, summed", KeyKind::kTableMap);
  const std::string i = "irregularity.<name>.";
  t.table("irregularity.<name>", optional(), "one irregularity");
  t.choice(i + "type", "irregularity type", {"harmonic", "psd", "measured"}, required(),
           "harmonic wave, random PSD realisation, or measured CSV data");
  t.when("type = \"harmonic\" or \"psd\"");
  t.choice(i + "rails", "rails", {"both", "left", "right"}, def("both"),
           "rails it applies to; one rail: vertical and alignment only");
  t.when("type = \"harmonic\"");
  t.number(i + "wavelength", "m", required(), closed(1e-3, 1e4),
           "wavelength (1 mm, below the shortest corrugation, to 10 km)");
  t.number(i + "amplitude", "m", required(), any(), "semi-amplitude");
  t.choice(i + "component", "irregularity component",
           {"vertical", "alignment", "lateral", "cross_level", "gauge"}, def("vertical"),
           "which rail offset it is; lateral = alignment");
  t.number(i + "x_start", "m", def(h.x_start), any(), "track position where it starts");
  t.number(i + "fade_in", "m", def(h.fade_in), ge(0), "raised-cosine fade-in length");
  t.number(i + "phase", "rad", def(h.phase), any(), "phase at x_start");
  t.when("type = \"psd\"");
  t.choice(i + "spectrum", "spectrum", {"german_low", "german_high", "tbt3352", "fra"}, required(),
           "spectrum family, docs/excitations.md");
  t.integer(i + "fra_class", def(p.fra_class), closed(1, 6), "FRA track class, for spectrum = fra");
  t.string(i + "components", def("vertical,alignment,cross_level,gauge"),
           "comma-separated list of vertical, alignment, cross_level, gauge");
  t.boolean(i + "allow_unverified", def(false),
            "allow the unverified FRA alignment, cross-level and gauge spectra");
  t.number(i + "lambda_min", "m", derived("the spectrum's validity range"), gt(0),
           "shortest wavelength synthesised");
  t.number(i + "lambda_max", "m", derived("the spectrum's validity range"), gt(0),
           "longest wavelength synthesised");
  t.integer(i + "n_waves", def(p.n_waves), closed(1, 1e7), "frequency bins per component");
  t.integer(i + "seed", def(p.seed), closed(0, 9007199254740992.0),
            "random seed of the phases; same seed, same track");
  t.number(i + "scale", "1", def(p.scale), ge(0),
           "multiplies every amplitude (another seed, not a negative scale, gives another track)");
  t.number(i + "tabulate_step", "m", def(0.0), ge(0),
           "0: exact series; > 0: cubic Hermite table of this step, <= lambda_min / 8");
  t.number(i + "x_begin", "m", optional("required when tabulating"), any(),
           "start of the tabulated range");
  t.number(i + "x_end", "m", optional("required when tabulating"), any(),
           "end of the tabulated range, > x_begin");
  t.when("type = \"measured\"");
  t.path(i + "file", required(), "CSV file x,z_left,y_left,z_right,y_right, docs/excitations.md");
  t.hash(i + "file");
  t.when("");
}

// --- run and solver (docs/run.md) ---------------------------------------------------------------

void run_keys(Table& t) {
  const model::SystemConfig sc;
  t.table("run", required(), "the run");
  t.number("run.speed", "m/s", required(), closed(0.1, 200),
           "forward speed of the vehicle (0.36 to 720 km/h)");
  t.number("run.t_end", "s", required(), gt(0), "simulated time");
  t.number("run.transient", "s", def(0.0), ge(0),
           "start excluded from statistics and spectra, < run.t_end");
  t.number("run.sample_rate", "Hz", required(), gt(0),
           "output sampling rate of the channels (railflex run --max-output bounds the size of "
           "the time series)");
  t.number("run.x_start", "m",
           derived("FE end zone (track.ends.damping_zone_length) + vehicle.bogie.semi_spacing + "
                   "vehicle.wheelset.semi_wheelbase + 5 m"),
           closed(-1e5, 1e5),
           "track position of the vehicle centre at t = 0 (within 100 km: the track coordinate "
           "keeps 1e-11 m of precision)");
  t.number("run.fade_in", "m", def(2.0), ge(0),
           "irregularities fade in (raised cosine) over this length from the leading wheelset's "
           "start");
  t.number("run.lateral_acceleration", "m/s^2", def(sc.lateral_acceleration), any(),
           "uniform lateral load m a_y on every body from t = 0, not in the static equilibrium");

  const SolverSettings s;
  t.table("solver", optional("defaults"), "time integration");
  t.choice("solver.name", "integrator",
           {"ida", "cvode", "dopri5", "rk4", "rosenbrock4", "zhai", "genalpha", "newmark"},
           def(s.name), "time integrator, docs/solver-comparison.md");
  t.number("solver.rtol", "1", def(s.rtol), closed(1e-14, 0.1),
           "relative tolerance (1e-14, near round-off, to 0.1)");
  t.number("solver.atol", "m or rad", def(s.atol), gt(0),
           "absolute tolerance of the positions and contact parameters");
  t.number("solver.atol_velocity", "m/s or rad/s", def(s.atol_velocity), ge(0),
           "absolute tolerance of the velocities; 0 = solver.atol 2 pi 1 kHz");
  t.number("solver.end_zone_atol_factor", "1", def(s.end_zone_atol_factor), closed(1, 1e6),
           "factor on the absolute tolerances of the FE track's unknowns in its absorbing end "
           "zones, docs/track-window.md");
  t.number("solver.max_step", "s", def(s.max_step), ge(0), "step limit; 0 = unlimited");
  t.integer("solver.max_order", def(s.max_order), closed(1, 5), "BDF order limit");
  t.choice("solver.linear_solver", "linear solver", {"auto", "dense", "klu", "klu-reduced"},
           def(s.linear_solver), "linear solver of the Newton iterations, docs/solvers.md");
  t.choice("solver.error_test", "error test", {"differential", "all"}, def(s.error_test),
           "unknowns in the local error test: q and v, or all, with the contact parameters");
  t.number("solver.step", "s", required("by rk4, zhai, genalpha and newmark; rejected otherwise"),
           gt(0), "fixed step");
  t.number("solver.rho_inf", "1", def(s.rho_inf), closed(0, 1),
           "generalized-alpha spectral radius at infinite frequency");
}

const std::vector<CaseKey>& table() {
  static const std::vector<CaseKey> keys = [] {
    Table t;
    vehicle_keys(t);
    track_keys(t);
    contact_keys(t);
    wheelset_keys(t);
    irregularity_keys(t);
    run_keys(t);
    return t.take();
  }();
  return keys;
}

}  // namespace

const std::vector<CaseKey>& case_keys() { return table(); }

const CaseKey* find_case_key(std::string_view key) {
  static const std::map<std::string, const CaseKey*, std::less<>> index = [] {
    std::map<std::string, const CaseKey*, std::less<>> m;
    for (const auto& k : table()) m.emplace(k.key, &k);
    return m;
  }();
  const auto it = index.find(key);
  return it == index.end() ? nullptr : it->second;
}

namespace {

std::string kind_text(const CaseKey& k) {
  std::string s = kind_words(k.kind).name;
  if (k.kind != KeyKind::kChoice) return s;
  s += ":";
  for (std::size_t i = 0; i < k.choices.size(); ++i)
    s += fmt::format("{} `{}`", i ? "," : "", k.choices[i]);
  return s;
}

std::string presence_text(const CaseKey& k) {
  switch (k.presence) {
    case Presence::kRequired:
      return k.note.empty() ? "required" : fmt::format("required {}", k.note);
    case Presence::kDefault:
      return fmt::format("`{}`", default_text(k.default_value));
    case Presence::kDerived:
      return fmt::format("= {}", k.note);
    case Presence::kOptional:
      return k.note.empty() ? "optional" : fmt::format("optional: {}", k.note);
  }
  return "";
}

}  // namespace

std::string case_keys_markdown() {
  std::string out =
      "# Case keys\n\n"
      "<!-- Generated by `railflex keys` from io/case_keys.cpp; do not edit: "
      "tests/io/case_keys_test.cpp fails when this file differs from the generated text. -->\n\n"
      "Every key a run case (`railflex run`, docs/run.md) can set, including the keys of the part "
      "files merged into it: vehicle files (`vehicle.*`), track files and rail sections "
      "(`track.*`; a track file's own keys lack the `track.` prefix), wheelset FE files "
      "(`wheelset.fe.*`; a wheelset file's keys lack the prefix). The readers take every "
      "default, range and error message from this table (io/case_keys.cpp); checks between keys "
      "(e.g. run.transient < run.t_end, the vehicle fits on the track) are listed in docs/run.md."
      "\n\n"
      "- **key**: dotted TOML key, settable with `--set key=value`; `[]` is every element of an "
      "array of tables (`--set 'wheelset.fe.axle.segments[0].radius=0.1'`), `<name>` any name of "
      "a table of named tables (`irregularity.irr1.type`).\n"
      "- **kind**: number (TOML integer or float, finite), integer (a float with an integral "
      "value is accepted), boolean, string, choice (one of the listed strings), path (a string, "
      "relative to the file that gives it unless absolute), arrays, tables.\n"
      "- **unit**: SI; – dimensionless.\n"
      "- **default**: `value` = applied when the key is absent and written into the resolved "
      "case (marked `# default`); = … derived from other keys, written as the number used; "
      "required; optional (absent: as stated, nothing written).\n"
      "- **range**: valid values (of each element for arrays); a value outside is refused with "
      "the file, line, key, expected form and unit.\n";
  std::string section, when;
  auto header = [&] {
    out += "\n| key | kind | unit | default | range | description |\n|---|---|---|---|---|---|\n";
  };
  for (const auto& k : table()) {
    const std::string top = k.key.substr(0, k.key.find('.'));
    if (top != section) {
      section = top;
      when.clear();
      out += fmt::format("\n## `{}`\n", top);
      header();
    }
    if (k.when != when) {
      when = k.when;
      out += when.empty() ? "\n" : fmt::format("\nRead when {}:\n", when);
      header();
    }
    const std::string unit = k.unit == "1" ? "–" : k.unit;
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.key, kind_text(k), unit,
                       presence_text(k), k.range.text(), k.description);
  }
  return out;
}

const CaseKey& case_key(std::string_view key) {
  if (const CaseKey* k = find_case_key(key)) return *k;
  throw std::logic_error(fmt::format(
      "railflex: case key '{}' is read but not in the key table (io/case_keys.cpp)", key));
}

}  // namespace railflex::io
