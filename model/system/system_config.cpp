#include "model/system/system_config.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/common/errors.hpp"

namespace railflex::model {

void validate(const SystemConfig& c) {
  validate(c.vehicle);
  if (!(c.speed > 0)) throw InputError("speed must be > 0 m/s");
  c.geometry.validate("geometry");
  if (c.wheel_profile.name.empty() && c.wheel_profile.radius_increase.empty())
    throw InputError("profiles.wheel: no wheel profile given");
  if (c.track.kind == TrackKind::kFlexible) {
    // A moving window sizes its own sleeper count (track_window.hpp); the configured count
    // only matters for a fixed track.
    TrackParams p = c.track.params;
    if (c.track.window == TrackWindow::kMoving) p.sleeper_count = std::max(p.sleeper_count, 100000);
    validate(p);
    const auto& r = c.track.params.rail;
    if (!(r.height > r.centroid_height))
      throw InputError(
          "track.rail.height: the coupled model needs the rail height (foot to crown, m) above "
          "the centroid height, e.g. height = 0.172 for 60E1");
    if (c.track.window_half_elements < 2)
      throw InputError("track.window_half_elements must be >= 2");
  }
  if (c.wheelset.model != WheelsetModel::kRigid) {
    if (!c.wheelset.modal) throw InputError("wheelset.modal: Models II-IV need modal data");
    const auto& md = *c.wheelset.modal;
    if (c.wheelset.model == WheelsetModel::kExplicit) {
      for (int i : c.wheelset.modes)
        if (i < 0 || i >= static_cast<int>(md.modes.size()))
          throw InputError("wheelset.modes: index " + std::to_string(i) + " outside 0.." +
                           std::to_string(md.modes.size()) + " of the modal data");
    }
    // Interface check: the contact points of the modal file must lie at the tape circles.
    const double ty = c.geometry.tape_circle_y();
    if (std::abs(std::abs(md.contact_left[1]) - ty) > 0.02 ||
        std::abs(std::abs(md.contact_right[1]) - ty) > 0.02)
      throw InputError("wheelset.modal: contact interface |y| = " +
                       std::to_string(std::abs(md.contact_right[1])) +
                       " m does not match the tape circle at " + std::to_string(ty) + " m");
  }
  // mu > 0 (the same rule as the case key, io/case_keys.cpp): the saturating creep laws divide
  // by mu N (SHE u = |F|/(mu N), Polach's eps), so mu = 0 is singular there; a frictionless
  // study is tangential = false.
  if (!(c.contact.friction > 0))
    throw InputError(
        "contact.friction must be > 0 (for no tangential forces set contact.tangential = false)");
  if (!(c.contact.second_point_gap > 0)) throw InputError("contact.second_point_gap must be > 0 m");
  if (!(c.contact.rail_load_patch >= 0)) throw InputError("contact.rail_load_patch must be >= 0 m");
  if (!(c.contact.rail_torque_patch >= 0))
    throw InputError("contact.rail_torque_patch must be >= 0 m");
}

}  // namespace railflex::model
