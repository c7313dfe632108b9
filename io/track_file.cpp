#include "io/track_file.hpp"

#include <fmt/format.h>

#include <cmath>

#include "io/case_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {
namespace {

struct Reader {
  CaseTable t;
  double positive(std::string_view key, std::string_view what) const {
    const double v = t.number(key, what);
    if (!(v > 0.0))
      throw InputError(
          fmt::format("{}: key '{}' = {} must be {} > 0", t.where(key), t.full_key(key), v, what));
    return v;
  }
  double non_negative(std::string_view key, std::string_view what) const {
    const double v = t.number(key, what);
    if (!(v >= 0.0))
      throw InputError(
          fmt::format("{}: key '{}' = {} must be {} >= 0 (a negative value is not physical)",
                      t.where(key), t.full_key(key), v, what));
    return v;
  }
  model::TrackSpring spring(std::string_view k, std::string_view c, std::string_view kwhat,
                            std::string_view cwhat) const {
    return {non_negative(k, kwhat), non_negative(c, cwhat)};
  }
  int count(std::string_view key, int min, std::string_view what) const {
    const double v = t.number(key, what);
    if (v != std::floor(v) || v < min)
      throw InputError(fmt::format("{}: key '{}' = {} must be {} (an integer >= {})", t.where(key),
                                   t.full_key(key), v, what, min));
    return static_cast<int>(v);
  }
};

// A section value: the track file's [rail] table overrides the section file.
double section_value(const CaseTable& rail, const CaseTable& section, std::string_view key,
                     std::string_view what, bool allow_zero) {
  if (rail.has(key) && section.has(key)) section.number(key);  // overridden: still read
  const CaseTable& t = rail.has(key) ? rail : section;
  const double v = t.number(key, what);
  if (!(allow_zero ? v >= 0.0 : v > 0.0))
    throw InputError(fmt::format("{}: key '{}' = {} must be {} {}", t.where(key), t.full_key(key),
                                 v, what, allow_zero ? ">= 0" : "> 0"));
  return v;
}

model::TrackParams read(CaseFile& file, const std::filesystem::path& base_dir) {
  CaseTable root = file.root();
  model::TrackParams p;
  p.name = root.string_or("name", file.path().stem().string());

  const CaseTable rail = root.table("rail");
  const std::string section_rel =
      rail.string("section", "a rail section file, e.g. \"rails/chn60.toml\"");
  const std::filesystem::path section_path = base_dir / section_rel;
  if (!std::filesystem::exists(section_path))
    throw InputError(fmt::format("{}: key 'rail.section': rail section file '{}' not found",
                                 rail.where("section"), section_path.string()));
  CaseFile sf = CaseFile::load(section_path);
  const CaseTable sec = sf.root();
  model::RailSection& r = p.rail;
  r.name = rail.has("name") ? rail.string("name") : sec.string("name", "the section name");
  r.youngs_modulus = section_value(rail, sec, "youngs_modulus", "a Young's modulus in Pa", false);
  r.poisson_ratio = section_value(rail, sec, "poisson_ratio", "a Poisson ratio", false);
  if (r.poisson_ratio >= 0.5) {
    const CaseTable& t = rail.has("poisson_ratio") ? rail : sec;
    throw InputError(fmt::format("{}: key '{}' = {} must be a Poisson ratio < 0.5",
                                 t.where("poisson_ratio"), t.full_key("poisson_ratio"),
                                 r.poisson_ratio));
  }
  r.mass_per_length =
      section_value(rail, sec, "mass_per_length", "a mass per length in kg/m", false);
  r.area = section_value(rail, sec, "area", "an area in m^2", false);
  r.i_vertical = section_value(rail, sec, "i_vertical", "a second moment of area in m^4", false);
  r.i_lateral = section_value(rail, sec, "i_lateral", "a second moment of area in m^4", false);
  r.torsion_constant =
      section_value(rail, sec, "torsion_constant", "a torsion constant in m^4", false);
  r.polar_moment = section_value(rail, sec, "polar_moment", "a polar moment of area in m^4", false);
  r.shear_coefficient_vertical =
      section_value(rail, sec, "shear_coefficient_vertical", "a shear coefficient", false);
  r.shear_coefficient_lateral =
      section_value(rail, sec, "shear_coefficient_lateral", "a shear coefficient", false);
  r.centroid_height = section_value(rail, sec, "centroid_height", "a height in m", true);
  r.height = section_value(rail, sec, "height", "a rail height in m", true);
  sf.check_all_used();

  const Reader rr{rail};
  p.rail_half_spacing = rr.positive("half_spacing", "a lateral distance in m");
  p.rail_loss_factor = rail.number_or("loss_factor", 0.0);
  const std::string beam = rail.string_or("beam", "timoshenko");
  if (beam == "euler-bernoulli")
    p.rail_beam = model::TrackParams::Beam::kEulerBernoulli;
  else if (beam != "timoshenko")
    throw InputError(
        fmt::format("{}: rail.beam = \"{}\": expected \"timoshenko\" or "
                    "\"euler-bernoulli\"",
                    rail.where("beam"), beam));
  p.rail_loss_frequency = rail.number_or("loss_frequency", 1000.0);

  const Reader sl{root.table("sleeper")};
  p.sleeper_spacing = sl.positive("spacing", "a sleeper spacing in m");
  p.sleeper_count = sl.count("count", 2, "a number of sleepers");
  p.sleeper_mass = sl.positive("mass", "a sleeper mass in kg");
  p.sleeper_roll_inertia = sl.positive("roll_inertia", "a roll inertia in kg m^2");

  const bool has_length = rail.has("element_length");
  const bool has_count = rail.has("elements_per_bay");
  if (has_length && has_count)
    throw InputError(
        fmt::format("{}: give either 'rail.element_length' or 'rail.elements_per_bay', not both",
                    rail.where("element_length")));
  if (has_length) {
    const double le = rr.positive("element_length", "an element length in m");
    if (le > p.sleeper_spacing * (1.0 + 1e-12))
      throw InputError(
          fmt::format("{}: key 'rail.element_length' = {} m is longer than a sleeper bay "
                      "(sleeper.spacing = {} m)",
                      rail.where("element_length"), le, p.sleeper_spacing));
    const double n = std::round(p.sleeper_spacing / le);
    if (std::abs(n * le - p.sleeper_spacing) > 1e-9 * p.sleeper_spacing)
      throw InputError(
          fmt::format("{}: key 'rail.element_length' = {} m must divide the sleeper spacing {} m "
                      "into whole elements",
                      rail.where("element_length"), le, p.sleeper_spacing));
    p.elements_per_bay = static_cast<int>(n);
  } else if (has_count) {
    p.elements_per_bay = rr.count("elements_per_bay", 1, "a number of elements per bay");
  } else {
    p.elements_per_bay = 3;  // issue default: 3 elements per sleeper bay
    rail.number_or("elements_per_bay", 3.0);
    rail.number_or("element_length", 0.0);
  }

  const Reader pad{root.table("pad")};
  p.pad_vertical = pad.spring("kz", "cz", "a stiffness in N/m", "a damping in N s/m");
  p.pad_lateral = pad.spring("ky", "cy", "a stiffness in N/m", "a damping in N s/m");
  p.pad_roll = pad.spring("k_roll", "c_roll", "a rotational stiffness in N m/rad",
                          "a rotational damping in N m s/rad");

  const Reader bal{root.table("ballast")};
  p.ballast_mass = bal.positive("mass", "a ballast block mass in kg");
  p.ballast_vertical = bal.spring("kz", "cz", "a stiffness in N/m", "a damping in N s/m");
  p.ballast_shear = bal.spring("shear_k", "shear_c", "a stiffness in N/m", "a damping in N s/m");
  p.ballast_shear_transverse = bal.spring("transverse_shear_k", "transverse_shear_c",
                                          "a stiffness in N/m", "a damping in N s/m");
  p.ballast_lateral = bal.spring("ky", "cy", "a stiffness in N/m", "a damping in N s/m");

  const Reader sub{root.table("subgrade")};
  p.subgrade = sub.spring("kz", "cz", "a stiffness in N/m", "a damping in N s/m");

  const Reader ends{root.table("ends")};
  p.ends.length = ends.non_negative("damping_zone_length", "a length in m");
  p.ends.max_damping = ends.non_negative("max_damping", "a damping per rail length in N s/m^2");

  file.check_all_used();
  try {
    model::validate(p);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", file.path().string(), e.what()));
  }
  return p;
}

}  // namespace

model::TrackParams read_track_file(const std::filesystem::path& path,
                                   const std::vector<std::string>& overrides) {
  if (!std::filesystem::exists(path))
    throw InputError(fmt::format("track file '{}' not found", path.string()));
  CaseFile file = CaseFile::load(path);
  file.apply_overrides(overrides);
  return read(file, path.parent_path());
}

model::TrackParams parse_track_text(const std::string& text, const std::filesystem::path& name,
                                    const std::filesystem::path& base_dir,
                                    const std::vector<std::string>& overrides) {
  CaseFile file = CaseFile::parse(text, name);
  file.apply_overrides(overrides);
  return read(file, base_dir);
}

}  // namespace railflex::io
