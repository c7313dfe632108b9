// `railflex compare`: compare.csv contract, reference cache, unstable rows, bad input.

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;

namespace {
struct CliRun {
  int code;
  std::string out;  // stdout and stderr
};
CliRun compare_cli(const std::string& args) {
  const auto r = railflex::testing::run_cli("compare " + args);
  return {r.code, r.out + r.err};
}
using railflex::testing::read_csv;
const std::string kRigidCase =
    std::string(RAILFLEX_SOURCE_DIR) + "/cases/examples/rigid-irr1-300-model4.toml";
}  // namespace

TEST_CASE("compare writes compare.csv with ok and unstable rows and caches the reference") {
  const auto dir = std::filesystem::temp_directory_path() / "railflex_compare_test";
  std::filesystem::remove_all(dir);
  // Oscillator w = 2 pi: zhai at h = 0.5 s (w h = 3.1 > 2) is beyond its limit.
  const std::string args =
      "--problem oscillator --solvers cvode,zhai --tolerances 1e-4,1e-6 "
      "--steps 0.01,0.5 --t-end 200 --out " +
      dir.string();
  auto r = compare_cli(args);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("computed in"));
  const auto rows = read_csv(dir / "compare.csv");
  REQUIRE(rows.size() == 5);
  CHECK(rows[0] == std::vector<std::string>{"solver", "setting", "status", "cpu_s", "steps",
                                            "rhs_evals", "jac_evals", "error_rms", "error_max",
                                            "error_rms_dynamic", "error_rms_abs",
                                            "reference_error_rms", "below_reference_error"});
  CHECK(rows[1][11].empty());  // a SOLVER:TOL reference states no error bar
  CHECK(rows[1][12] == "0");
  // The absolute RMS error is the relative one times the reference's RMS, the same factor for
  // every row (to the 7 digits of the file: 1e-6).
  CHECK_THAT(std::stod(rows[1][10]) / std::stod(rows[1][7]),
             Catch::Matchers::WithinRel(std::stod(rows[2][10]) / std::stod(rows[2][7]), 1e-6));
  CHECK(rows[1][0] == "cvode");
  CHECK(rows[1][2] == "ok");
  CHECK(rows[3][0] == "zhai");
  CHECK(rows[3][1] == "0.01");
  CHECK(rows[3][2] == "ok");
  CHECK(rows[4][1] == "0.5");
  CHECK(rows[4][2] == "unstable");
  CHECK(rows[4][7].empty());  // no error for an unstable run
  // cvode's error falls with its tolerance.
  CHECK(std::stod(rows[2][7]) < std::stod(rows[1][7]));
  // Second run: the reference comes from the cache.
  r = compare_cli(args);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("cached"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("compare rejects bad input with exit code 2 and names the option") {
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"--problem nope", "--problem"},
      {"--problem oscillator --solvers ida,euler", "--solvers"},
      {"--problem oscillator --tolerances 1e-3,abc", "--tolerances"},
      {"--problem oscillator --steps -1", "--steps"},
      {"--problem oscillator --reference ida", "--reference"},
      {"--problem oscillator --channel nothing", "--channel"},
      {"--problem oscillator --rho-inf 2", "--rho-inf"},
      {"no_such_case.toml", "no_such_case.toml"},
      {"--problem oscillator --set run.speed=1", "--set"},
      {"--problem oscillator --max-cpu -1", "--max-cpu"},
  };
  for (const auto& c : cases) {
    const auto r = compare_cli(std::string(c.args) + " --out " +
                               (std::filesystem::temp_directory_path() / "rf_cmp_bad").string());
    INFO(c.args << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Contains(c.message));
  }
  const std::string rigid = kRigidCase + " --set wheelset.model=1 --t-end 0.01";
  const Case case_file_cases[] = {
      {" --problem oscillator", "either a case file or --problem"},
      {" --channel nothing", "--channel"},
      {" --set solver.name=zhia", "solver.name = \"zhia\""},
      {" --transient 0.02", "--transient"},
      {" --set run.sped=3", "run.sped"},
  };
  for (const auto& c : case_file_cases) {
    const auto r = compare_cli(rigid + c.args + " --out " +
                               (std::filesystem::temp_directory_path() / "rf_cmp_bad").string());
    INFO(c.args << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Contains(c.message));
  }
}

TEST_CASE("compare runs every solver on a coupled case file, failed settings kept as rows") {
  const auto dir = std::filesystem::temp_directory_path() / "railflex_compare_case_test";
  std::filesystem::remove_all(dir);
  // Model I on rigid rails, 0.03 s (300 outputs at the case's 10 kHz). Zhai at 5e-3 s is
  // beyond its stability limit (at 2e-3 s its error is already 200 %; at 5e-3 s the state
  // leaves the contact's domain after 4 steps: RHS failure of the nested contact solve).
  const std::string args = kRigidCase +
                           " --set wheelset.model=1 --t-end 0.03 --solvers ida,cvode,zhai,genalpha"
                           " --tolerances 1e-7 --steps 2e-5,5e-3 --channel wheel1.normal_force"
                           " --out " +
                           dir.string();
  auto r = compare_cli(args);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("channel 'w1l_normal_force'"));  // the alias of wheel1
  CHECK_THAT(r.out, Contains("300 outputs"));
  const auto rows = read_csv(dir / "compare.csv");
  REQUIRE(rows.size() == 7);
  auto row = [&](const std::string& solver, const std::string& setting) {
    for (const auto& x : rows)
      if (x[0] == solver && x[1] == setting) return x;
    FAIL("no row " << solver << " " << setting);
    return rows[0];
  };
  for (const auto& [solver, setting] :
       {std::pair{"ida", "1e-07"}, {"cvode", "1e-07"}, {"zhai", "2e-05"}, {"genalpha", "2e-05"}}) {
    const auto x = row(solver, setting);
    INFO(solver);
    CHECK(x[2] == "ok");
    // Every method converges to the IDA 1e-10 reference: IDA/CVODE at 1e-7 (measured 1.4e-4 /
    // 3.5e-4, global error ~1e3 tol while the leading wheel enters the faded-in irregularity)
    // and Zhai/generalized-alpha at 2e-5 s (measured 1e-5, second order) are within 1e-3 of
    // the wheel-load RMS (~70 N of 70 kN).
    CHECK(std::stod(x[7]) < 1e-3);
  }
  const auto z = row("zhai", "0.005");
  // Recorded, not dropped, as unstable: the force had left the reference by more than its
  // whole range before the contact solve failed.
  CHECK(z[2] == "unstable");
  CHECK(z[7].empty());
  r = compare_cli(args);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("cached"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("compare stops a run past its CPU budget and records it as failed") {
  const auto dir = std::filesystem::temp_directory_path() / "railflex_compare_budget_test";
  std::filesystem::remove_all(dir);
  // 50-mass chain, 2 s of RK4 at 1e-6 s: 2e6 steps (> 1 s of CPU) against a 0.02 s budget.
  const auto r = compare_cli(
      "--problem chain --masses 50 --solvers rk4 --steps 1e-6 "
      "--max-cpu 0.02 --out " +
      dir.string());
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto rows = read_csv(dir / "compare.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[1][2] == "failed");
  CHECK_THAT(r.out, Contains("CPU budget of 0.02 s exceeded"));
  std::filesystem::remove_all(dir);
}
