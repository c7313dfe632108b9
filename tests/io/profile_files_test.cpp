// Profile file readers: SIMPACK processing flags, two-column files, bad input.

#include "io/profile_files.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/common/errors.hpp"
#include "model/contact/geometry_conicity.hpp"

using namespace railflex;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

const std::string kProfiles = std::string(RAILFLEX_SOURCE_DIR) + "/cases/profiles/";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "railflex_profile_files_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_CASE("SIMPACK .prw: mirror flag - units - wheel convention", "[io]") {
  const io::ProfilePoints p = io::read_simpack_profile(kProfiles + "MBench_S1002_v3.prw");
  CHECK(p.simpack_type == 1);
  // File: first active point y = 69.612628 mm, z = 13.485642 mm; mirror.y = 1 and
  // inversion = 1 make it the last point at s = -69.612628 mm (flange back side).
  CHECK_THAT(p.y.back(), WithinAbs(-0.069612628, 1e-12));
  CHECK_THAT(p.z.back(), WithinAbs(0.013485642, 1e-12));
  CHECK(p.y.front() > p.y.back());  // inversion reversed the file order
  CHECK_THAT(p.labels.back(), Contains("MBench_S1002_v3.prw:44"));
}

TEST_CASE("SIMPACK .prr: rail z down turned up - origin near the top", "[io]") {
  const model::RailProfile r =
      io::load_rail_profile(kProfiles + "MBench_UIC60_v3.prr", 0.025, 0.025);
  CHECK(r.inclination == 0.025);
  // Top refined by a parabola through three samples; the spline differs by O(h^3 f''') < 1e-8 m.
  CHECK_THAT(r.height.value(0.0), WithinAbs(0.0, 1e-8));
  CHECK(r.height.value(0.02) < -0.001);  // the head falls away from its top
  // Gauge point 14 mm below the top on the gauge side, about 36 mm + 7.5 mm inward.
  CHECK(r.gauge_point < -0.040);
  CHECK(r.gauge_point > -0.046);
}

TEST_CASE("Profile files: bad input names the file - line and expected form", "[io]") {
  CHECK_THAT(message_of([] { io::read_two_column_mm("/nonexistent/wheel.txt"); }),
             Contains("cannot open") && Contains("/nonexistent/wheel.txt"));
  const auto bad = write_temp("bad.txt", "# s F\n0 0\n1 0.1\n2 abc\n3 0.3\n");
  CHECK_THAT(message_of([&] { io::read_two_column_mm(bad); }),
             Contains("bad.txt:4") && Contains("expected two numbers"));
  const auto nonmono = write_temp("nonmono.txt", "0 0\n5 1\n4 3\n8 4\n9 5\n");
  CHECK_THAT(message_of([&] { io::read_two_column_mm(nonmono); }),
             Contains("nonmono.txt:3") && Contains("not monotonic"));
  const auto loop = write_temp("loop.txt", "0 0\n10 2\n4 4\n6 -2\n12 0\n");
  CHECK_THAT(message_of([&] { io::read_two_column_mm(loop); }),
             Contains("self-intersecting") && Contains("loop.txt:1") && Contains("loop.txt:3"));
  const auto few = write_temp("few.txt", "0 0\n1 1\n");
  CHECK_THAT(message_of([&] { io::read_two_column_mm(few); }), Contains("at least 4"));
  const auto noblock = write_temp("noblock.prw", "header.begin\n type = 1\nheader.end\n");
  CHECK_THAT(message_of([&] { io::read_simpack_profile(noblock); }), Contains("point.begin"));
  const auto badpt = write_temp("badpt.prw", "point.begin\n1 2\n3 x\npoint.end\n");
  CHECK_THAT(message_of([&] { io::read_simpack_profile(badpt); }), Contains("badpt.prw:3"));
}

TEST_CASE("SIMPACK flags out of range are bad input, not a crash (found by fuzzing)",
          "[io][fuzz]") {
  // fuzz_profile: inversion = 1555555555 (and a type beyond an int) was converted to int, which
  // UBSan reports; a mode flag is 0 or 1, the type an integer.
  const std::string points = "point.begin\n0 0\n1 0.1\n2 0.3\n3 0.6\n4 1\npoint.end\n";
  const auto inv = write_temp("inv.prw",
                              "header.begin\n type = 1\n inversion = 1555555555\n"
                              "header.end\n" +
                                  points);
  CHECK_THAT(message_of([&] { io::read_simpack_profile(inv); }),
             Contains("inv.prw:3") && Contains("inversion") && Contains("expected 0 or 1"));
  const auto mir = write_temp("mir.prw", "mirror.y = 2\n" + points);
  CHECK_THAT(message_of([&] { io::read_simpack_profile(mir); }),
             Contains("mir.prw:1") && Contains("mirror.y") && Contains("expected 0 or 1"));
  const auto type = write_temp("type.prw", "type = 1.55e19\n" + points);
  CHECK_THAT(message_of([&] { io::read_simpack_profile(type); }),
             Contains("type.prw:1") && Contains("expected an integer"));
}

TEST_CASE("dr table: a row of separators only is blank, not a crash (found by fuzzing)",
          "[io][fuzz]") {
  // fuzz_dr_table: a line "," left no field, and the first field was read from an empty list.
  const auto crash = write_temp("crash_dr.txt", std::string(",\n-\x8e\xcd\xdf\xd5\0#04\n", 12));
  CHECK_THAT(message_of([&] { io::read_dr_table(crash); }), Contains("crash_dr.txt"));
  const auto gaps = write_temp("gaps_dr.csv", "y,dr\n-0.01,-0.0004\n,\n0,0\n,,\n0.01,0.0004\n");
  const io::DrTable t = io::read_dr_table(gaps);
  REQUIRE(t.y.size() == 3);
  CHECK(t.y[1] == 0.0);
  CHECK(t.dr[2] == 0.0004);
}

TEST_CASE("dr table: the harmonic conicity of a table spanning 1e36 m ends (found by fuzzing)",
          "[io][fuzz]") {
  // fuzz_dr_table: the centre was bracketed in steps of A/8 across the whole table, which never
  // ended for a y of -7.8e36 m; the steps are now at least 1/4096 of the range.
  const std::string text(
      "\x23\x01\x00\x7f\x89\x20\x79\x20\x84\x72\x0a\x2d\x30\x01\x00\x00\x18\x30\x30\x30\x34\x0a"
      "\x2d\x30\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37"
      "\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37"
      "\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\xff\xff\xff\x63\x37\x37\x37\x37"
      "\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37"
      "\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37\x37"
      "\x37\x37\x37\x37\x2e\x30\x30\x35\x20\x2d\x30\x2e\x30\x30\x30\x31\x0a\x30\x20\x30\x0a\x30"
      "\x30\x35\x20\x30\x34\x0a",
      226);
  const io::DrTable t = io::read_dr_table(write_temp("wide_dr.txt", text));
  REQUIRE(t.y.front() < -1e36);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    model::equivalent_conicity_harmonic(t.y, t.dr, 0.003);
  } catch (const InputError&) {
  }
  // At most 4096 bracket steps and 200 bisections of a few table rows: milliseconds; the bound
  // leaves room for a loaded machine and sanitizers.
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 20.0);
}

TEST_CASE("Profile names and file kinds", "[io]") {
  CHECK_THAT(message_of([] { io::load_wheel_profile("S1003"); }),
             Contains("unknown wheel profile") && Contains("S1002"));
  CHECK_THAT(message_of([] { io::load_rail_profile("61E1", 0.025, std::nullopt); }),
             Contains("unknown rail profile") && Contains("60E1"));
  CHECK_THAT(
      message_of([] { io::load_rail_profile(kProfiles + "MBench_S1002_v3.prw", 0.025, 0.0); }),
      Contains("wheel profile"));
  CHECK_THAT(message_of([] { io::load_wheel_profile(kProfiles + "MBench_UIC60_v3.prr"); }),
             Contains("rail profile"));
  // A rail file must say how it is inclined (never inclined twice by accident).
  CHECK_THAT(message_of([] {
               io::load_rail_profile(kProfiles + "MBench_UIC60_v3.prr", 0.025, std::nullopt);
             }),
             Contains("--rail-file-inclination"));
  CHECK(io::load_wheel_profile("cone-1:20").radius_increase.slope(0.0) == -0.05);
}

TEST_CASE("Geometry presets", "[io]") {
  const auto crh =
      io::load_track_geometry(std::string(RAILFLEX_SOURCE_DIR) + "/cases/geometry/crh.toml");
  CHECK(crh.flange_back == 1.353);
  CHECK(crh.r0 == 0.43);
  CHECK_THAT(crh.tape_circle_y() * 2,
             WithinAbs(1.493, 1e-12));  // docs/references.md §R1.6: 1493 mm
  const auto eu =
      io::load_track_geometry(std::string(RAILFLEX_SOURCE_DIR) + "/cases/geometry/european.toml");
  CHECK(eu.flange_back == 1.360);
  CHECK(eu.r0 == 0.46);
  CHECK_THAT(eu.tape_circle_y() * 2, WithinAbs(1.500, 1e-12));
  const auto typo = write_temp("typo.toml",
                               "[track]\ngauge = 1.435\ninclination = 0.025\n"
                               "[wheelset]\nflange_back = 1.36\ntape_offset = 0.07\n"
                               "r0 = 0.46\nr00 = 1\n");
  CHECK_THAT(message_of([&] { io::load_track_geometry(typo); }), Contains("r00"));
}
