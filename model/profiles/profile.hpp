#pragma once
// Wheel and rail profiles as smooth (C2) curves in SI units, with the project
// conventions (docs/conventions.md):
//  - wheel: s [m] from the tape circle, positive toward the field side;
//    F(s) [m] radius increase over the nominal rolling radius r0 (r = r0 + F);
//  - rail: v [m] from the highest point of the *inclined* head, positive toward
//    the field side; h(v) [m] height above that point (h <= 0, up positive).
// Left and right are mirror images, so one profile serves both sides.

#include <string>
#include <vector>

#include "model/profiles/profile_curve.hpp"

namespace railflex::model {

// Steeper parts of a profile (flange back, rail flanks below the gauge corner)
// never carry wheel-rail contact; they are cut off before the spline is built so
// that z(y) stays well conditioned. tan(80 deg).
inline constexpr double kMaxProfileSlope = 5.671281819617709;
// Gauge is measured this far below the top of the rail (EN 13848-1; CONTACT GAUGHT).
inline constexpr double kGaugeDepth = 0.014;

struct WheelProfile {
  std::string name;
  ProfileCurve radius_increase;  // F(s) [m]
  // Transverse curvature of the tread surface [1/m], positive = convex:
  // kappa = -F''/(1 + F'^2)^(3/2).
  double transverse_curvature(double s) const;
};

struct RailProfile {
  std::string name;
  ProfileCurve height;       // h(v) [m]
  double inclination = 0.0;  // cant of the head in `height` (tan; 0.025 = 1:40)
  double gauge_point = 0.0;  // v [m] of the gauge-side point kGaugeDepth below the top (< 0)
  // Where the rail's own axis meets its head [m]: the highest point of the upright head
  // (rotated back by the inclination; on the symmetry axis of a symmetric head), in (v, h).
  // With the inclination it places the rail section (docs/track.md, "Rail axis").
  double axis_top_v = 0.0, axis_top_h = 0.0;
  // Transverse curvature of the head [1/m], positive = convex: -h''/(1 + h'^2)^(3/2).
  double transverse_curvature(double v) const;
};

// Builds a wheel profile from points (s, F) [m], s increasing. Keeps the
// contiguous part around s = 0 whose slope stays below kMaxProfileSlope.
// `source` names the origin in error messages.
WheelProfile make_wheel_profile(std::string name, const std::vector<double>& s,
                                const std::vector<double>& f, const std::string& source);

// Builds a rail profile from points (y lateral toward the field side, z up) [m]
// of a head that is already inclined by `data_inclination` (0 for an upright
// drawing, 0.025 for a 1:40 pre-inclined file). The head is rotated by
// atan(target_inclination) - atan(data_inclination) (the field side rises), so
// a pre-inclined file is never inclined twice; then the origin moves to the
// highest point, the gauge point is found kGaugeDepth below it, and the steep
// flanks are cut off. The upright head's highest point gives axis_top_v/h.
RailProfile make_rail_profile(std::string name, const std::vector<double>& y,
                              const std::vector<double>& z, double data_inclination,
                              double target_inclination, const std::string& source);

// Throws InputError naming `source` and the offending point if y is not strictly
// monotonic; a polyline that crosses itself is reported as self-intersecting.
// `labels` (optional, same size) name each point, e.g. "file.prw:57".
void check_profile_points(const std::vector<double>& y, const std::vector<double>& z,
                          const std::string& source, const std::vector<std::string>& labels = {});

}  // namespace railflex::model
