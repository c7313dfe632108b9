// `railflex run`: bad input exits 2 before any simulation with a message naming the key;
// --check validates the paper cases.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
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
  CHECK_THAT(r.err, Contains("run.speed must be > 0"));
  r = run("run " + kCase + " --out " + out.string() + " --set run.sped=80");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("run.sped"));
  r = run("run " + kCase + " --out " + out.string() + " --t-end 3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("too short"));
  r = run("run " + std::string(RAILFLEX_SOURCE_DIR) + "/cases/paper/no-such-case.toml --out " +
          out.string());
  CHECK(r.code == 2);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("railflex run --solver: any integrator runs a case; a bad name exits 2", "[cli][run]") {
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
  // Within the frequency resolution 1 / 0.5 s = 2 Hz (issue 7).
  CHECK(std::abs(peak - fs_hz) <= 2.0);
}
