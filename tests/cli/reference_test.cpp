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
