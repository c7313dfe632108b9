// Modal JSON files: round trip, and clear errors for unreadable files or missing shapes.

#include "io/modal_file.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/common/errors.hpp"

using namespace railflex::model::wheelset;
using Catch::Matchers::Contains;
using railflex::InputError;
using railflex::io::parse_modal_json;
using railflex::io::read_modal_file;

namespace {
WheelsetModalData sample() {
  WheelsetModalData d;
  d.source = "test";
  d.mass = 1234.5;
  d.inertia = {600.0, 80.0, 600.0};
  d.centre_of_mass = {0.0, 0.0125, 0.0};
  d.attachment_mass = 350.25;
  d.contact_left = {0, -0.7465, 0.43};
  d.contact_right = {0, 0.7465, 0.43};
  d.bearing_left = {0, -1.0, 0};
  d.bearing_right = {0, 1.0, 0};
  d.rim_section_right = {{0, 0.7, 0.4}, {0, 0.75, 0.41}};
  WheelsetMode m;
  m.frequency_hz = 117.25;
  m.damping_ratio = 0.02;
  m.harmonic = 1;
  m.kind = ModeKind::bending;
  m.plane = BendingPlane::horizontal;
  m.modal_mass = 1.0;
  m.rim_left = {1e-3, 0, 0, 0, 2e-4, -0.15};
  m.rim_right = {1e-3, 0, 0, 0, -2e-4, 0.15};
  m.bearing_left = {-0.03, 0, 0};
  m.bearing_right = {-0.03, 0, 0};
  m.rim_fit_residual = 0.004;
  d.modes.push_back(m);
  m.kind = ModeKind::umbrella;
  m.plane = BendingPlane::none;
  m.harmonic = 0;
  d.modes.push_back(m);
  return d;
}
}  // namespace

TEST_CASE("modal file: write then read gives the same data", "[io][modal]") {
  const auto d = sample();
  const auto path = std::filesystem::temp_directory_path() / "railflex_modal_roundtrip.json";
  railflex::io::write_modal_file(path, d);
  const auto r = read_modal_file(path);
  std::filesystem::remove(path);
  // Exact: JSON numbers are written with round-trip precision.
  CHECK(r.mass == d.mass);
  CHECK(r.inertia == d.inertia);
  CHECK(r.centre_of_mass == d.centre_of_mass);
  CHECK(r.attachment_mass == d.attachment_mass);
  CHECK(r.contact_right == d.contact_right);
  CHECK(r.bearing_left == d.bearing_left);
  CHECK(r.rim_section_right == d.rim_section_right);
  REQUIRE(r.modes.size() == 2);
  CHECK(r.modes[0].frequency_hz == d.modes[0].frequency_hz);
  CHECK(r.modes[0].kind == ModeKind::bending);
  CHECK(r.modes[0].plane == BendingPlane::horizontal);
  CHECK(r.modes[0].rim_left == d.modes[0].rim_left);
  CHECK(r.modes[0].bearing_right == d.modes[0].bearing_right);
  CHECK(r.modes[0].rim_fit_residual == d.modes[0].rim_fit_residual);
  CHECK(r.modes[1].kind == ModeKind::umbrella);
  CHECK(r.modes[1].plane == BendingPlane::none);
  // The written file carries the output contract's keys.
  const auto j = nlohmann::json::parse(railflex::io::modal_data_to_json(d));
  for (const char* k : {"frequency_hz", "damping_ratio", "harmonic", "kind", "plane", "rim_left",
                        "rim_right", "bearing_left", "bearing_right", "rim_fit_residual"})
    CHECK(j["modes"][0].contains(k));
  CHECK(!j["modes"][1].contains("plane"));  // plane only for bending modes
  CHECK(j["wheelset"]["mass_kg"] == d.mass);
  CHECK(j["wheelset"]["centre_of_mass_m"][1] == 0.0125);
  CHECK(j["wheelset"]["attachment_mass_kg"] == 350.25);
}

TEST_CASE("modal file: wheelset mass properties are optional, but a mass needs inertias",
          "[io][modal][input]") {
  auto j = nlohmann::json::parse(railflex::io::modal_data_to_json(sample()));
  // An imported file without them: mass 0 (unknown; the run's rigid-body check is skipped).
  j.erase("wheelset");
  const auto r = parse_modal_json(j.dump(), "m.json");
  CHECK(r.mass == 0.0);
  CHECK(r.attachment_mass == 0.0);
  j["wheelset"] = {{"mass_kg", 1850.0}};
  CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"),
                    Contains("m.json: wheelset") && Contains("inertia_kgm2"));
  j["wheelset"] = {{"mass_kg", -5.0}, {"inertia_kgm2", {1.0, 1.0, 1.0}}};
  CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"), Contains("mass_kg"));
}

TEST_CASE("modal file: an unreadable file names the path", "[io][modal][input]") {
  CHECK_THROWS_WITH(read_modal_file("/nonexistent/dir/modes.json"),
                    Contains("/nonexistent/dir/modes.json") && Contains("cannot open"));
  CHECK_THROWS_WITH(parse_modal_json("{ not json", "bad.json"),
                    Contains("bad.json") && Contains("not valid JSON"));
}

TEST_CASE("modal file: missing or malformed shapes name the mode and key", "[io][modal][input]") {
  auto j = nlohmann::json::parse(railflex::io::modal_data_to_json(sample()));
  SECTION("missing rim shape") {
    j["modes"][1].erase("rim_right");
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"), Contains("m.json: modes[1]") &&
                                                                Contains("rim_right") &&
                                                                Contains("6 numbers"));
  }
  SECTION("bearing shape with the wrong length") {
    j["modes"][0]["bearing_left"] = {1.0, 2.0};
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"),
                      Contains("modes[0]") && Contains("bearing_left") && Contains("3 numbers"));
  }
  SECTION("no modes array") {
    j.erase("modes");
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"), Contains("'modes'"));
  }
  SECTION("unknown kind") {
    j["modes"][0]["kind"] = "breathing";
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"),
                      Contains("breathing") && Contains("umbrella"));
  }
  SECTION("missing interface nodes") {
    j.erase("interface_nodes");
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"), Contains("interface_nodes"));
  }
  SECTION("non-positive frequency") {
    j["modes"][0]["frequency_hz"] = 0.0;
    CHECK_THROWS_AS(parse_modal_json(j.dump(), "m.json"), InputError);
  }
  SECTION("a misspelt key, as TOML keys are checked") {
    j["modes"][0]["damping_ration"] = j["modes"][0]["damping_ratio"];
    j["modes"][0].erase("damping_ratio");
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"),
                      Contains("m.json: modes[0]: unknown key 'damping_ration'") &&
                          Contains("did you mean 'damping_ratio'"));
    j = nlohmann::json::parse(railflex::io::modal_data_to_json(sample()));
    j["wheelset"]["mass"] = 1.0;
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"), Contains("unknown key 'mass'"));
  }
  SECTION("a value of the wrong JSON type names the file") {
    j["modes"][0]["kind"] = 5;
    CHECK_THROWS_WITH(parse_modal_json(j.dump(), "m.json"),
                      Contains("m.json: a value has the wrong type"));
  }
}

TEST_CASE("modal file: a number beyond a double is invalid JSON, not a crash (found by fuzzing)",
          "[io][modal][input][fuzz]") {
  // fuzz_modal_json: nlohmann's out_of_range (number overflow) escaped the reader.
  CHECK_THROWS_WITH(parse_modal_json(R"({"modes": [-7.034889178724e470]})", "f.json"),
                    Contains("f.json: not valid JSON") && Contains("number overflow"));
}
