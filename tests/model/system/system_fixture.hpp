#pragma once
// Small configurations of the coupled model for the tests.
#include <string>

#include "io/track_file.hpp"
#include "io/vehicle_file.hpp"
#include "model/profiles/standard_profiles.hpp"
#include "model/system/system_config.hpp"

namespace railflex::test {

inline model::SystemConfig rigid_track_config(double speed = 83.333) {
  model::SystemConfig c;
  c.vehicle = io::load_vehicle_file(std::string(RAILFLEX_SOURCE_DIR) +
                                    "/cases/vehicles/manchester-benchmark.toml");
  c.geometry = model::TrackGeometry{};
  c.geometry.r0 = c.vehicle.wheel_radius;
  c.wheel_profile = model::s1002_wheel();
  c.rail_profile = model::rail_60e1(c.geometry.inclination);
  c.speed = speed;
  c.name = "test";
  return c;
}

// The Manchester vehicle on the FE ballasted track of cases/tracks/zhai-ballasted-0.6.toml,
// shortened to `sleepers` bays (end zones of 20 m keep the ends non-reflecting; shorter ones
// suit tests that do not look at waves); the vehicle
// centre starts in the middle of the track.
inline model::SystemConfig fe_track_config(int sleepers = 110, double speed = 83.333,
                                           double end_zone = 20.0) {
  model::SystemConfig c = rigid_track_config(speed);
  c.track.kind = model::TrackKind::kFlexible;
  c.track.params = io::read_track_file(std::string(RAILFLEX_SOURCE_DIR) +
                                       "/cases/tracks/zhai-ballasted-0.6.toml");
  c.track.params.sleeper_count = sleepers;
  c.track.params.ends.length = end_zone;
  c.start_position = 0.5 * (sleepers + 1) * c.track.params.sleeper_spacing;
  return c;
}

}  // namespace railflex::test
