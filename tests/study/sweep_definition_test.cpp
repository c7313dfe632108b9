// Sweep files: the points of the cartesian product, their overrides and directory names, and
// the messages for bad files; the paper sweeps in cases/sweeps/ load.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/common/errors.hpp"
#include "study/sweep.hpp"

using Catch::Matchers::Contains;
namespace st = railflex::study;
namespace fs = std::filesystem;

namespace {

const std::string kCase =
    std::string(RAILFLEX_SOURCE_DIR) + "/cases/examples/rigid-irr1-300-model4.toml";

fs::path write_sweep(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

std::string load_error(const std::string& text) {
  try {
    st::load_sweep(write_sweep("bad.toml", text));
  } catch (const railflex::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("sweep file: the points of a 2x3 sweep with their overrides and directory names",
          "[study][sweep]") {
  const auto path = write_sweep("two_axes.toml", R"(
[sweep]
name = "demo"
case = ")" + kCase + R"("

[set]
run.t_end = 0.02
"wheelset.model" = 1

[[axis]]
name = "speed"
key = "run.speed"
values = [55.55555555555556, 83.33333333333333]
labels = ["200", "300"]

[[axis]]
name = "irr"
[[axis.variant]]
name = "left"
set.irregularity.irr1.rails = "left"
[[axis.variant]]
name = "both rails"
[axis.variant.set]
irregularity.irr1.rails = "both"
irregularity.irr1.amplitude = 2e-5
[[axis.variant]]
name = "model-4"
case = ")" + kCase + R"("
set.wheelset.model = 4

[analysis]
channels = ["w1l_*_force"]
transient = 0.005
[analysis.spectrum]
fmax = 2000.0

[markers]
wavelengths = [0.25]
frequencies = { fb1 = 116.0, fu1 = 320.0 }
)");
  const auto d = st::load_sweep(path);
  CHECK(d.name == "demo");
  REQUIRE(d.axes.size() == 2);
  CHECK(d.axes[0].key == "run.speed");
  CHECK(d.axes[1].key.empty());
  CHECK(d.common_sets == std::vector<std::string>{"run.t_end=0.02", "wheelset.model=1"});
  CHECK(d.analysis.channels == std::vector<std::string>{"w1l_*_force"});
  CHECK(d.analysis.spectrum_channels == d.analysis.channels);
  CHECK(d.analysis.transient == 0.005);
  CHECK(d.markers.frequencies.at("fu1") == 320.0);

  const auto points = st::expand_points(d);
  REQUIRE(points.size() == 6);
  // First axis outermost; labels made filesystem-safe (the space and '_' are axis separators).
  CHECK(points[0].dir_name == "speed=200_irr=left");
  CHECK(points[1].dir_name == "speed=200_irr=both-rails");
  CHECK(points[2].dir_name == "speed=200_irr=model-4");
  CHECK(points[3].dir_name == "speed=300_irr=left");
  CHECK(points[5].value_of == std::vector<std::size_t>{1, 2});
  // Common overrides first, then each axis's in order (the later wins), the keys of one table
  // alphabetically (TOML tables are unordered); doubles keep every digit.
  CHECK(points[4].sets == std::vector<std::string>{"run.t_end=0.02", "wheelset.model=1",
                                                   "run.speed=83.33333333333333",
                                                   "irregularity.irr1.amplitude=2e-05",
                                                   "irregularity.irr1.rails=\"both\""});
  CHECK(points[5].sets.back() == "wheelset.model=4");
  CHECK(points[5].case_file == fs::path(kCase).lexically_normal());
  // A value axis without labels: the value is the label, the column holds the value.
  CHECK(d.axes[0].values[1].column == "83.33333333333333");
}

TEST_CASE("sweep file: integer-valued floats stay floats and strings are quoted",
          "[study][sweep]") {
  const auto d = st::load_sweep(write_sweep("kinds.toml", R"(
[sweep]
case = ")" + kCase + R"("
[[axis]]
name = "v"
key = "run.speed"
values = [80.0, 90.5]
[[axis]]
name = "law"
key = "contact.creep"
values = ["she", "fastsim"]
)"));
  CHECK(d.name == "kinds");
  const auto p = st::expand_points(d);
  REQUIRE(p.size() == 4);
  CHECK(p[0].sets == std::vector<std::string>{"run.speed=80.0", "contact.creep=\"she\""});
  CHECK(p[0].dir_name == "v=80_law=she");
}

TEST_CASE("sweep file: bad files are refused with the key and line", "[study][sweep]") {
  const std::string head = "[sweep]\ncase = \"" + kCase + "\"\n";
  CHECK_THAT(load_error(head + "[[axis]]\nname = \"a\"\nkey = \"run.speed\"\nvalues = [1.0]\n"
                               "[[axis.variant]]\nname = \"x\"\nset.run.t_end = 1.0\n"),
             Contains("not both"));
  CHECK_THAT(load_error(head + "[[axis]]\nname = \"a\"\nkey = \"run.speed\"\nvalues = []\n"),
             Contains("non-empty array"));
  CHECK_THAT(load_error(head + "[[axis]]\nname = \"a\"\nkey = \"run.speed\"\n"
                               "values = [1.0, 2.0]\nlabels = [\"x\"]\n"),
             Contains("1 labels for 2 values"));
  CHECK_THAT(load_error(head + "[[axis]]\nname = \"a\"\nkey = \"run.speed\"\n"
                               "values = [1.0, 2.0]\nlabels = [\"x y\", \"x_y\"]\n"),
             Contains("two values labelled"));
  CHECK_THAT(load_error(head + "[[axis]]\nname = \"a b\"\nkey = \"run.speed\"\nvalues = [1.0]\n"),
             Contains("letters, digits"));
  CHECK_THAT(load_error(head + "[analysis]\nchanels = [\"x\"]\n"),
             Contains("unknown key 'analysis.chanels'") && Contains("analysis.channels"));
  CHECK_THAT(load_error(head + "[analysis.spectrum]\nwindow = \"flattop\"\n"),
             Contains("only \"hann\""));
  CHECK_THAT(load_error(head + "[[axis]]\nname = \"a\"\nlabels = [\"x\"]\n"
                               "[[axis.variant]]\nname = \"x\"\nset.run.t_end = 1.0\n"),
             Contains("labels are for value axes"));
  CHECK_THAT(load_error(head + "name = \"../x\"\n"), Contains("sweep name '../x'"));
  CHECK_THAT(load_error("[sweep]\ncase = \"no-such-case.toml\"\n"), Contains("no such case file"));
  CHECK_THAT(load_error("[sweep]\n"), Contains("sweep.case"));
}

TEST_CASE("sweep file: the paper sweeps load and have the paper's points", "[study][sweep]") {
  const fs::path dir = fs::path(RAILFLEX_SOURCE_DIR) / "cases/sweeps";
  const auto fig6 = st::expand_points(st::load_sweep(dir / "paper-fig06-07-sleeper.toml"));
  CHECK(fig6.size() == 4);
  for (const char* irr : {"paper-fig12-14-irr1.toml", "paper-fig13-15-irr2.toml",
                          "paper-fig12-14-irr1-left.toml", "paper-fig13-15-irr2-left.toml"}) {
    const auto d = st::load_sweep(dir / irr);
    // Models I, II, IV x 200..400 km/h in 25 km/h steps.
    CHECK(st::expand_points(d).size() == 27);
    REQUIRE(d.axes.size() == 2);
    CHECK(d.axes[1].values.size() == 9);
  }
  // Models I, IV x the irregularity on both rails or on the left rail.
  CHECK(st::expand_points(st::load_sweep(dir / "paper-fig10-11-psd.toml")).size() == 4);
}
