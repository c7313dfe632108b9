#include "io/vehicle_file.hpp"

#include <fmt/format.h>

#include <cmath>

#include "io/case_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {
namespace {

enum class Sign { kPositive, kNonNegative, kAny };

double get(const CaseTable& t, std::string_view key, std::string_view unit, Sign sign) {
  const std::string expected = fmt::format("{} in {}",
                                           sign == Sign::kPositive      ? "a number > 0"
                                           : sign == Sign::kNonNegative ? "a number >= 0"
                                                                        : "a number",
                                           unit);
  const double v = t.number(key, expected);
  const bool ok = std::isfinite(v) && (sign == Sign::kAny || (sign == Sign::kPositive && v > 0) ||
                                       (sign == Sign::kNonNegative && v >= 0));
  if (!ok)
    throw InputError(
        fmt::format("{}: key '{}' = {} must be {}", t.where(key), t.full_key(key), v, expected));
  return v;
}

double get_or(const CaseTable& t, std::string_view key, double fallback, std::string_view unit,
              Sign sign) {
  t.number_or(key, fallback);  // records the key as known, even when absent
  return t.has(key) ? get(t, key, unit, sign) : fallback;
}

model::BodyParams body(const CaseTable& t) {
  model::BodyParams b;
  b.mass = get(t, "mass", "kg", Sign::kPositive);
  b.ixx = get(t, "ixx", "kg m^2", Sign::kPositive);
  b.iyy = get(t, "iyy", "kg m^2", Sign::kPositive);
  b.izz = get(t, "izz", "kg m^2", Sign::kPositive);
  return b;
}

model::SpringParams spring(const CaseTable& t) {
  model::SpringParams s;
  s.kx = get(t, "kx", "N/m", Sign::kNonNegative);
  s.ky = get(t, "ky", "N/m", Sign::kNonNegative);
  s.kz = get(t, "kz", "N/m", Sign::kPositive);
  s.cx = get_or(t, "cx", 0.0, "N s/m", Sign::kNonNegative);
  s.cy = get_or(t, "cy", 0.0, "N s/m", Sign::kNonNegative);
  s.cz = get_or(t, "cz", 0.0, "N s/m", Sign::kNonNegative);
  return s;
}

}  // namespace

model::VehicleParams read_vehicle(const CaseTable& v) {
  model::VehicleParams p;
  p.name = v.string_or("name", "vehicle");
  p.gravity = get_or(v, "gravity", 9.81, "m/s^2", Sign::kPositive);

  const CaseTable cb = v.table("carbody");
  p.carbody = body(cb);
  p.carbody_cg_height = get(cb, "cg_height", "m above rail top", Sign::kPositive);
  p.carbody_cg_x = get_or(cb, "cg_x", 0.0, "m forward of the vehicle centre", Sign::kAny);

  const CaseTable bg = v.table("bogie");
  p.bogie = body(bg);
  p.bogie_cg_height = get(bg, "cg_height", "m above rail top", Sign::kPositive);
  p.semi_bogie_centres =
      get(bg, "semi_spacing", "m (half the bogie-centre distance)", Sign::kPositive);

  const CaseTable ws = v.table("wheelset");
  p.wheelset = body(ws);
  p.wheel_radius = get(ws, "radius", "m", Sign::kPositive);
  p.semi_wheelbase = get(ws, "semi_wheelbase", "m (half the bogie wheelbase)", Sign::kPositive);
  p.tape_circle_semi_spacing = get(ws, "tape_circle_semi_spacing", "m", Sign::kPositive);

  const CaseTable pr = v.table("primary");
  p.primary = spring(pr);
  p.primary_semi_spacing = get(pr, "semi_spacing", "m", Sign::kPositive);
  p.primary_height = get_or(pr, "height", p.wheel_radius, "m above rail top", Sign::kPositive);

  const CaseTable se = v.table("secondary");
  p.secondary = spring(se);
  p.secondary_semi_spacing = get(se, "semi_spacing", "m", Sign::kPositive);
  p.secondary_height = get(se, "height", "m above rail top", Sign::kPositive);
  p.secondary_yaw_stiffness = get_or(se, "yaw_stiffness", 0.0, "N m/rad", Sign::kNonNegative);

  if (auto ld = v.optional_table("lateral_damper")) {
    p.lateral_damper_c = get(*ld, "c", "N s/m", Sign::kNonNegative);
    p.lateral_damper_semi_spacing = get_or(*ld, "semi_spacing", 0.0, "m", Sign::kNonNegative);
    p.lateral_damper_height = get_or(*ld, "height", p.secondary_height, "m", Sign::kPositive);
  }
  if (auto yd = v.optional_table("yaw_damper")) {
    p.yaw_damper_c = get(*yd, "c", "N s/m", Sign::kNonNegative);
    p.yaw_damper_semi_spacing = get(*yd, "semi_spacing", "m", Sign::kPositive);
    p.yaw_damper_height = get_or(*yd, "height", p.secondary_height, "m", Sign::kPositive);
  }
  if (auto ar = v.optional_table("anti_roll_bar"))
    p.anti_roll_bar_k = get(*ar, "k_roll", "N m/rad", Sign::kNonNegative);

  try {
    model::validate(p);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: [vehicle]: {}", v.where(), e.what()));
  }
  return p;
}

model::VehicleParams load_vehicle_file(const std::filesystem::path& path,
                                       const std::vector<std::string>& overrides) {
  CaseFile f = CaseFile::load(path);
  f.apply_overrides(overrides);
  model::VehicleParams p = read_vehicle(f.root().table("vehicle"));
  f.check_all_used();
  return p;
}

model::VehicleParams read_case_vehicle(CaseFile& case_file, const std::filesystem::path& base_dir) {
  CaseTable vt = case_file.root().table("vehicle");
  if (vt.has("preset")) {
    std::filesystem::path path =
        vt.string("preset", "a vehicle file path, e.g. cases/vehicles/crh380a.toml");
    if (path.is_relative()) path = base_dir / path;
    if (!std::filesystem::exists(path))
      throw InputError(
          fmt::format("{}: vehicle preset '{}' not found", vt.where("preset"), path.string()));
    CaseFile preset = CaseFile::load(path);
    if (!preset.table().get_as<toml::table>("vehicle"))
      throw InputError(fmt::format("{}: no [vehicle] table", path.string()));
    const InputFile& in = case_file.record_input("vehicle preset", path);
    case_file.erase("vehicle.preset");
    case_file.merge("vehicle", std::move(preset), "vehicle",
                    fmt::format("vehicle: keys the case does not set are from preset\n  {}\n  "
                                "(sha256 {})",
                                in.path.string(), in.sha256));
    vt = case_file.root().table("vehicle");
  }
  return read_vehicle(vt);
}

}  // namespace railflex::io
