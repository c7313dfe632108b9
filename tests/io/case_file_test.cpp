#include "io/case_file.hpp"

#include <catch2/catch.hpp>

#include "model/common/errors.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
using railflex::InputError;
using railflex::io::CaseFile;

TEST_CASE("case file: values are addressed by dotted key and overridable") {
  auto f = CaseFile::parse("[track.pad]\nkz = 6.5e7\ncz = 7.5e4\n", "t.toml");
  f.apply_overrides({"track.pad.kz=1.2e8", "solver.rtol=1e-6"});
  auto pad = f.root().table("track").table("pad");
  // Exact: the override is parsed as a TOML float, no arithmetic involved.
  CHECK(pad.number("kz") == 1.2e8);
  CHECK(pad.number("cz") == 7.5e4);
  CHECK(f.root().table("solver").number("rtol") == 1e-6);
  CHECK_NOTHROW(f.check_all_used());
}

TEST_CASE("case file: an unread key is reported with its line and a suggestion") {
  auto f = CaseFile::parse("[track.pad]\nkz = 6.5e7\nczz = 7.5e4\n", "t.toml");
  auto pad = f.root().table("track").table("pad");
  CHECK_THAT(pad.number_or("cz", 1.0), WithinRel(1.0, 1e-15));  // default used, exact
  CHECK(pad.number("kz") == 6.5e7);
  try {
    f.check_all_used();
    FAIL("expected an unknown-key error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Contains("t.toml:3") && Contains("track.pad.czz") &&
                             Contains("did you mean 'track.pad.cz'"));
  }
}

TEST_CASE("case file: a missing key names the key and what was expected") {
  auto f = CaseFile::parse("[track]\n", "t.toml");
  CHECK_THROWS_WITH(f.root().table("track").number("spacing", "a length in m"),
                    Contains("track.spacing") && Contains("a length in m"));
  CHECK_THROWS_AS(CaseFile::parse("a = = 1", "bad.toml"), InputError);
  CHECK_THROWS_WITH(CaseFile::load("/nonexistent/x.toml"), Contains("file not found"));
}

TEST_CASE("case file: --set indexes array elements, bad forms are named", "[io][case]") {
  auto f = CaseFile::parse(
      "[wheelset]\nmodes = [1, 2, 3]\n[[axle.segments]]\nradius = 0.1\n[[axle.segments]]\n"
      "radius = 0.2\n",
      "t.toml");
  f.apply_overrides({"wheelset.modes[2]=5", "axle.segments[1].radius=0.25"});
  const auto modes = f.root().table("wheelset").numbers("modes");
  CHECK(modes == std::vector<double>{1.0, 2.0, 5.0});
  const auto segs = f.root().table("axle").tables("segments");
  REQUIRE(segs.size() == 2);
  CHECK(segs[0].number("radius") == 0.1);
  CHECK(segs[1].number("radius") == 0.25);  // exact: parsed from the same literal
  CHECK_THAT(segs[1].where("radius"), Contains("--set 'axle.segments[1].radius=0.25'"));
  // Bad forms: out of range, not an array, not an index, unbalanced brackets, empty names.
  CHECK_THROWS_WITH(f.apply_overrides({"wheelset.modes[3]=1"}),
                    Contains("index 3 is out of range") && Contains("has 3 elements"));
  CHECK_THROWS_WITH(f.apply_overrides({"axle.segments[2].radius=1"}),
                    Contains("index 2 is out of range"));
  // An array that does not exist yet may come with a preset: the override waits for it, and
  // is reported when the reading ends without it.
  {
    auto g = CaseFile::parse("[wheelset]\nmodes = [1]\n", "case.toml");
    g.apply_overrides({"wheelset.model[0]=1"});
    CHECK_THROWS_WITH(g.check_all_used(), Contains("no array 'model'"));
    auto h = CaseFile::parse("[wheelset]\nmodel = 4\n", "case.toml");
    h.apply_overrides({"wheelset.fe.axle.segments[0].radius=0.2"});
    auto preset = CaseFile::parse("[[axle.segments]]\nradius = 0.1\nlength = 1.0\n", "preset.toml");
    h.merge("wheelset.fe", std::move(preset), "", "");
    CHECK(h.root()
              .table("wheelset")
              .table("fe")
              .table("axle")
              .tables("segments")[0]
              .number("radius") == 0.2);
  }
  CHECK_THROWS_WITH(f.apply_overrides({"axle[0].x=1"}), Contains("'axle' is not an array"));
  CHECK_THROWS_WITH(f.apply_overrides({"wheelset.modes[-1]=1"}),
                    Contains("'[-1]' is not an array index"));
  CHECK_THROWS_WITH(f.apply_overrides({"wheelset.modes[x]=1"}), Contains("'[x]' is not"));
  CHECK_THROWS_WITH(f.apply_overrides({"wheelset.modes[1=1"}), Contains("'[' without ']'"));
  CHECK_THROWS_WITH(f.apply_overrides({"wheelset..modes=1"}), Contains("empty or invalid name"));
  CHECK_THROWS_WITH(f.apply_overrides({"wheelset.modes[1]x=1"}), Contains("unexpected 'x'"));
}

TEST_CASE("case file: merged preset keys keep their file and line, defaults are written out",
          "[io][case]") {
  auto f = CaseFile::parse("[track.pad]\nkz = 1.0e8\n", "case.toml");
  auto preset = CaseFile::parse("name = \"p\"\n[pad]\nkz = 6.5e7\ncz = 7.5e4\n", "preset.toml");
  f.merge("track", std::move(preset), "", "from preset.toml");
  auto pad = f.root().table("track").table("pad");
  CHECK(pad.number("kz") == 1.0e8);  // the case wins
  CHECK(pad.number("cz") == 7.5e4);  // filled from the preset
  CHECK(pad.where("cz") == "preset.toml:4");
  CHECK(pad.where("kz") == "case.toml:2");
  CHECK(pad.number_or("ky", 2.0e7) == 2.0e7);
  CHECK_THAT(pad.where("ky"), Contains("default"));
  CHECK(f.root().table("track").string("name") == "p");
  const std::string text = f.resolved_text("head", {"track"});
  CHECK_THAT(text, Contains("# head") && Contains("# from preset.toml\n[track]") &&
                       Contains("ky = 2e+07  # default"));
  // The resolved text reads back as the same table.
  CHECK(CaseFile::parse(text, "resolved.toml").table() == f.table());
}

TEST_CASE("case file: the resolved text round-trips every value type", "[io][case]") {
  const auto f = CaseFile::parse(
      "top = 1\n[a]\ns = \"q\\\"uote\\\\ \\u00e9\"\nx = 0.1\ny = 1e-300\nz = -5.0\ni = 7\n"
      "b = true\nv = [1.5, 2, 3e8]\nn = [[1, 2], [3]]\n[a.\"odd key\"]\nk = 1\n[[a.list]]\n"
      "p = 1\n[a.list.sub]\nq = 2\n[[a.list]]\np = 3\n[empty]\n",
      "t.toml");
  const auto back = CaseFile::parse(f.resolved_text(), "r.toml");
  CHECK(back.table() == f.table());
}
