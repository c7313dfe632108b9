// Irregularity combinators (model/excitation/irregularity.hpp).
#include "model/excitation/irregularity.hpp"

#include <catch2/catch.hpp>
#include <memory>

#include "model/excitation/harmonic.hpp"

TEST_CASE("a faded irregularity is zero before its start and whole after, with exact slopes") {
  using railflex::model::FadedIrregularity;
  railflex::model::HarmonicParams hp;
  hp.wavelength = 0.7;
  hp.amplitude = 1e-3;
  hp.component = railflex::model::Component::kCrossLevel;
  auto inner = std::make_shared<railflex::model::HarmonicIrregularity>(hp);
  const FadedIrregularity f(inner, 10.0, 2.0);
  CHECK(f.at(9.999).z[0] == 0.0);
  CHECK(f.at(9.999).dz_dx[1] == 0.0);
  // Beyond the ramp the offsets are the inner ones exactly (w = 1, w' = 0).
  CHECK(f.at(12.3).z[1] == inner->at(12.3).z[1]);
  CHECK(f.at(12.3).dz_dx[0] == inner->at(12.3).dz_dx[0]);
  // Half-way the window is 1/2; the slope is d(w r)/dx: central differences of the offsets
  // (h = 1e-6 m; truncation ~ h^2 r''' ~ 1e-12 * (2 pi / 0.7)^3 * 1e-3 = 7e-13).
  CHECK_THAT(f.at(11.0).z[1], Catch::Matchers::WithinAbs(0.5 * inner->at(11.0).z[1], 1e-15));
  for (double x : {10.3, 11.0, 11.7}) {
    const double h = 1e-6;
    const double fd = (f.at(x + h).z[1] - f.at(x - h).z[1]) / (2 * h);
    CHECK_THAT(f.at(x).dz_dx[1], Catch::Matchers::WithinAbs(fd, 1e-9));
  }
}
