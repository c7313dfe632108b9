// `railflex reference` on the rigid example case (a tolerance ladder; the discretisation
// ladders are checked on problems with known solutions in tests/study/reference_test.cpp).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "study/reference_case.hpp"
#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
using railflex::testing::cli_scratch_dir;
using railflex::testing::run_cli;
namespace fs = std::filesystem;

namespace {
const std::string kCase = std::string(RAILFLEX_SOURCE_DIR) +
                          "/cases/examples/rigid-irr1-300-model4.toml --set wheelset.model=1";
}

TEST_CASE("railflex reference: a converged tolerance ladder with its error bars",
          "[cli][reference]") {
  const fs::path out = cli_scratch_dir() / "reference_ok";
  fs::remove_all(out);
  const auto r = run_cli("reference " + kCase +
                         " --t-end 0.08 --transient 0.04 --tolerances 1e-5,1e-6,1e-7,1e-8 --out " +
                         out.string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("converged"));
  std::ifstream in(out / "reference.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["format"] == "railflex-reference");
  CHECK(j["converged"].get<bool>());
  REQUIRE(j["channels"].size() == 3);
  for (const auto& c : j["channels"]) {
    // An error bar in the channel's unit and over its dynamic part, within the target.
    CHECK(c["total"]["rms"].get<double>() > 0.0);
    CHECK(c["total_over_scale"].get<double>() <= 1e-3);
  }
  // The stored reference reads back as written (compare --reference FILE reads it).
  const auto stored = railflex::study::read_reference(out / "reference.json");
  CHECK(stored.samples.t.size() == 800);  // 0.08 s at the case's 10 kHz
  CHECK(stored.samples.channels.at(0) == "w1l_normal_force");
  CHECK(stored.errors.at(0).total_rms == j["channels"][0]["total"]["rms"].get<double>());

  // compare against it: errors in the channel's unit and over its dynamic part beside the
  // reference's own bar; a setting tighter than the reference's finest run (1e-9 < 1e-8) lies
  // within the bar (the bar bounds the reference's true error: tests/study/reference_test.cpp),
  // a loose one (1e-4) far outside it.
  const fs::path cmp = cli_scratch_dir() / "reference_compare";
  fs::remove_all(cmp);
  const auto c = run_cli("compare " + kCase +
                         " --t-end 0.08 --transient 0.04 --solvers ida --tolerances 1e-4,1e-9"
                         " --reference " + (out / "reference.json").string() + " --out " +
                         cmp.string());
  INFO(c.out << c.err);
  REQUIRE(c.code == 0);
  CHECK_THAT(c.out, Contains("its error bar"));
  const auto rows = railflex::testing::read_csv(cmp / "compare.csv");
  REQUIRE(rows.size() == 3);
  REQUIRE(rows[0].size() == 13);
  CHECK(rows[0][10] == "error_rms_abs");
  CHECK(rows[0][11] == "reference_error_rms");
  const double bar = stored.errors.at(0).total_rms;
  CHECK_THAT(std::stod(rows[1][11]), Catch::Matchers::WithinRel(bar, 1e-6));  // %.6e in the file
  CHECK(rows[1][1] == "0.0001");
  CHECK(std::stod(rows[1][10]) > 10.0 * bar);
  CHECK(rows[1][12] == "0");
  CHECK(rows[2][12] == "1");
  // The same table from the same reference (a resumed comparison is keyed on its files).
  const auto again = run_cli("compare " + kCase +
                             " --t-end 0.08 --transient 0.04 --solvers ida --tolerances "
                             "1e-4,1e-9 --no-resume --reference " +
                             out.string() + " --out " + cmp.string());
  REQUIRE(again.code == 0);
  const auto rows2 = railflex::testing::read_csv(cmp / "compare.csv");
  REQUIRE(rows2.size() == rows.size());
  for (std::size_t k = 1; k < rows.size(); ++k)
    for (std::size_t i : {7u, 8u, 9u, 10u, 11u, 12u}) CHECK(rows2[k][i] == rows[k][i]);
}

TEST_CASE("railflex reference: an unreachable target is reported, with the channel",
          "[cli][reference]") {
  const fs::path out = cli_scratch_dir() / "reference_nc";
  fs::remove_all(out);
  const auto r = run_cli("reference " + kCase +
                         " --t-end 0.05 --transient 0.02 --tolerances 1e-3,1e-4,1e-5"
                         " --target 1e-9 --out " +
                         out.string());
  CHECK(r.code == 4);  // not converged (docs/reference-solutions.md)
  CHECK_THAT(r.out, Contains("not converged") && Contains("w1l_normal_force"));
  CHECK(fs::exists(out / "reference.json"));  // what was computed is kept, marked
}

TEST_CASE("railflex reference: bad options exit 2 before any run", "[cli][reference]") {
  const fs::path out = cli_scratch_dir() / "reference_bad";
  for (const std::string opt :
       {"--refine nonsense", "--refine 'a:track.rail.elements_per_bay=3,6'",
        "--tolerances 1e-5,1e-6", "--tolerances 1e-6,1e-5,1e-7", "--target 0"}) {
    const auto r = run_cli("reference " + kCase + " " + opt + " --out " + out.string());
    INFO(opt << ": " << r.err);
    CHECK(r.code == 2);
    CHECK_FALSE(fs::exists(out / "reference.json"));
  }
}
