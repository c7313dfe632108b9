// `railflex compare`: compare.csv contract, reference cache, unstable rows, bad input.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;

namespace {
struct CliRun {
  int code;
  std::string out;
};
CliRun compare_cli(const std::string& args) {
  const std::string cmd = std::string(RAILFLEX_CLI) + " compare " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
using railflex::testing::read_csv;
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
                                            "error_rms_dynamic"});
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
      {"some_case.toml", "issue 7"},
  };
  for (const auto& c : cases) {
    const auto r = compare_cli(std::string(c.args) + " --out " +
                               (std::filesystem::temp_directory_path() / "rf_cmp_bad").string());
    INFO(c.args << "\n" << r.out);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Contains(c.message));
  }
}
