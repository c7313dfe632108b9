// Run case files (io/run_case.hpp): the paper cases load; every class of bad input
// is rejected before any simulation, naming the key and line.
#include "io/run_case.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/case_file.hpp"
#include "io/modal_file.hpp"
#include "model/common/errors.hpp"
#include "solvers/integrator_factory.hpp"
#include "support/modal_data.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;
namespace fs = std::filesystem;
using railflex::InputError;
using railflex::io::load_run_case;

namespace {

const fs::path kSrc = RAILFLEX_SOURCE_DIR;
// Evaluated on first use, after the test main has set a per-process TMPDIR.
const fs::path& scratch_dir() {
  static const fs::path dir = fs::temp_directory_path() / "railflex_run_case_test";
  return dir;
}

// A small valid case on rigid rails (paths absolute, so the file can live in /tmp).
std::string base_case(const std::string& run_extra = "", const std::string& track = "") {
  const std::string veh = (kSrc / "cases/vehicles/crh380a.toml").string();
  const std::string geo = (kSrc / "cases/geometry/crh.toml").string();
  return "[vehicle]\npreset = \"" + veh + "\"\n\n" +
         (track.empty() ? "[track]\nkind = \"rigid\"\nlength = 100.0\n" : track) +
         "\n[contact]\ngeometry = \"" + geo +
         "\"\n\n[run]\nspeed = 50.0\nt_end = 0.5\n"
         "sample_rate = 1000.0\n" +
         run_extra;
}

fs::path write(const std::string& name, const std::string& text) {
  fs::create_directories(scratch_dir());
  std::ofstream(scratch_dir() / name) << text;
  return scratch_dir() / name;
}

std::string error_of(const fs::path& p, const std::vector<std::string>& set = {},
                     std::optional<double> t_end = std::nullopt) {
  try {
    load_run_case(p, set, t_end);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("run case: a valid rigid-track case, defaults and overrides", "[io][run]") {
  const auto c = load_run_case(write("ok.toml", base_case()), {"run.speed=60.0"});
  CHECK(c.system.track.kind == railflex::model::TrackKind::kRigid);
  CHECK(c.system.speed == 60.0);
  CHECK(c.run.t_end == 0.5);
  CHECK(c.run.transient == 0.0);
  CHECK(c.system.wheelset.model == railflex::model::WheelsetModel::kRigid);
  CHECK(c.solver.name == "ida");
  // Default start: rear wheelset 5 m from the track start (no end zone on rigid rails):
  // half length l_c + l_t = 8.75 + 1.25 m (cases/vehicles/crh380a.toml).
  CHECK_THAT(c.system.start_position, WithinRel(15.0, 1e-12));
  CHECK_THAT(c.resolved_toml, Contains("speed = 60"));
}

TEST_CASE("run case: the paper sleeper case loads", "[io][run]") {
  const auto c = load_run_case(kSrc / "cases/paper/sleeper-300-model1.toml");
  CHECK_THAT(c.system.speed, WithinRel(300.0 / 3.6, 1e-12));
  CHECK(c.system.track.window == railflex::model::TrackWindow::kMoving);  // the case default
  // As a fixed track: 240 sleepers at 0.6 m with one overhanging bay each end: 241 * 0.6 m.
  const auto f =
      load_run_case(kSrc / "cases/paper/sleeper-300-model1.toml", {"track.window=\"fixed\""});
  CHECK_THAT(f.track.length, WithinRel(144.6, 1e-12));
  // Frequency resolution of the analysed part: 1 / (t_end - transient) <= 2 Hz.
  CHECK(1.0 / (c.run.t_end - c.run.transient) <= 2.0 + 1e-12);
  const auto c4 = load_run_case(kSrc / "cases/paper/sleeper-300-model4.toml");
  CHECK(c4.system.wheelset.model == railflex::model::WheelsetModel::kFull);
  // wheelset.fmax = 480 Hz (the paper's five modes): the model's cut-off and the built-in FE's
  // upper frequency.
  CHECK(c4.system.wheelset.max_frequency_hz == 480.0);
  REQUIRE(c4.wheelset_fe);
  CHECK(c4.wheelset_fe->options.fmax_hz == 480.0);
}

TEST_CASE("run case: a typo is reported with its line and the intended key", "[io][run]") {
  const auto p = write("typo.toml", base_case("transiant = 0.1\n"));
  const std::string e = error_of(p);
  CHECK_THAT(e, Contains("transiant"));
  CHECK_THAT(e, Contains(":15"));  // line of the misspelt key
  CHECK_THAT(e, Contains("transient"));
}

TEST_CASE("run case: missing required parameters", "[io][run]") {
  std::string text = base_case();
  text.erase(text.find("t_end = 0.5\n"), 12);
  const std::string e = error_of(write("missing.toml", text));
  CHECK_THAT(e, Contains("run.t_end"));
  const std::string e2 =
      error_of(write("no_length.toml", base_case("", "[track]\nkind = \"rigid\"\n")));
  CHECK_THAT(e2, Contains("track.length"));
}

TEST_CASE("run case: speed <= 0 and other out-of-range values", "[io][run]") {
  const auto p = write("speed.toml", base_case());
  CHECK_THAT(error_of(p, {"run.speed=0"}), Contains("run.speed must be in [0.1, 200] m/s"));
  CHECK_THAT(error_of(p, {"run.speed=-5.0"}), Contains("run.speed must be in [0.1, 200] m/s"));
  CHECK_THAT(error_of(p, {"run.transient=0.6"}), Contains("transient"));
  CHECK_THAT(error_of(p, {"wheelset.model=7"}), Contains("wheelset.model"));
  CHECK_THAT(error_of(p, {"contact.creep=\"linear\""}), Contains("contact.creep"));
  CHECK_THAT(error_of(p, {"track.kind=\"elastic\""}), Contains("track.kind"));
}

TEST_CASE("run case: wheelbase longer than the track", "[io][run]") {
  // CRH380A outer axles are 2 (8.75 + 1.25) = 20 m apart.
  const auto p =
      write("short_track.toml", base_case("", "[track]\nkind = \"rigid\"\nlength = 15.0\n"));
  CHECK_THAT(error_of(p), Contains("wheelbase"));
}

TEST_CASE("run case: a track too short for t_end", "[io][run]") {
  const auto p = write("too_short.toml", base_case());
  // 100 m rigid track, start at 15 m: the leading axle reaches 25 + 50 t_end m.
  CHECK(error_of(p, {}, 1.5).empty());  // 100 m reached exactly at 1.5 s
  CHECK_THAT(error_of(p, {}, 2.0), Contains("too short for run.t_end"));
  CHECK_THAT(error_of(p, {"run.x_start=5.0"}), Contains("run.x_start"));
  // FE paper case as a fixed track: 144.6 m of rail, 20 m end zones; as a moving window
  // (the default) it runs any length.
  CHECK_THAT(
      error_of(kSrc / "cases/paper/sleeper-300-model1.toml", {"track.window=\"fixed\""}, 2.0),
      Contains("too short"));
  CHECK(error_of(kSrc / "cases/paper/sleeper-300-model1.toml", {}, 20.0).empty());
}

TEST_CASE("run case: flexible wheelset needs modal data, mismatched interface rejected",
          "[io][run]") {
  const auto p = write("flex.toml", base_case());
  CHECK_THAT(error_of(p, {"wheelset.model=4"}), Contains("wheelset.modal_file"));

  // A modal file of another wheelset: contact points on 0.75 m tape circles, r 0.46 m
  // (the case's CRH wheelset: 0.7465 m, r0 0.43 m).
  auto m = railflex::testing::one_mode_modal_data(0.75, 0.46, 1.0, 1000.0, {500.0, 100.0, 500.0});
  const fs::path modal = scratch_dir() / "other-wheelset.json";
  railflex::io::write_modal_file(modal, m);
  const std::string e =
      error_of(p, {"wheelset.model=4", "wheelset.modal_file=\"" + modal.string() + "\""});
  CHECK_THAT(e, Contains("interface"));
  CHECK_THAT(e, Contains("another wheelset"));

  // Right contact points, but the axle boxes 0.2 m off the primary springs (y = +-1.0 m).
  m.contact_left = {0.0, -0.7465, 0.43};
  m.contact_right = {0.0, 0.7465, 0.43};
  m.bearing_left = {0.0, -1.2, 0.0};
  m.bearing_right = {0.0, 1.2, 0.0};
  railflex::io::write_modal_file(modal, m);
  const std::string eb =
      error_of(p, {"wheelset.model=4", "wheelset.modal_file=\"" + modal.string() + "\""});
  CHECK_THAT(eb, Contains("bearing interface"));
  CHECK_THAT(eb, Contains("primary_semi_spacing") || Contains("semi_spacing"));
}

TEST_CASE("run case: solver.name takes every integrator, bad solver settings are named",
          "[io][run]") {
  // io keeps its own list (it does not link solvers/): it must be the factory's, and the
  // fixed-step ones those whose traits say so.
  REQUIRE(railflex::io::solver_names() == railflex::solvers::integrator_names());
  for (const auto& name : railflex::io::solver_names())
    CHECK(railflex::io::is_fixed_step_solver(name) ==
          !railflex::solvers::make_integrator(name)->traits().adaptive);
  for (const auto& name : railflex::io::solver_names()) {
    INFO(name);
    const bool fixed = railflex::io::is_fixed_step_solver(name);
    const auto c =
        load_run_case(write("solver.toml", base_case() + "\n[solver]\nname = \"" + name + "\"\n" +
                                               (fixed ? "step = 2e-5\nrho_inf = 0.8\n"
                                                      : "rtol = 1e-6\natol = 1e-9\n")));
    CHECK(c.solver.name == name);
    if (fixed) {
      CHECK(c.solver.step == 2e-5);
      CHECK(c.solver.rho_inf == 0.8);
    } else {
      CHECK(c.solver.rtol == 1e-6);
    }
  }
  const auto p = write("solver_bad.toml", base_case() + "\n[solver]\nname = \"zhia\"\n");
  const auto e = error_of(p);
  CHECK_THAT(e, Contains("solver.name = \"zhia\""));
  CHECK_THAT(e, Contains("expected one of ida, cvode, dopri5, rk4, rosenbrock4, zhai"));
  CHECK_THAT(e, Contains("solver_bad.toml:"));  // file and line
  const auto q = write("solver_nostep.toml", base_case() + "\n[solver]\nname = \"zhai\"\n");
  CHECK_THAT(error_of(q), Contains("solver.step is required"));
  CHECK_THAT(error_of(q, {"solver.step=-1"}), Contains("solver.step must be > 0"));
  CHECK_THAT(error_of(q, {"solver.step=1e-5", "solver.rho_inf=1.5"}),
             Contains("solver.rho_inf must be in [0, 1], got 1.5"));
  const auto r = write("solver_step_ida.toml",
                       base_case() + "\n[solver]\nname = \"ida\"\nrtol = 1e-5\natol = 1e-8\n");
  CHECK_THAT(error_of(r, {"solver.step=1e-5"}), Contains("applies only to the fixed-step"));
}

TEST_CASE("run case: a bad preset value is reported with the preset's file and line", "[io][run]") {
  // A copy of the CRH380A preset with a negative primary stiffness on a known line.
  std::ifstream in(kSrc / "cases/vehicles/crh380a.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("kz = 1.176e6");
  REQUIRE(at != std::string::npos);
  const long line = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1;
  text.replace(at, 12, "kz = -1.0e6 ");
  const fs::path preset = write("bad-vehicle.toml", text);
  std::string c = base_case();
  c.replace(c.find((kSrc / "cases/vehicles/crh380a.toml").string()),
            (kSrc / "cases/vehicles/crh380a.toml").string().size(), preset.string());
  const std::string e = error_of(write("bad-preset-case.toml", c));
  CHECK_THAT(e, Contains(preset.string() + ":" + std::to_string(line)));
  CHECK_THAT(e, Contains("vehicle.primary.kz"));
  // The same key set by --set is reported as the option.
  CHECK_THAT(error_of(write("ok2.toml", base_case()), {"vehicle.primary.kz=-2.0"}),
             Contains("--set 'vehicle.primary.kz=-2.0'"));
}

TEST_CASE("run case: the resolved case loads to the same case", "[io][run]") {
  // FE paper case (track, rail section, vehicle, geometry and wheelset presets): its resolved
  // text, loaded from a directory with no presets, gives the same parameters and text.
  const auto a = load_run_case(kSrc / "cases/paper/irr1-300-model4.toml", {"track.pad.kz=7e7"});
  const fs::path p = write("resolved-alone.toml", a.resolved_toml);
  const auto b = load_run_case(p);
  CHECK(b.system.track.params.pad_vertical.k == 7e7);
  CHECK(b.system.track.params.rail.name == a.system.track.params.rail.name);
  CHECK(b.system.track.params.rail.i_vertical == a.system.track.params.rail.i_vertical);
  CHECK(b.track.length == a.track.length);
  CHECK(b.system.start_position == a.system.start_position);
  CHECK(b.system.vehicle.primary.kz == a.system.vehicle.primary.kz);
  CHECK(b.system.geometry.flange_back == a.system.geometry.flange_back);
  REQUIRE(b.wheelset_fe);
  CHECK(b.wheelset_fe->geometry.wheel.web_thickness == a.wheelset_fe->geometry.wheel.web_thickness);
  CHECK(b.wheelset_fe->geometry.axle.size() == a.wheelset_fe->geometry.axle.size());
  CHECK(railflex::io::CaseFile::parse(b.resolved_toml, "b").table() ==
        railflex::io::CaseFile::parse(a.resolved_toml, "a").table());
  // Inputs: the case, the vehicle, track, rail section, geometry and wheelset files.
  CHECK(a.inputs.size() == 6);
  CHECK(b.inputs.size() == 1);  // only itself
}

TEST_CASE("run case: model options are case keys with written-out defaults", "[io][run]") {
  const auto p = write("options.toml", base_case());
  const auto d = load_run_case(p);
  // Defaults: those of model::SystemConfig (model/system/system_config.hpp).
  CHECK(d.system.contact.tangential);
  CHECK(d.system.contact.second_point_gap == 1e-4);
  CHECK_FALSE(d.system.wheelset_spin);
  CHECK(d.system.lateral_acceleration == 0.0);
  const auto resolved = railflex::io::CaseFile::parse(d.resolved_toml, "r.toml");
  CHECK(resolved.table().at_path("contact.second_point_gap").value<double>() == 1e-4);
  CHECK(resolved.table().at_path("run.lateral_acceleration").value<double>() == 0.0);
  // Law tables only where the law is used; the Polach speed follows run.speed (50 m/s here).
  CHECK_FALSE(resolved.table().at_path("contact.polach"));
  const auto c = load_run_case(
      p, {"contact.creep=\"polach\"", "contact.polach.k_a=0.8", "contact.second_point_gap=2e-4",
          "wheelset.spin=true", "run.lateral_acceleration=0.5"});
  CHECK(c.system.contact.polach.k_a == 0.8);
  CHECK(c.system.contact.polach.speed == 50.0);
  CHECK(c.system.contact.second_point_gap == 2e-4);
  CHECK(c.system.wheelset_spin);
  CHECK(c.system.lateral_acceleration == 0.5);
  const auto f = load_run_case(p, {"contact.creep=\"fastsim\"", "contact.fastsim.nx=10"});
  CHECK(f.system.contact.fastsim.nx == 10);
  CHECK(f.system.contact.fastsim.ny == 20);  // default (creep_laws.hpp)
  // Bad values name their key.
  CHECK_THAT(error_of(p, {"contact.second_point_gap=0"}), Contains("contact.second_point_gap"));
  CHECK_THAT(error_of(p, {"contact.polach.k_s=2"}),
             Contains("contact.polach.k_s must be in (0, 1], got 2"));
  CHECK_THAT(
      error_of(p, {"contact.creep=\"polach\"", "contact.polach.k_a=0.5", "contact.polach.k_s=0.8"}),
      Contains("contact.polach.k_s = 0.8 must be <= contact.polach.k_a = 0.5"));
  CHECK_THAT(error_of(p, {"contact.creep=\"fastsim\"", "contact.fastsim.ny=0.5"}),
             Contains("contact.fastsim.ny"));
  CHECK_THAT(error_of(p, {"contact.polach.kk=1"}), Contains("unknown key 'contact.polach.kk'"));
  CHECK_THAT(
      error_of(kSrc / "cases/paper/sleeper-300-model1.toml", {"track.window_half_elements=1"}),
      Contains("track.window_half_elements must be >= 2, got 1"));
}
