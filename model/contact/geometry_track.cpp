#include "model/contact/geometry_track.hpp"

#include <cmath>
#include <string>

#include "model/common/errors.hpp"

namespace railflex::model {

void TrackGeometry::validate(const char* source) const {
  auto check = [&](bool ok, const char* what, double v, const char* expected) {
    if (!ok)
      throw InputError(std::string(source) + ": " + what + " = " + std::to_string(v) +
                       " is not valid; expected " + expected);
  };
  check(gauge > 0.5 && gauge < 2.5, "gauge", gauge, "a gauge in metres, e.g. 1.435");
  check(std::abs(inclination) <= 0.1, "inclination", inclination,
        "a rail cant as a slope: 0, 0.025 (1:40) or 0.05 (1:20)");
  check(flange_back > 0.4 && flange_back < 2.5, "flange-back", flange_back,
        "a back-to-back distance in metres, e.g. 1.360");
  check(tape_offset >= 0.0 && tape_offset < 0.2, "tape-offset", tape_offset,
        "the tape circle's distance from the wheel back in metres, e.g. 0.070");
  check(r0 > 0.1 && r0 < 1.5, "r0", r0, "a nominal rolling radius in metres, e.g. 0.46");
}

WheelsetGeometry make_wheelset_geometry(const WheelProfile& wheel, const RailProfile& rail,
                                        const TrackGeometry& track) {
  track.validate("track geometry");
  if (std::abs(rail.inclination - track.inclination) > 1e-12)
    throw InputError("rail profile " + rail.name + " is inclined " +
                     std::to_string(rail.inclination) + " but the track asks for " +
                     std::to_string(track.inclination) +
                     "; build the rail with the track's inclination");
  WheelsetGeometry g;
  for (Side side : {Side::left, Side::right}) {
    WheelRailPair& p = side == Side::left ? g.left : g.right;
    p.wheel = &wheel;
    p.rail = &rail;
    p.side = side;
    p.r0 = track.r0;
    p.tape_circle_y = track.tape_circle_y();
    p.rail_y = track.gauge / 2.0 - rail.gauge_point;
  }
  return g;
}

RailAxis rail_section_axis(const WheelRailPair& pair, double axis_depth) {
  // Down the rail's axis from the crown: (sin alpha, -cos alpha) in the profile's (v, h).
  const double alpha = std::atan(pair.rail->inclination);
  const double v = pair.rail->axis_top_v + axis_depth * std::sin(alpha);
  const double h = pair.rail->axis_top_h - axis_depth * std::cos(alpha);
  return {pair.rail_y + v, -h};
}

}  // namespace railflex::model
