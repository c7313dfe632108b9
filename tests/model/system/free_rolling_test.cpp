// The wheelsets roll freely (no traction, no braking): on a perfect track at rest the
// longitudinal creep forces of each wheelset vanish (Kalker's longitudinal creepage
// xi = (V - Omega r) / V = 0 at the centred rolling radius r).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "model/system/vehicle_track_system.hpp"
#include "system_fixture.hpp"

using namespace railflex;

TEST_CASE("free rolling: no longitudinal creep force at the rest state", "[system]") {
  const auto cfg = test::rigid_track_config();
  model::VehicleTrackSystem sys(cfg);
  std::vector<double> y(sys.size()), yp(sys.size());
  sys.initial_guess(y, yp);
  for (int ws = 0; ws < 4; ++ws) {
    double fx = 0.0, n = 0.0;
    for (int side = 0; side < 2; ++side)
      for (int k = 0; k < sys.points_per_wheel(); ++k) {
        model::WheelContactState st;
        REQUIRE(sys.contact_state(0.0, y, 2 * ws + side + 8 * k, st));
        fx += st.creep_fx, n += st.normal_force;
      }
    INFO("wheelset " << ws + 1 << ": sum F_x = " << fx << " N, sum N = " << n << " N");
    // Imposing the spin of the nominal r0 = 0.43 m (0.23 mm above the S1002/60E1 centred
    // contact) gave -5.4 kN per wheel (a quarter of mu N); free rolling leaves the creepage of
    // the lateral contact-point shift under the static roll, xi ~ 1e-7: below 1e-4 of mu N.
    CHECK(std::abs(fx) < 1e-4 * cfg.contact.friction * n);
  }
}
