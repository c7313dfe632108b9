// `railflex run`: bad input exits 2 before any simulation with a message naming the key;
// --check validates the paper cases.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/case_file.hpp"
#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
namespace fs = std::filesystem;

namespace {

// Evaluated on first use, after the test main has set a per-process TMPDIR.
const fs::path& scratch_dir() {
  static const fs::path dir = fs::temp_directory_path() / "railflex_run_cli_test";
  return dir;
}

using Run = railflex::testing::CliRun;
using railflex::testing::run_cli;
Run run(const std::string& args) { return run_cli(args); }

const std::string kCase = std::string(RAILFLEX_SOURCE_DIR) + "/cases/paper/sleeper-300-model1.toml";

}  // namespace

TEST_CASE("railflex run --check: the paper cases are valid", "[cli][run]") {
  for (const char* name :
       {"sleeper-300-model1", "sleeper-300-model2", "sleeper-300-model3", "sleeper-300-model4",
        "irr1-300-model1", "irr1-300-model2", "irr1-300-model4", "irr2-300-model1",
        "irr2-300-model2", "irr2-300-model4"}) {
    const Run r =
        run(std::string("run --check ") + RAILFLEX_SOURCE_DIR + "/cases/paper/" + name + ".toml");
    INFO(name << ": " << r.err);
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Contains("OK"));
  }
}

TEST_CASE("railflex run: bad input exits 2 and writes nothing", "[cli][run]") {
  const fs::path out = scratch_dir() / "out_bad";
  fs::remove_all(out);
  Run r = run("run " + kCase + " --out " + out.string() + " --set run.speed=-1");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("run.speed must be in [0.1, 200] m/s"));
  r = run("run " + kCase + " --out " + out.string() + " --set run.sped=80");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("run.sped"));
  // A fixed track too short for the run (a moving window has no such limit).
  r = run("run " + kCase + " --out " + out.string() + " --t-end 3 --set 'track.window=\"fixed\"'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("too short"));
  // --set forms that cannot address a value.
  r = run("run " + kCase + " --out " + out.string() + " --set 'wheelset.modes[4]=2'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--set 'wheelset.modes[4]=2'") && Contains("no array 'modes'"));
  r = run("run " + kCase + " --out " + out.string() + " --set 'run.speed[x]=2'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("'[x]' is not an array index"));
  r = run("run " + std::string(RAILFLEX_SOURCE_DIR) + "/cases/paper/no-such-case.toml --out " +
          out.string());
  CHECK(r.code == 2);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("railflex run --solver: any integrator runs a case, a bad name exits 2", "[cli][run]") {
  const std::string rigid =
      std::string(RAILFLEX_SOURCE_DIR) + "/cases/examples/rigid-irr1-300-model4.toml";
  const fs::path out = scratch_dir() / "out_solver";
  fs::remove_all(out);
  Run r = run("run " + rigid + " --out " + out.string() + " --solver zhia --set wheelset.model=1");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("solver.name = \"zhia\": unknown integrator, expected one of"));
  CHECK_FALSE(fs::exists(out / "timeseries.csv"));
  r = run("run " + rigid + " --out " + out.string() + " --solver zhai --set wheelset.model=1");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("solver.step is required"));
  r = run("run " + rigid + " --quiet --out " + out.string() +
          " --solver zhai --set solver.step=2e-5 --set wheelset.model=1 --t-end 0.01"
          " --set run.transient=0");
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  std::ifstream in(out / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK_THAT(ss.str(), Contains("\"zhai\""));
  CHECK(fs::exists(out / "timeseries.csv"));
}

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The resolved case of a run directory, parsed.
railflex::io::CaseFile resolved(const fs::path& dir) {
  return railflex::io::CaseFile::load(dir / "case.resolved.toml");
}

}  // namespace

TEST_CASE("railflex run: the resolved case alone reruns bit-identically and resolves to itself",
          "[cli][run][resolved]") {
  // Rigid rails, a few ms, Model IV (modes from the wheelset FE file, which the resolved case
  // holds inline): the paper-like example plus a measured irregularity (a copy the test can
  // edit) and a wheel profile file, so that every kind of preset and file reference is exercised.
  const fs::path dir = scratch_dir() / "resolved";
  fs::remove_all(dir);
  fs::create_directories(dir / "fresh");
  const fs::path csv = dir / "site.csv";
  fs::copy_file(fs::path(RAILFLEX_SOURCE_DIR) / "cases/irregularities/example-measured.csv", csv);
  const std::string rigid =
      std::string(RAILFLEX_SOURCE_DIR) + "/cases/examples/rigid-irr1-300-model4.toml";
  const std::string args =
      " --quiet --t-end 0.005 --set run.transient=0"
      " --set irregularity.site.type=\"measured\" --set irregularity.site.file=\"" +
      csv.string() +
      "\""
      " --set contact.wheel_profile=\"../profiles/MBench_S1002_v3.prw\"";
  Run r = run("run " + rigid + " --out " + (dir / "a").string() + args);
  INFO(r.err);
  REQUIRE(r.code == 0);

  // Self-contained: no preset reference is left, data files are absolute and hashed.
  auto first = resolved(dir / "a");
  const toml::table& t = first.table();
  CHECK_FALSE(t.at_path("vehicle.preset"));
  CHECK_FALSE(t.at_path("contact.geometry"));
  CHECK_FALSE(t.at_path("wheelset.geometry"));
  CHECK(t.at_path("vehicle.carbody.mass").value<double>() == 43862.5);  // from the preset file
  CHECK(t.at_path("contact.gauge").value<double>() == 1.435);           // from the geometry file
  CHECK(t.at_path("wheelset.fe.axle.segments[0].radius").value<double>() == 0.109);
  CHECK(t.at_path("run.x_start").value<double>() == 15.0);  // an applied default, written out
  const auto profile = t.at_path("contact.wheel_profile").value<std::string>();
  REQUIRE(profile);
  CHECK(fs::path(*profile).is_absolute());
  CHECK(t.at_path("contact.wheel_profile_sha256").value<std::string>()->size() == 64);
  CHECK(t.at_path("irregularity.site.file_sha256").value<std::string>()->size() == 64);

  // --resolve prints the same case without running it.
  const Run printed =
      run("run " + rigid + " --resolve" + args.substr(std::string(" --quiet").size()));
  REQUIRE(printed.code == 0);
  CHECK(railflex::io::CaseFile::parse(printed.out, "printed.toml").table() == t);

  // Only case.resolved.toml, in a directory with nothing beside it.
  fs::copy_file(dir / "a/case.resolved.toml", dir / "fresh/case.toml");
  r = run("run " + (dir / "fresh/case.toml").string() + " --quiet --out " + (dir / "b").string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  // Determinism: same parameters, same build -> the same bytes.
  const std::string ts = slurp(dir / "a/timeseries.csv");
  CHECK(ts.size() > 1000);
  CHECK(ts == slurp(dir / "b/timeseries.csv"));
  // Idempotence: the resolved case of the resolved case is the same case (as TOML; the comments
  // naming the source file differ).
  CHECK(resolved(dir / "b").table() == t);

  // The data changed since: the hash check refuses to run (exit 2, nothing simulated).
  std::ofstream(csv, std::ios::app) << "# edited\n";
  r = run("run " + (dir / "fresh/case.toml").string() + " --quiet --out " + (dir / "c").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("irregularity.site.file_sha256") && Contains("changed since"));
  CHECK_FALSE(fs::exists(dir / "c/timeseries.csv"));
}

TEST_CASE("railflex run: summary.json reports the model's sizes and contact counters",
          "[cli][run][resolved]") {
  const fs::path out = scratch_dir() / "model_figures";
  fs::remove_all(out);
  const Run r = run("run " + std::string(RAILFLEX_SOURCE_DIR) +
                    "/cases/examples/rigid-irr1-300-model4.toml --quiet --out " + out.string() +
                    " --set wheelset.model=1 --t-end 0.005 --set run.transient=0");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  REQUIRE(s.contains("model"));
  const auto& m = s["model"];
  const auto& c = m["contact"];
  for (const char* k : {"wheels", "points_per_wheel", "dropped_loaded_contacts",
                        "candidate_searches", "fold_jumps", "window_moves"})
    CHECK(c.contains(k));
  // Layout of the unknowns (model/system/vehicle_track_system.hpp): y = [q, v, s] with 4
  // contact-point parameters per point slot, points_per_wheel slots on each wheel.
  const long q = m["q"], wheels = c["wheels"], points = c["points_per_wheel"];
  CHECK(wheels == 8);
  CHECK(m["unknowns"].get<long>() == 2 * q + 4 * points * wheels);
  // Rigid rails, Model I: q is the vehicle alone, no modal or track DOFs.
  CHECK(m["vehicle_dofs"].get<long>() == q);
  CHECK(m["track_dofs"].get<long>() == 0);
  CHECK(m["modes_per_wheelset"].get<long>() == 0);
  for (const auto& [w, n] : c["active_points_at_end"].items()) {
    INFO(w);
    CHECK(n.get<long>() >= 1);
    CHECK(n.get<long>() <= points);
  }
  // A tread contact on a straight track gives up no loaded point.
  CHECK(c["dropped_loaded_contacts"].get<long>() == 0);
  // The static equilibrium converged: Newton's residual norm is far below the wheel loads
  // (~7e4 N); 1e-6 N is a loose bound on a converged solve.
  CHECK(m["static_equilibrium"]["newton_iterations"].get<long>() >= 1);
  CHECK(m["static_equilibrium"]["residual_norm"].get<double>() < 1e-6);
  // The inputs the case read, each with its sha256.
  REQUIRE(s["inputs"].size() >= 4);  // case, vehicle, geometry, wheelset file
  for (const auto& in : s["inputs"]) CHECK(in["sha256"].get<std::string>().size() == 64);
}

TEST_CASE(
    "railflex run: --set of a track-preset key shows in the resolved case and changes "
    "the result",
    "[cli][run][resolved]") {
  // FE track from the paper case's preset, shortened (60 sleepers, 2 m end zones) for speed.
  const std::string base =
      " --quiet --set track.sleeper.count=60"
      " --set track.ends.damping_zone_length=2.0 --t-end 0.003"
      " --set run.transient=0";
  const fs::path a = scratch_dir() / "pad_a", b = scratch_dir() / "pad_b";
  Run r = run("run " + kCase + " --out " + a.string() + base);
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = run("run " + kCase + " --out " + b.string() + base + " --set track.pad.kz=1.3e8");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(resolved(a).table().at_path("track.pad.kz").value<double>() == 6.5e7);  // the preset's
  CHECK(resolved(b).table().at_path("track.pad.kz").value<double>() == 1.3e8);
  CHECK_THAT(slurp(b / "case.resolved.toml"), Contains("kz = 1.3e+08  # --set"));
  // A stiffer pad lowers the static rail deflection under the wheel; the sleeper and ballast
  // springs in series with it are unchanged, so it falls by less than half.
  const auto za = nlohmann::json::parse(slurp(a / "summary.json"))["channels"]["w1l_rail_z"];
  const auto zb = nlohmann::json::parse(slurp(b / "summary.json"))["channels"]["w1l_rail_z"];
  const double da = za["initial"], db = zb["initial"];
  CHECK(da > 0.0);
  CHECK(db < da);
  CHECK(db > 0.5 * da);
}

TEST_CASE("railflex run: --set track.kind switches an FE case to rigid rails and back",
          "[cli][run][resolved]") {
  const std::string base =
      " --quiet --set track.sleeper.count=60"
      " --set track.ends.damping_zone_length=2.0 --t-end 0.003"
      " --set run.transient=0";
  const fs::path fe = scratch_dir() / "kind_fe", rigid = scratch_dir() / "kind_rigid",
                 back = scratch_dir() / "kind_back";
  Run r = run("run " + kCase + " --out " + fe.string() + base);
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = run("run " + kCase + " --out " + rigid.string() + base + " --set track.kind=\"rigid\"");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto rt = resolved(rigid);
  const toml::table& t = rt.table();
  CHECK(t.at_path("track.kind").value<std::string>() == "rigid");
  // The rigid rails take the FE rail's length, (60 + 1) x 0.6 m, and the FE description stays.
  CHECK_THAT(*t.at_path("track.length").value<double>(), WithinRel(61 * 0.6, 1e-12));
  CHECK(t.at_path("track.pad.kz").value<double>() == 6.5e7);
  // Both start at the same place (the FE end zone + half the wheelbase + 5 m = 17 m).
  CHECK(t.at_path("run.x_start").value<double>() ==
        resolved(fe).table().at_path("run.x_start").value<double>());
  CHECK_THAT(*t.at_path("run.x_start").value<double>(), WithinRel(2.0 + 10.0 + 5.0, 1e-12));
  // Rigid rails do not deflect: with no irregularity the rail crown stays at 0 exactly.
  const auto zr = nlohmann::json::parse(slurp(rigid / "summary.json"))["channels"]["w1l_rail_z"];
  CHECK(zr["max"].get<double>() == 0.0);
  CHECK(zr["min"].get<double>() == 0.0);
  // Back to the FE track from the rigid run's resolved case: the FE run again, byte for byte.
  r = run("run " + (rigid / "case.resolved.toml").string() + " --out " + back.string() +
          " --quiet --set track.kind=\"fe\"");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(slurp(back / "timeseries.csv") == slurp(fe / "timeseries.csv"));
  // A rigid length that is not the FE rail's is refused for the FE track.
  r = run("run " + (rigid / "case.resolved.toml").string() + " --out " + back.string() +
          " --quiet --set track.kind=\"fe\" --set track.length=50.0");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("track.length = 50 m applies to rigid rails"));
}

TEST_CASE("railflex run: the paper's sleeper case peaks at V/0.6", "[.][slow][cli][run]") {
  // Zhong et al. 2016 §3.1: with no irregularity the discrete sleepers excite the wheel-rail
  // force at f_s = V / 0.6 m = 138.9 Hz (the paper reads 138 Hz). 0.5 s analysed -> 2 Hz bins.
  const fs::path out = scratch_dir() / "sleeper-model1";
  const Run r = run("run " + kCase + " --out " + out.string());
  INFO(r.err);
  REQUIRE(r.code == 0);
  std::ifstream in(out / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // The first peak listed for the first wheel's vertical force is the dominant one (the driver
  // lists them by descending amplitude).
  const auto key = text.find("\"w1l_vertical_force\"", text.find("\"spectral_peaks\""));
  REQUIRE(key != std::string::npos);
  const auto f = text.find("\"frequency_hz\"", key);
  REQUIRE(f != std::string::npos);
  const double peak = std::stod(text.substr(text.find(':', f) + 1));
  const double fs_hz = (300.0 / 3.6) / 0.6;
  // Within the frequency resolution 1 / 0.5 s = 2 Hz.
  CHECK(std::abs(peak - fs_hz) <= 2.0);
}

namespace {
// Amplitudes of the lines k f_s, k = 1..kmax, of a channel of a run's timeseries.csv after t0:
// the least-squares sinusoid at exactly k f_s over a whole number of periods of f_s (as
// scripts/line_amplitudes.py).
std::vector<double> line_amplitudes(const fs::path& dir, const std::string& channel, double fs_hz,
                                    double t0, int kmax) {
  std::ifstream in(dir / "timeseries.csv");
  std::string line;
  std::getline(in, line);
  int col = -1, c = 0;
  for (std::size_t a = 0, b; a <= line.size(); a = b + 1, ++c) {
    b = std::min(line.find(',', a), line.size());
    if (line.substr(a, b - a) == channel) col = c;
  }
  REQUIRE(col > 0);
  std::vector<double> t, x;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    double tt = 0;
    for (int i = 0; std::getline(row, cell, ','); ++i) {
      if (i == 0) tt = std::stod(cell);
      if (i == col && tt >= t0 - 1e-12) t.push_back(tt), x.push_back(std::stod(cell));
    }
  }
  REQUIRE(t.size() > 2);
  const double dt = t[1] - t[0];
  const auto periods = static_cast<long>(std::floor((t.back() - t.front()) * fs_hz + 1e-9));
  const auto n = static_cast<std::size_t>(std::lround(static_cast<double>(periods) / fs_hz / dt));
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i] / static_cast<double>(n);
  std::vector<double> out;
  for (int k = 1; k <= kmax; ++k) {
    const double w = 2 * M_PI * k * fs_hz;
    double cc = 0, ss = 0, cs = 0, cx = 0, sx = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double co = std::cos(w * t[i]), si = std::sin(w * t[i]), xi = x[i] - mean;
      cc += co * co, ss += si * si, cs += co * si, cx += co * xi, sx += si * xi;
    }
    const double det = cc * ss - cs * cs;
    out.push_back(std::hypot((ss * cx - cs * sx) / det, (cc * sx - cs * cx) / det));
  }
  return out;
}
}  // namespace

TEST_CASE("railflex run: the sleeper case's force lines converge with the rail element length",
          "[.][slow][cli][run]") {
  // docs/coupled-model.md, "Element passing": the paper's sleeper case (Model I, Euler-Bernoulli
  // rail) at l_e = 0.2 m against l_e = 0.05 m as the converged reference, first wheel's normal
  // force at k f_s, f_s = V / 0.6 m, k = 1..11 (k = 12 is the 0.05 m mesh's own element-passing
  // line V / 0.05 m). Without the loaded element's own compliance the 0.2 m mesh's line at
  // V / 0.2 m = 3 f_s was 137 N against 21 N (6.5x).
  const double fs_hz = (300.0 / 3.6) / 0.6;
  std::vector<double> amp[2];
  const char* le[2] = {"0.2", "0.05"};
  for (int m = 0; m < 2; ++m) {
    const fs::path out = scratch_dir() / (std::string("passing-") + le[m]);
    const Run r = run("run " + kCase + " --out " + out.string() +
                      " --quiet --set track.rail.element_length=" + le[m]);
    INFO(r.err);
    REQUIRE(r.code == 0);
    amp[m] = line_amplitudes(out, "w1l_normal_force", fs_hz, 0.2, 11);
  }
  for (int k = 1; k <= 11; ++k) {
    const double coarse = amp[0][static_cast<std::size_t>(k - 1)];
    const double fine = amp[1][static_cast<std::size_t>(k - 1)];
    INFO("k = " << k << ": l_e 0.2 m " << coarse << " N, 0.05 m " << fine << " N");
    // The sleeper line and its first harmonic (~360 N, ~50 N) to 1 % (measured 0.1 %); the
    // others to 25 % or 1 % of the sleeper line (3.6 N; the case's rtol 1e-5 leaves an
    // integration error of 1.5 % of the normal force's dynamic part, docs/track-window.md):
    // the 3 f_s line, the 0.2 m mesh's element-passing line, stays 21 % high (the torsion
    // element's missing inertia, docs); measured at 6 f_s: 7.2 N against 4.1 N.
    const double sleeper_line = amp[1][0];
    if (k <= 2)
      CHECK_THAT(coarse, WithinRel(fine, 0.01));
    else
      CHECK(std::abs(coarse - fine) <= std::max(0.25 * fine, 0.01 * sleeper_line));
  }
}
