// Per-mode overrides of the wheelset's modal data (model/system/wheelset_modes.hpp,
// WheelsetConfig::mode_overrides) and the parameter names that reach them
// (identification/case_simulator.hpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "identification/case_simulator.hpp"
#include "model/common/errors.hpp"
#include "model/system/wheelset_modes.hpp"

namespace id = railflex::identification;
namespace model = railflex::model;
using Catch::Matchers::WithinRel;

namespace {
model::WheelsetConfig three_modes() {
  model::WheelsetConfig w;
  w.model = model::WheelsetModel::kExplicit;
  w.modal.emplace();
  for (double f : {100.0, 200.0, 300.0}) {
    model::wheelset::WheelsetMode m;
    m.frequency_hz = f;
    m.damping_ratio = 0.01;
    m.modal_mass = 2.0;
    w.modal->modes.push_back(m);
  }
  w.modes = {0, 2};  // modes 1 and 3 (1-based)
  return w;
}
}  // namespace

TEST_CASE("a per-mode override sets its mode's frequency and damping and no other") {
  auto w = three_modes();
  model::WheelsetConfig::ModeOverride o;
  o.mode = 2;  // mode 3
  o.frequency_hz = 330.0;
  o.damping_ratio = 0.05;
  w.mode_overrides.push_back(o);
  const auto s = model::select_modes(w);
  REQUIRE(s.count() == 2);
  // omega = 2 pi f of the given frequency; the modal mass stays (stiffness m omega^2 scales by
  // (330 / 300)^2).
  CHECK_THAT(s.omega[0], WithinRel(2 * M_PI * 100.0, 1e-15));
  CHECK_THAT(s.omega[1], WithinRel(2 * M_PI * 330.0, 1e-15));
  CHECK(s.zeta[0] == 0.01);
  CHECK(s.zeta[1] == 0.05);
  CHECK(s.mass[1] == 2.0);
}

TEST_CASE("an override of a mode the model does not keep is an input error naming it") {
  auto w = three_modes();
  model::WheelsetConfig::ModeOverride o;
  o.mode = 1;  // mode 2: not in wheelset.modes
  o.frequency_hz = 210.0;
  w.mode_overrides.push_back(o);
  CHECK_THROWS_AS(model::select_modes(w), railflex::InputError);
  CHECK_THROWS_WITH(model::select_modes(w), Catch::Contains("wheelset.mode.2"));
}

TEST_CASE("modal parameters are named wheelset.mode[N] or wheelset.mode.N and checked as keys") {
  CHECK(id::parameter_case_key("wheelset.mode[3].frequency_hz") == "wheelset.mode.3.frequency_hz");
  CHECK(id::parameter_case_key("track.pad.kz") == "track.pad.kz");
  CHECK_NOTHROW(id::check_parameter_key("wheelset.mode[3].frequency_hz"));
  CHECK_NOTHROW(id::check_parameter_key("wheelset.mode.3.damping_ratio"));
  CHECK_NOTHROW(id::check_parameter_key("irregularity.irr1.amplitude"));
  CHECK_THROWS_WITH(id::check_parameter_key("wheelset.mode[3].stiffness"),
                    Catch::Contains("unknown case key"));
  CHECK_THROWS_WITH(id::check_parameter_key("track.kind"), Catch::Contains("not a real number"));
}
