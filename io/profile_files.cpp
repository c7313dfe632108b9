#include "io/profile_files.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/case_file.hpp"
#include "io/input_file.hpp"
#include "model/common/errors.hpp"
#include "model/profiles/standard_profiles.hpp"

namespace railflex::io {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::ifstream open(const std::filesystem::path& path) {
  check_input_file(path, "a SIMPACK .prw/.prr or two-column y z [mm] profile file",
                   kMaxProfileBytes);
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open profile file '" + path.string() +
                     "': expected a readable SIMPACK .prw/.prr or two-column y z [mm] file");
  return in;
}

// Parses "y z [weight]"; false if the line does not start with two numbers.
bool two_numbers(const std::string& line, double& y, double& z) {
  std::istringstream ls(line);
  std::string rest;
  if (!(ls >> y >> z)) return false;
  if (ls >> rest) {  // a third column must be a number (SIMPACK weight)
    char* end = nullptr;
    std::strtod(rest.c_str(), &end);
    if (end == rest.c_str()) return false;
  }
  return std::isfinite(y) && std::isfinite(z);
}

bool is_file_spec(const std::string& spec) {
  return spec.find('/') != std::string::npos || spec.find('.') != std::string::npos ||
         std::filesystem::exists(spec);
}

std::string extension(const std::string& spec) {
  return lower(std::filesystem::path(spec).extension().string());
}

}  // namespace

ProfilePoints read_simpack_profile(const std::filesystem::path& path) {
  std::ifstream in = open(path);
  const std::string name = path.string();
  ProfilePoints p;
  double shift_y = 0, shift_z = 0, rotate = 0, len_f = 1000.0, dist_min = 0;
  double by_min = 1, by_max = 0, bz_min = 1, bz_max = 0;
  int mirror_y = 0, mirror_z = 0, inversion = 0;
  bool in_points = false, seen_points = false;
  std::vector<double> y, z;
  std::vector<std::string> labels;
  std::string raw;
  for (int line_no = 1; std::getline(in, raw); ++line_no) {
    const std::string where = name + ":" + std::to_string(line_no);
    std::string line = trim(raw);
    if (line.empty() || line[0] == '!') continue;
    line = trim(line.substr(0, line.find('!')));
    if (line == "point.begin") {
      in_points = seen_points = true;
      continue;
    }
    if (line == "point.end") {
      in_points = false;
      continue;
    }
    if (in_points) {
      double a, b;
      if (!two_numbers(line, a, b))
        throw InputError(where + ": expected a profile point 'y z [weight]' (numbers), got '" +
                         line + "'");
      y.push_back(a);
      z.push_back(b);
      labels.push_back(where);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;  // block markers such as header.begin
    const std::string key = trim(line.substr(0, eq)), val = trim(line.substr(eq + 1));
    auto number = [&]() {
      char* end = nullptr;
      const double v = std::strtod(val.c_str(), &end);
      if (end == val.c_str() || !std::isfinite(v))
        throw InputError(where + ": " + key + " = '" + val + "': expected a number");
      return v;
    };
    // A mode flag: 0 or 1 (SIMPACK's profile header); anything else would not fit an int.
    auto flag = [&]() {
      const double v = number();
      if (v != 0.0 && v != 1.0)
        throw InputError(where + ": " + key + " = '" + val + "': expected 0 or 1");
      return static_cast<int>(v);
    };
    if (key == "type" && p.simpack_type < 0 && !seen_points) {
      const double v = number();
      if (v != std::floor(v) || std::abs(v) > 1e6)
        throw InputError(where + ": type = '" + val + "': expected an integer (1: wheel, 0: rail)");
      p.simpack_type = static_cast<int>(v);
    } else if (key == "shift.y")
      shift_y = number();
    else if (key == "shift.z")
      shift_z = number();
    else if (key == "rotate")
      rotate = number();
    else if (key == "bound.y.min")
      by_min = number();
    else if (key == "bound.y.max")
      by_max = number();
    else if (key == "bound.z.min")
      bz_min = number();
    else if (key == "bound.z.max")
      bz_max = number();
    else if (key == "mirror.y")
      mirror_y = flag();
    else if (key == "mirror.z")
      mirror_z = flag();
    else if (key == "inversion")
      inversion = flag();
    else if (key == "units.len.f")
      len_f = number();
    else if (key == "point.dist.min")
      dist_min = number();
  }
  if (!seen_points || in_points)
    throw InputError(name + ": expected a SIMPACK profile with a point.begin ... point.end block");
  if (rotate != 0.0)
    throw InputError(name + ": rotate = " + std::to_string(rotate) +
                     " is not supported; expected rotate = 0 (give the inclination with "
                     "--rail-file-inclination instead)");
  if (!(len_f > 0.0)) throw InputError(name + ": units.len.f must be positive");
  // Processing in SIMPACK's numbered order: 1 minimum distance, 2 shift,
  // 4 bounds (active when min < max), 5 mirror, 6 inversion, 7 units.
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (dist_min > 0.0 && !p.y.empty() && std::hypot(y[i] - y[i - 1], z[i] - z[i - 1]) < dist_min)
      continue;
    double a = y[i] + shift_y, b = z[i] + shift_z;
    if (by_min < by_max && (a < by_min || a > by_max)) continue;
    if (bz_min < bz_max && (b < bz_min || b > bz_max)) continue;
    if (mirror_y) a = -a;
    if (mirror_z) b = -b;
    p.y.push_back(a / len_f);
    p.z.push_back(b / len_f);
    p.labels.push_back(labels[i]);
  }
  if (inversion) {
    std::reverse(p.y.begin(), p.y.end());
    std::reverse(p.z.begin(), p.z.end());
    std::reverse(p.labels.begin(), p.labels.end());
  }
  model::check_profile_points(p.y, p.z, name, p.labels);
  return p;
}

ProfilePoints read_two_column_mm(const std::filesystem::path& path) {
  std::ifstream in = open(path);
  const std::string name = path.string();
  ProfilePoints p;
  std::string raw;
  for (int line_no = 1; std::getline(in, raw); ++line_no) {
    std::string line = trim(raw.substr(0, std::min(raw.find('#'), raw.find('!'))));
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    double a, b;
    if (!two_numbers(line, a, b))
      throw InputError(name + ":" + std::to_string(line_no) +
                       ": expected two numbers 'y z' in mm, got '" + trim(raw) + "'");
    p.y.push_back(a * 1e-3);
    p.z.push_back(b * 1e-3);
    p.labels.push_back(name + ":" + std::to_string(line_no));
  }
  model::check_profile_points(p.y, p.z, name, p.labels);
  return p;
}

model::WheelProfile load_wheel_profile(const std::string& spec) {
  const std::string key = lower(spec);
  if (key == "s1002") return model::s1002_wheel();
  if (key == "cone-1:40") return model::conical_wheel(1.0 / 40.0);
  if (key == "cone-1:20") return model::conical_wheel(1.0 / 20.0);
  if (key.rfind("cone:", 0) == 0) {
    char* end = nullptr;
    const double slope = std::strtod(spec.c_str() + 5, &end);
    if (end == spec.c_str() + 5 || *end != '\0')
      throw InputError("--wheel " + spec + ": expected cone:<slope>, e.g. cone:0.025");
    return model::conical_wheel(slope);
  }
  if (!is_file_spec(spec))
    throw InputError("--wheel: unknown wheel profile '" + spec +
                     "'; expected S1002, cone-1:40, cone-1:20, cone:<slope>, or a file (.prw, "
                     "or two columns y z in mm)");
  ProfilePoints p;
  if (extension(spec) == ".prw" || extension(spec) == ".prr") {
    p = read_simpack_profile(spec);
    if (p.simpack_type == 0)
      throw InputError(spec +
                       ": header type = 0 marks a rail profile; expected a wheel profile "
                       "(type = 1) for --wheel");
  } else {
    p = read_two_column_mm(spec);
  }
  return model::make_wheel_profile(std::filesystem::path(spec).filename().string(), p.y, p.z, spec);
}

model::RailProfile load_rail_profile(const std::string& spec, double inclination,
                                     std::optional<double> file_inclination) {
  const std::string key = lower(spec);
  if (key == "60e1" || key == "uic60") return model::rail_60e1(inclination);
  if (key == "60e2") return model::rail_60e2(inclination);
  if (!is_file_spec(spec))
    throw InputError("--rail: unknown rail profile '" + spec +
                     "'; expected 60E1, UIC60, 60E2, or a file (.prr, or two columns y z in mm)");
  ProfilePoints p;
  if (extension(spec) == ".prr" || extension(spec) == ".prw") {
    p = read_simpack_profile(spec);
    if (p.simpack_type == 1)
      throw InputError(spec +
                       ": header type = 1 marks a wheel profile; expected a rail profile "
                       "(type = 0) for --rail");
    for (double& z : p.z) z = -z;  // SIMPACK z down -> z up
  } else {
    p = read_two_column_mm(spec);
  }
  if (!file_inclination)
    throw InputError("--rail " + spec +
                     ": a rail profile file must say how it is already inclined: add "
                     "--rail-file-inclination 0 for an upright head or 0.025 for a head that is "
                     "pre-inclined 1:40 (so that it is not inclined twice)");
  return model::make_rail_profile(std::filesystem::path(spec).filename().string(), p.y, p.z,
                                  *file_inclination, inclination, spec);
}

model::TrackGeometry load_track_geometry(const std::filesystem::path& path) {
  CaseFile file = CaseFile::load(path);
  CaseTable root = file.root();
  model::TrackGeometry g;
  CaseTable track = root.table("track");
  g.gauge = track.number("gauge", "the gauge in m, 14 mm below the rail top");
  g.inclination = track.number("inclination", "the rail cant as a slope, e.g. 0.025");
  CaseTable ws = root.table("wheelset");
  g.flange_back = ws.number("flange_back", "the back-to-back distance in m");
  g.tape_offset = ws.number("tape_offset", "the tape circle's distance from the wheel back in m");
  g.r0 = ws.number("r0", "the nominal rolling radius in m");
  file.check_all_used();
  g.validate(path.string().c_str());
  return g;
}

}  // namespace railflex::io

namespace railflex::io {

DrTable read_dr_table(const std::filesystem::path& path) {
  check_input_file(path, "a --dr-table file with two columns y [m] and dr [m]", kMaxCsvBytes);
  std::ifstream in(path);
  const std::string name = path.string();
  if (!in)
    throw InputError("--dr-table: cannot open '" + name +
                     "'; expected a file with two columns y [m] and dr [m]");
  DrTable t;
  std::size_t col_y = 0, col_dr = 1;
  bool header_seen = false;
  std::string raw;
  for (int line_no = 1; std::getline(in, raw); ++line_no) {
    std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    std::vector<std::string> fields;
    for (std::string f; ls >> f;) fields.push_back(f);
    // A row of separators only (",", as a spreadsheet writes an empty row) is blank.
    if (fields.empty()) continue;
    auto parse = [&](const std::string& f, double& v) {
      char* end = nullptr;
      v = std::strtod(f.c_str(), &end);
      return end != f.c_str() && *end == '\0' && std::isfinite(v);
    };
    double probe;
    if (!header_seen && t.y.empty() && !parse(fields[0], probe)) {
      header_seen = true;  // a header: find named columns y and dr if present
      // Keep empty fields of a CSV header in their positions.
      std::vector<std::string> names;
      std::string cell;
      std::istringstream cs(trim(raw));
      while (std::getline(cs, cell, ',')) names.push_back(trim(cell));
      if (names.size() < 2) names = fields;
      auto find = [&](const char* n) {
        return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
      };
      if (find("y") < names.size() && find("dr") < names.size()) {
        col_y = find("y");
        col_dr = find("dr");
      }
      continue;
    }
    // Split on commas when the file is a CSV so that empty fields keep their place.
    std::vector<std::string> cells;
    if (raw.find(',') != std::string::npos) {
      std::string cell;
      std::istringstream cs(trim(raw));
      while (std::getline(cs, cell, ',')) cells.push_back(trim(cell));
    } else {
      cells = fields;
    }
    double y, dr;
    if (cells.size() <= std::max(col_y, col_dr) || !parse(cells[col_y], y) ||
        !parse(cells[col_dr], dr))
      throw InputError(name + ":" + std::to_string(line_no) +
                       ": expected numbers for y [m] and dr [m], got '" + trim(raw) + "'");
    if (!t.y.empty() && !(y > t.y.back()))
      throw InputError(name + ":" + std::to_string(line_no) +
                       ": y must increase strictly from row to row (got " + cells[col_y] +
                       " after " + std::to_string(t.y.back()) + ")");
    t.y.push_back(y);
    t.dr.push_back(dr);
  }
  if (t.y.size() < 2) throw InputError(name + ": expected at least two rows of y [m] and dr [m]");
  return t;
}

}  // namespace railflex::io
