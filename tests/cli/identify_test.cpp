// `railflex identify` end to end: a twin experiment on the rigid-rail example case, where the
// "measurement" is a railflex run at the preset's primary damping, and its bad-input errors.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
using railflex::testing::read_csv;
using railflex::testing::run_cli;
using railflex::testing::scratch_file;

namespace {
const std::string kCase = std::string(RAILFLEX_SOURCE_DIR) +
                          "/cases/examples/rigid-irr1-300-model4.toml --set wheelset.model=1";

// The measured file: 0.06 s of the example case (Model I) at IDA rtol 1e-8, atol 1e-11 (the
// tolerances the fit runs at: identify --rtol 1e-8 scales the case's atol with it).
std::filesystem::path truth(const std::string& name) {
  const auto dir = scratch_file(name);
  const auto r = run_cli("run " + kCase +
                         " --set solver.rtol=1e-8 --set solver.atol=1e-11 --set run.transient=0.01"
                         " --t-end 0.06 --quiet "
                         "--out " +
                         dir.string());
  REQUIRE(r.code == 0);
  return dir / "timeseries.csv";
}
}  // namespace

TEST_CASE("railflex identify recovers the primary damping from bogie accelerations") {
  const auto measured = truth("identify_truth_fit");
  const auto out = scratch_file("identify_fit");
  const auto r = run_cli("identify " + kCase + " --measured " + measured.string() +
                         " --channel bogie1_acc_z --channel bogie2_acc_z"
                         " --param vehicle.primary.cz=9e3:1e3:1e5 --t-begin 0.01 --rtol 1e-8"
                         " --out " +
                         out.string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  std::ifstream in(out / "fit.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["converged"].get<bool>());
  const auto& p = j["parameters"][0];
  CHECK(p["name"] == "vehicle.primary.cz");
  // Noise-free data from the same model: the fit lands on the preset's 13.0 kN s/m up to the
  // integration error of the accelerations in both runs (reduced chi-square 2.7e-8 with
  // sigma = channel RMS: an RMS misfit of 1.7e-4), which biases it by 3.6e-5 (measured): 1e-4.
  CHECK_THAT(p["estimate"].get<double>(), WithinRel(13.0e3, 1e-4));
  CHECK(p["std_error"].get<double>() > 0.0);
  // Failed simulations by kind: an object whose counts add up to failed_simulations.
  REQUIRE(j["failures"].is_object());
  long failed = 0;
  for (const auto& f : j["failures"]) failed += f["count"].get<long>();
  CHECK(failed == j["failed_simulations"].get<long>());
  CHECK(j["fitted_simulation_failure"].is_null());
  const auto rows = read_csv(out / "fit_timeseries.csv");
  REQUIRE(rows.size() > 400);
  CHECK(rows[0].size() == 5);  // t, then measured and fitted per channel
  std::ifstream rc(out / "case.resolved.toml");
  std::stringstream ss;
  ss << rc.rdbuf();
  CHECK_THAT(ss.str(), Contains("cz = 1300"));  // the estimate, written into the case
}

TEST_CASE("railflex identify rejects bad input before fitting") {
  const auto measured = truth("identify_truth_bad");
  const std::string base = "identify " + kCase + " --measured " + measured.string() + " ";
  auto r = run_cli(base + "--channel bogie1_acc_z --param vehicle.primary.cz");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("NAME=INITIAL"));
  r = run_cli(base + "--channel bogie1_acc_z --param vehicle.primary.czz=9e3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("czz"));
  r = run_cli(base + "--channel bogie9_acc_z --param vehicle.primary.cz=9e3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("bogie9_acc_z"));
  r = run_cli(base + "--channel bogie1_acc_z --param vehicle.primary.cz=9e3:1e4:2e4");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("outside"));
}
