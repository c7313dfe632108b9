#pragma once
// Track and wheelset dimensions that place the profiles (docs/conventions.md):
// gauge measured kGaugeDepth (14 mm) below the top of the rail, rail
// inclination, flange-back (back-to-back) distance, tape circle 70 mm from the
// wheel back, nominal rolling radius. Presets: cases/geometry/*.toml.

#include "model/contact/contact_point.hpp"

namespace railflex::model {

struct TrackGeometry {
  double gauge = 1.435;        // [m], between gauge faces 14 mm below the rail top
  double inclination = 0.025;  // rail cant, tan (1:40)
  double flange_back = 1.360;  // back-to-back distance of the wheels [m]
  double tape_offset = 0.070;  // tape circle from the wheel back [m]
  double r0 = 0.46;            // nominal rolling radius [m]

  double tape_circle_y() const { return flange_back / 2.0 + tape_offset; }
  // Throws InputError naming `source` if a dimension is not physical.
  void validate(const char* source) const;
};

// The two wheel-rail pairs of a wheelset. The rail profile must have been built
// with the track's inclination (checked): its reference point then lies at
// |y| = gauge/2 - gauge_point.
struct WheelsetGeometry {
  WheelRailPair left, right;
  const WheelRailPair& pair(Side side) const { return side == Side::left ? left : right; }
};
WheelsetGeometry make_wheelset_geometry(const WheelProfile& wheel, const RailProfile& rail,
                                        const TrackGeometry& track);

// The rail section's reference axis in the track frame [m] (docs/track.md, "Rail axis"): the
// centroid of the inclined section, taken as its shear centre, at |y| from the track centre
// and z below the top of the rails (z down). The rail's own axis runs through the upright
// head's highest point (RailProfile::axis_top_v, axis_top_h) and leans with the rail's
// inclination; the centroid lies axis_depth (rail height - centroid height, from the
// section) down it. The FE track's rails and the coupling's rail rotation both use it.
struct RailAxis {
  double y = 0.0, z = 0.0;
};
RailAxis rail_section_axis(const WheelRailPair& pair, double axis_depth);

}  // namespace railflex::model
