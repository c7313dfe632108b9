#include "io/measurement_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/input_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  std::string item;
  while (std::getline(in, item, ',')) f.push_back(item);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

// Header names may carry a unit: "ab1l_acc_z [m/s^2]" matches "ab1l_acc_z".
std::string bare(const std::string& s) {
  std::string b = s.substr(0, s.find(" ["));
  b.erase(0, b.find_first_not_of(" \t\r"));
  b.erase(b.find_last_not_of(" \t\r") + 1);
  return b;
}

}  // namespace

MeasuredSeries read_measurement_csv(const std::filesystem::path& path,
                                    const std::vector<std::string>& channels, double t_begin,
                                    double t_end) {
  check_input_file(path, "a measured CSV file t,<channel>,...", kMaxCsvBytes);
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the measurement file", path.string()));
  std::string line;
  if (!std::getline(in, line))
    throw InputError(
        fmt::format("{}: empty file (expected a header row: t,<channel>,...)", path.string()));
  const auto header = split_fields(line);
  if (header.empty() || bare(header[0]) != "t")
    throw InputError(fmt::format("{}:1: the first column must be the time `t` [s], found \"{}\"",
                                 path.string(), header.empty() ? "" : header[0]));
  std::vector<std::size_t> col;
  for (const auto& ch : channels) {
    const auto it = std::find_if(header.begin(), header.end(),
                                 [&](const std::string& h) { return bare(h) == ch; });
    if (it == header.end())
      throw InputError(fmt::format("{}:1: no column \"{}\" in the header", path.string(), ch));
    col.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  MeasuredSeries m;
  m.columns.resize(channels.size());
  auto number = [&](const std::string& field, long line_no, const std::string& name) {
    const char* s = field.c_str();
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    while (end && (*end == ' ' || *end == '\r')) ++end;
    if (field.empty() || end == s || *end != '\0')
      throw InputError(fmt::format("{}:{}: column \"{}\": \"{}\" is not a number", path.string(),
                                   line_no, name, field));
    if (!std::isfinite(v))
      throw InputError(fmt::format(
          "{}:{}: column \"{}\": \"{}\" is not a finite number (a gap in a record must be cut "
          "out with --t-begin/--t-end, not written as NaN or inf)",
          path.string(), line_no, name, field));
    return v;
  };
  if (!(t_begin <= t_end) || std::isnan(t_begin) || std::isnan(t_end))
    throw InputError(fmt::format("{}: the time window [{}, {}] s is not a range of times",
                                 path.string(), t_begin, t_end));
  long line_no = 1, rows = 0;
  double t_prev = -1e300, t_first = 0.0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto f = split_fields(line);
    if (f.size() < header.size())
      throw InputError(fmt::format("{}:{}: {} fields, the header has {}", path.string(), line_no,
                                   f.size(), header.size()));
    const double t = number(f[0], line_no, "t");
    if (!(t > t_prev))
      throw InputError(fmt::format("{}:{}: time {} does not increase", path.string(), line_no, t));
    t_prev = t;
    if (rows++ == 0) t_first = t;
    if (t < t_begin || t > t_end) continue;
    m.times.push_back(t);
    for (std::size_t k = 0; k < col.size(); ++k)
      m.columns[k].push_back(number(f[col[k]], line_no, channels[k]));
  }
  if (rows == 0)
    throw InputError(
        fmt::format("{}: no data rows after the header (expected rows t,<channel>,... of numbers)",
                    path.string()));
  if (m.times.empty())
    throw InputError(
        fmt::format("{}: none of its {} samples ({} to {} s) lies in the time window [{}, {}] s",
                    path.string(), rows, t_first, t_prev, t_begin, t_end));
  return m;
}

}  // namespace railflex::io
