// The catalogue of bad inputs (docs/bad-inputs.md) as a test: every row of its table is run
// as `railflex <command>` and must exit with its code and print its message. The files the
// rows name under $T are made here, as the page lists them.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "io/modal_file.hpp"
#include "support/cli_runner.hpp"
#include "support/modal_data.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kSrc = RAILFLEX_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size())
    s.replace(at, from.size(), to);
  return s;
}

// The 60E1 head points (y z in mm) of cases/profiles, with `edit` applied to each (row index,
// y, z).
template <class Edit>
std::string rail_points(Edit edit) {
  std::istringstream in(slurp(kSrc + "/cases/profiles/rail_60E1_head_computed.txt"));
  std::ostringstream out;
  int row = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    double y = 0, z = 0;
    std::istringstream(line) >> y >> z;
    ++row;
    edit(row, y, z);
    out << y << ' ' << z << '\n';
  }
  return out.str();
}

// The fixture files of docs/bad-inputs.md in a fresh directory.
fs::path make_fixtures() {
  const fs::path t = fs::temp_directory_path() / "railflex_bad_inputs";
  fs::remove_all(t);
  fs::create_directories(t);
  write(t / "syntax.toml", "[vehicle\n");
  write(t / "novehicle.toml", "[run]\nspeed = 50.0\n");
  write(t / "zigzag.txt", "0 0\n10 1\n5 2\n15 3\n12 4\n20 5\n");
  write(t / "two-points.txt", "0 0\n1 1\n");
  write(t / "empty.txt", "");
  write(t / "spike-rail.txt", rail_points([](int row, double&, double& z) {
          if (row == 470) z += 5.0;  // at the crown
        }));
  write(t / "flipped-rail.txt", rail_points([](int, double&, double& z) { z = -z; }));
  write(t / "nopoints.prw", "header.begin\n  type = 1\nheader.end\n");
  write(t / "badpoint.prw", "point.begin\n 1 x\npoint.end\n");
  write(t / "badflag.prw", "header.begin\n  type = 1\n  inversion = 1555555555\nheader.end\n");
  write(t / "dr-commas.txt", ",\n,,\n");
  // One bending mode with the interface on the CRH tape circles (+-0.7465 m, r0 0.43 m).
  const std::string ok = railflex::io::modal_data_to_json(
      railflex::testing::one_mode_modal_data(0.7465, 0.43, 1.0, 0.0, {0.0, 0.0, 0.0}));
  write(t / "modes-ok.json", ok);
  write(t / "modes-typo.json", replace_all(ok, "\"damping_ratio\"", "\"damping_ration\""));
  write(t / "modal-trunc.json", "{\"modes\": [");
  write(t / "modal-array.json", "[1,2]");
  write(t / "modal-kind-type.json", replace_all(ok, "\"kind\": \"bending\"", "\"kind\": 5"));
  write(t / "ok.csv", "t,a\n0,1\n0.001,2\n0.002,3\n");
  write(t / "nan.csv", "t,a\n0,1\n0.001,nan\n0.002,2\n");
  write(t / "inf.csv", "t,a\n0,1\n0.001,inf\n");
  write(t / "header-only.csv", "t,a\n");
  write(t / "time-repeat.csv", "t,a\n0,1\n0,2\n");
  write(t / "no-t.csv", "x,a\n0,1\n");
  write(t / "short-row.csv", "t,a\n0,1\n0.001\n");
  write(t / "zero.csv", "t,a\n0,0\n0.001,0\n0.002,0\n");
  const std::string h = "x,z_left,y_left,z_right,y_right\n";
  write(t / "irr-short.csv", h + "0,0,0,0,0\n");
  write(t / "irr-header.csv", "x,z\n0,0\n");
  write(t / "irr-nan.csv", h + "0,0,0,0,0\n1,a,0,0,0\n2,0,0,0,0\n");
  write(t / "irr-order.csv", h + "0,0,0,0,0\n2,0,0,0,0\n1,0,0,0,0\n");
  write(t / "dr-short.txt", "0 0\n0.001 0.0001\n");
  write(t / "dr-bad.txt", "# y dr\n0 x\n");
  // $M: the example case reading the modal file instead of the built-in FE.
  std::string m = slurp(kSrc + "/cases/examples/rigid-irr1-300-model4.toml");
  m = replace_all(m, "\"../", "\"" + kSrc + "/cases/");
  m = std::regex_replace(m, std::regex("geometry = \"[^\"]*wheelsets/crh380a.toml\"[^\n]*"),
                         "modal_file = \"modes-ok.json\"");
  write(t / "modal-case.toml", m);
  return t;
}

struct Row {
  std::string number, input, command, message;
  int code = 0;
};

std::vector<Row> catalogue() {
  const std::string doc = slurp(kSrc + "/docs/bad-inputs.md");
  const auto begin = doc.find("<!-- catalogue begin -->"), end = doc.find("<!-- catalogue end -->");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  std::istringstream in(doc.substr(begin, end - begin));
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0 || line.rfind("| #", 0) == 0) continue;
    std::vector<std::string> cells;
    std::istringstream cs(line.substr(1));
    for (std::string c; std::getline(cs, c, '|');) {
      c.erase(0, c.find_first_not_of(' '));
      c.erase(c.find_last_not_of(' ') + 1);
      cells.push_back(c);
    }
    REQUIRE(cells.size() >= 5);
    auto code_text = [](std::string s) { return s.size() >= 2 ? s.substr(1, s.size() - 2) : s; };
    rows.push_back(
        {cells[0], cells[1], code_text(cells[2]), code_text(cells[4]), std::stoi(cells[3])});
  }
  return rows;
}

void check_rows(std::size_t first, std::size_t last) {
  static const fs::path t = make_fixtures();
  const auto rows = catalogue();
  REQUIRE(rows.size() >= 60);
  for (std::size_t i = first; i < rows.size() && i <= last; ++i) {
    const Row& r = rows[i];
    std::string cmd = r.command;
    const std::pair<const char*, std::string> vars[] = {
        {"$E", kSrc + "/cases/examples/rigid-irr1-300-model4.toml"},
        {"$S", kSrc + "/cases/paper/sleeper-300-model1.toml"},
        {"$P", kSrc + "/cases/paper/psd-300-model1.toml"},
        {"$W", kSrc + "/cases/wheelsets/crh380a.toml"},
        {"$K", kSrc + "/cases/tracks/zhai-ballasted-0.6.toml"},
        {"$M", (t / "modal-case.toml").string()},
        {"$T", t.string()}};
    for (const auto& [k, v] : vars) cmd = replace_all(cmd, k, v);
    INFO("#" << r.number << " " << r.input << ": railflex " << cmd);
    const auto run = railflex::testing::run_cli(cmd);
    INFO(run.err);
    CHECK(run.code == r.code);
    CHECK_THAT(run.err, Contains(r.message));
  }
}

}  // namespace

TEST_CASE("bad inputs: case files and case keys (docs/bad-inputs.md rows 1-32)",
          "[cli][bad-inputs]") {
  check_rows(0, 31);
}

TEST_CASE("bad inputs: profiles and modal JSON (docs/bad-inputs.md rows 33-45)",
          "[cli][bad-inputs]") {
  check_rows(32, 44);
}

TEST_CASE("bad inputs: measured records and identify options (docs/bad-inputs.md rows 46-62)",
          "[cli][bad-inputs]") {
  check_rows(45, 61);
}

TEST_CASE("bad inputs: irregularity CSV, the dr table and command options (rows 63 on)",
          "[cli][bad-inputs]") {
  check_rows(62, 1000);
}
