#include "io/irregularity_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/input_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {
namespace {

constexpr const char* kHeader = "x,z_left,y_left,z_right,y_right";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

model::TabulatedIrregularity parse_irregularity_csv(std::string_view text, std::string_view name) {
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  bool header = false;
  std::vector<double> xs;
  std::vector<std::array<double, 4>> values;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (!header) {
      std::string h;
      for (char ch : t)
        if (ch != ' ' && ch != '\t') h += ch;
      if (h != kHeader)
        throw InputError(fmt::format("{}:{}: expected the header '{}' (SI units, m), got '{}'",
                                     name, line_no, kHeader, t));
      header = true;
      continue;
    }
    double v[5];
    std::size_t pos = 0;
    int count = 0;
    bool ok = true;
    while (ok && pos <= t.size()) {
      const auto comma = t.find(',', pos);
      const std::string field =
          trim(t.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      if (count >= 5 || field.empty()) {
        ok = false;
        break;
      }
      char* end = nullptr;
      errno = 0;
      v[count] = std::strtod(field.c_str(), &end);
      if (end != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(v[count]))
        ok = false;
      ++count;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (!ok || count != 5)
      throw InputError(fmt::format(
          "{}:{}: expected 5 comma-separated numbers (x, z_left, y_left, z_right, y_right in m), "
          "got '{}'",
          name, line_no, t));
    if (!xs.empty() && !(v[0] > xs.back()))
      throw InputError(fmt::format("{}:{}: x = {} must be larger than the previous x = {}", name,
                                   line_no, v[0], xs.back()));
    xs.push_back(v[0]);
    values.push_back({v[1], v[3], v[2], v[4]});  // internal order z_l, z_r, y_l, y_r
  }
  if (!header)
    throw InputError(fmt::format("{}: empty file (expected the header '{}')", name, kHeader));
  if (xs.size() < 3)
    throw InputError(fmt::format("{}: need at least 3 data rows, found {}", name, xs.size()));
  return model::TabulatedIrregularity::from_values(xs, values);
}

model::TabulatedIrregularity read_irregularity_csv(const std::filesystem::path& path) {
  check_input_file(path, "an irregularity CSV file x,z_left,y_left,z_right,y_right", kMaxCsvBytes);
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open irregularity file", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return parse_irregularity_csv(s.str(), path.string());
}

}  // namespace railflex::io
