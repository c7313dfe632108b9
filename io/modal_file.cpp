#include "io/modal_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/case_file.hpp"
#include "io/input_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {
namespace {

namespace mw = model::wheelset;
using nlohmann::json;

using ojson = nlohmann::ordered_json;  // written files keep the documented key order

template <std::size_t N>
ojson arr(const std::array<double, N>& a) {
  return ojson(std::vector<double>(a.begin(), a.end()));
}

template <std::size_t N>
std::array<double, N> get_array(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key))
    throw InputError(
        fmt::format("{}: missing '{}' (expected an array of {} numbers)", where, key, N));
  const json& v = j.at(key);
  if (!v.is_array() || v.size() != N)
    throw InputError(fmt::format("{}: '{}' must be an array of {} numbers", where, key, N));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    if (!v[i].is_number())
      throw InputError(fmt::format("{}: '{}'[{}] must be a number", where, key, i));
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i]))
      throw InputError(fmt::format("{}: '{}'[{}] is not finite", where, key, i));
  }
  return out;
}

double get_number(const json& j, const char* key, const std::string& where,
                  const double* fallback = nullptr) {
  if (!j.contains(key)) {
    if (fallback) return *fallback;
    throw InputError(fmt::format("{}: missing '{}' (expected a number)", where, key));
  }
  if (!j.at(key).is_number())
    throw InputError(fmt::format("{}: '{}' must be a number", where, key));
  return j.at(key).get<double>();
}

}  // namespace

std::string modal_data_to_json(const mw::WheelsetModalData& d) {
  ojson j;
  j["format"] = kModalFormat;
  j["version"] = kModalFormatVersion;
  j["source"] = d.source;
  j["units"] = "SI: m, rad, kg, kg·m², Hz; shapes per unit modal coordinate";
  j["frame"] =
      "wheelset frame: x along the track (rolling direction), y along the axle to the right, z "
      "down; origin at the wheelset centre";
  j["wheelset"]["mass_kg"] = d.mass;
  j["wheelset"]["inertia_kgm2"] = arr(d.inertia);
  j["wheelset"]["centre_of_mass_m"] = arr(d.centre_of_mass);
  j["wheelset"]["attachment_mass_kg"] = d.attachment_mass;
  ojson in;
  in["contact_left"] = arr(d.contact_left);
  in["contact_right"] = arr(d.contact_right);
  in["bearing_left"] = arr(d.bearing_left);
  in["bearing_right"] = arr(d.bearing_right);
  ojson rl = ojson::array(), rr = ojson::array();
  for (const auto& p : d.rim_section_left) rl.push_back(arr(p));
  for (const auto& p : d.rim_section_right) rr.push_back(arr(p));
  in["rim_section_left"] = rl;
  in["rim_section_right"] = rr;
  j["interface_nodes"] = in;
  ojson modes = ojson::array();
  for (const auto& m : d.modes) {
    ojson e;
    e["frequency_hz"] = m.frequency_hz;
    e["damping_ratio"] = m.damping_ratio;
    e["harmonic"] = m.harmonic;
    e["kind"] = std::string(mw::to_string(m.kind));
    if (m.kind == mw::ModeKind::bending && m.plane != mw::BendingPlane::none)
      e["plane"] = std::string(mw::to_string(m.plane));
    e["modal_mass"] = m.modal_mass;
    e["rim_left"] = arr(m.rim_left);
    e["rim_right"] = arr(m.rim_right);
    e["bearing_left"] = arr(m.bearing_left);
    e["bearing_right"] = arr(m.bearing_right);
    e["rim_fit_residual"] = m.rim_fit_residual;
    modes.push_back(e);
  }
  j["modes"] = modes;
  return j.dump(2) + "\n";
}

void write_modal_file(const std::filesystem::path& path, const mw::WheelsetModalData& d) {
  write_file_atomically(path, modal_data_to_json(d));
}

namespace {

// The keys of a JSON object must be known (as the case's TOML keys are): a misspelt key
// ("damping_ration") would otherwise leave its value at the default.
void check_keys(const json& j, std::initializer_list<const char*> known, const std::string& where) {
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    std::string hint;
    std::size_t best = 4;
    for (const char* k : known) {
      if (key == k) ok = true;
      const std::size_t d = edit_distance(key, k);
      if (d < best) best = d, hint = fmt::format(" (did you mean '{}'?)", k);
    }
    if (!ok)
      throw InputError(fmt::format("{}: unknown key '{}'{}; expected one of {}", where, key, hint,
                                   fmt::join(known, ", ")));
  }
}

mw::WheelsetModalData parse_modal_object(const json& j, const std::string& name);

}  // namespace

mw::WheelsetModalData parse_modal_json(std::string_view text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e999): found by fuzzing.
    throw InputError(fmt::format("{}: not valid JSON ({})", name, e.what()));
  }
  if (!j.is_object())
    throw InputError(fmt::format("{}: expected a JSON object at the top level", name));
  try {
    return parse_modal_object(j, name);
  } catch (const json::exception& e) {
    // A value of the wrong JSON type where a reader expected another.
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    throw InputError(fmt::format("{}: a value has the wrong type ({})", name, what));
  }
}

namespace {

mw::WheelsetModalData parse_modal_object(const json& j, const std::string& name) {
  check_keys(j,
             {"format", "version", "source", "units", "frame", "note", "wheelset",
              "interface_nodes", "modes"},
             name);
  if (j.contains("format") && j["format"] != kModalFormat)
    throw InputError(
        fmt::format("{}: 'format' is {}, expected \"{}\"", name, j["format"].dump(), kModalFormat));
  if (j.contains("version") &&
      (!j["version"].is_number_integer() || j["version"].get<int>() > kModalFormatVersion))
    throw InputError(
        fmt::format("{}: 'version' must be an integer ≤ {}", name, kModalFormatVersion));
  mw::WheelsetModalData d;
  d.source = j.value("source", std::string{});
  if (j.contains("wheelset")) {
    const json& w = j["wheelset"];
    if (!w.is_object()) throw InputError(fmt::format("{}: 'wheelset' must be an object", name));
    check_keys(w, {"mass_kg", "inertia_kgm2", "centre_of_mass_m", "attachment_mass_kg"},
               name + ": wheelset");
    const double zero = 0.0;
    d.mass = get_number(w, "mass_kg", name + ": wheelset", &zero);
    if (!(d.mass >= 0.0) || !std::isfinite(d.mass))
      throw InputError(fmt::format("{}: wheelset: 'mass_kg' must be ≥ 0 (0 = unknown)", name));
    if (w.contains("inertia_kgm2"))
      d.inertia = get_array<3>(w, "inertia_kgm2", name + ": wheelset");
    else if (d.mass > 0.0)
      throw InputError(fmt::format(
          "{}: wheelset: 'mass_kg' needs 'inertia_kgm2' ([I_xx, I_yy, I_zz] in kg·m² about the "
          "wheelset centre)",
          name));
    if (w.contains("centre_of_mass_m"))
      d.centre_of_mass = get_array<3>(w, "centre_of_mass_m", name + ": wheelset");
    d.attachment_mass = get_number(w, "attachment_mass_kg", name + ": wheelset", &zero);
  }
  if (!j.contains("interface_nodes") || !j["interface_nodes"].is_object())
    throw InputError(
        fmt::format("{}: missing 'interface_nodes' object (contact_left, contact_right, "
                    "bearing_left, bearing_right as [x, y, z] in m)",
                    name));
  const json& in = j["interface_nodes"];
  const std::string iw = name + ": interface_nodes";
  check_keys(in,
             {"contact_left", "contact_right", "bearing_left", "bearing_right", "rim_section_left",
              "rim_section_right"},
             iw);
  d.contact_left = get_array<3>(in, "contact_left", iw);
  d.contact_right = get_array<3>(in, "contact_right", iw);
  d.bearing_left = get_array<3>(in, "bearing_left", iw);
  d.bearing_right = get_array<3>(in, "bearing_right", iw);
  for (const char* key : {"rim_section_left", "rim_section_right"}) {
    if (!in.contains(key)) continue;
    if (!in[key].is_array())
      throw InputError(fmt::format("{}: '{}' must be an array of [x, y, z]", iw, key));
    auto& dst =
        std::string_view(key) == "rim_section_left" ? d.rim_section_left : d.rim_section_right;
    for (std::size_t i = 0; i < in[key].size(); ++i) {
      const json wrap = {{"p", in[key][i]}};
      dst.push_back(get_array<3>(wrap, "p", fmt::format("{}: {}[{}]", iw, key, i)));
    }
  }
  if (!j.contains("modes") || !j["modes"].is_array())
    throw InputError(fmt::format("{}: missing top-level 'modes' array", name));
  const double zero = 0.0, one = 1.0, minus_one = -1.0;
  for (std::size_t i = 0; i < j["modes"].size(); ++i) {
    const json& e = j["modes"][i];
    const std::string w = fmt::format("{}: modes[{}]", name, i);
    if (!e.is_object()) throw InputError(w + ": expected an object");
    check_keys(e,
               {"frequency_hz", "damping_ratio", "harmonic", "kind", "plane", "modal_mass",
                "rim_left", "rim_right", "bearing_left", "bearing_right", "rim_fit_residual"},
               w);
    mw::WheelsetMode m;
    m.frequency_hz = get_number(e, "frequency_hz", w);
    if (!(m.frequency_hz > 0)) throw InputError(w + ": 'frequency_hz' must be > 0");
    m.damping_ratio = get_number(e, "damping_ratio", w, &zero);
    if (!(m.damping_ratio >= 0 && m.damping_ratio < 1))
      throw InputError(w + ": 'damping_ratio' must lie in [0, 1)");
    m.harmonic = static_cast<int>(get_number(e, "harmonic", w, &minus_one));
    const std::string kind = e.value("kind", std::string("other"));
    const auto k = mw::parse_mode_kind(kind);
    if (!k)
      throw InputError(fmt::format(
          "{}: 'kind' is \"{}\", expected bending, umbrella, torsion, axial or other", w, kind));
    m.kind = *k;
    if (e.contains("plane")) {
      const std::string p = e["plane"].is_string() ? e["plane"].get<std::string>() : "";
      if (p == "vertical")
        m.plane = mw::BendingPlane::vertical;
      else if (p == "horizontal")
        m.plane = mw::BendingPlane::horizontal;
      else
        throw InputError(w + ": 'plane' must be \"vertical\" or \"horizontal\"");
    }
    m.modal_mass = get_number(e, "modal_mass", w, &one);
    if (!(m.modal_mass > 0)) throw InputError(w + ": 'modal_mass' must be > 0 kg");
    m.rim_left = get_array<6>(e, "rim_left", w);
    m.rim_right = get_array<6>(e, "rim_right", w);
    m.bearing_left = get_array<3>(e, "bearing_left", w);
    m.bearing_right = get_array<3>(e, "bearing_right", w);
    m.rim_fit_residual = get_number(e, "rim_fit_residual", w, &zero);
    d.modes.push_back(m);
  }
  return d;
}

}  // namespace

mw::WheelsetModalData read_modal_file(const std::filesystem::path& path) {
  check_input_file(path, "a modal JSON file", kMaxJsonBytes);
  std::ifstream in(path);
  if (!in)
    throw InputError(
        fmt::format("{}: cannot open the modal file (expected a JSON file written by "
                    "`railflex modes` or converted as in docs/flexible-wheelset.md)",
                    path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_modal_json(ss.str(), path.string());
}

}  // namespace railflex::io
