// `railflex reference` on the rigid example case (a tolerance ladder; the discretisation
// ladders are checked on problems with known solutions in tests/study/reference_test.cpp).
#include <catch2/catch.hpp>
#include <cmath>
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
                         " --reference " +
                         (out / "reference.json").string() + " --out " + cmp.string());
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

TEST_CASE(
    "railflex reference: compare against the shipped reference gives the table a fresh "
    "reference gives",
    "[.][slow][cli][reference]") {
  // cases/references/sleeper-300-model1 recomputed with its documented command
  // (scripts/make-references.sh, about 10 CPU min), then two IDA settings compared against the
  // shipped and the fresh reference. The fresh reference must agree with the shipped one within
  // the shipped error bar (a changed model shows here: regenerate), and each setting's error
  // against the two may differ by no more than the two references differ (triangle inequality:
  // | |x - a| - |x - b| | <= |a - b| for the RMS over the window).
  const std::string root = RAILFLEX_SOURCE_DIR;
  const std::string case_file = root + "/cases/paper/sleeper-300-model1.toml";
  const fs::path shipped = fs::path(root) / "cases/references/sleeper-300-model1";
  const fs::path fresh = cli_scratch_dir() / "reference_fresh";
  fs::remove_all(fresh);
  const auto r =
      run_cli("reference " + case_file +
              " --t-end 0.3 --transient 0.2 --tolerances 1e-6,1e-7,1e-8 --out " + fresh.string());
  INFO(r.out << r.err);
  REQUIRE((r.code == 0 || r.code == 4));  // 4: not converged in the rail mesh, as shipped
  const auto a = railflex::study::read_reference(shipped / "reference.json");
  const auto b = railflex::study::read_reference(fresh / "reference.json");
  REQUIRE(a.samples.t.size() == b.samples.t.size());
  REQUIRE(a.samples.channels == b.samples.channels);
  std::vector<double> diff_rms(a.samples.channels.size(), 0.0);
  for (std::size_t c = 0; c < a.samples.channels.size(); ++c) {
    double s = 0.0;
    for (std::size_t k = 0; k < a.samples.t.size(); ++k) {
      const double d = a.samples.values[c][k] - b.samples.values[c][k];
      s += d * d;
    }
    diff_rms[c] = std::sqrt(s / static_cast<double>(a.samples.t.size()));
    INFO(a.samples.channels[c] << ": shipped - fresh " << diff_rms[c] << ", shipped bar "
                               << a.errors[c].total_rms);
    CHECK(diff_rms[c] <= a.errors[c].total_rms);
  }
  for (std::size_t c = 0; c < 2; ++c) {  // the wheel's normal and lateral force
    std::vector<std::vector<std::string>> table[2];
    for (int k = 0; k < 2; ++k) {
      const fs::path out = cli_scratch_dir() / ("reference_cmp_" + std::to_string(k));
      fs::remove_all(out);
      const auto cmp = run_cli("compare " + case_file + " --t-end 0.3 --transient 0.2" +
                               " --solvers ida --tolerances 1e-5,1e-6 --channel " +
                               a.samples.channels[c] + " --no-resume --reference " +
                               (k == 0 ? shipped : fresh).string() + " --out " + out.string());
      INFO(cmp.out << cmp.err);
      REQUIRE(cmp.code == 0);
      table[k] = railflex::testing::read_csv(out / "compare.csv");
    }
    REQUIRE(table[0].size() == 3);
    REQUIRE(table[1].size() == 3);
    for (std::size_t row = 1; row < 3; ++row) {
      const double e_shipped = std::stod(table[0][row][10]);
      const double e_fresh = std::stod(table[1][row][10]);
      INFO(a.samples.channels[c] << " rtol " << table[0][row][1] << ": against the shipped "
                                 << e_shipped << ", the fresh " << e_fresh);
      // 1e-6 relative: the %.6e of compare.csv.
      CHECK(std::abs(e_shipped - e_fresh) <= diff_rms[c] + 1e-6 * e_shipped);
    }
  }
}
