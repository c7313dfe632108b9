#include "model/system/state_layout.hpp"

#include <algorithm>

#include "model/track/track_model.hpp"
#include "model/vehicle/vehicle.hpp"

namespace railflex::model {

std::string wheel_name(int wheel) {
  // Built char by char: GCC 12 warns falsely on the string concatenation.
  std::string name = "w";
  name += static_cast<char>('1' + wheel / 2);
  name += wheel % 2 ? 'r' : 'l';
  return name;
}

bool StateLayout::is_spin(int q_index) const {
  return std::any_of(rigid.begin(), rigid.end(), [&](const auto& d) { return d[4] == q_index; });
}

StateLayout make_state_layout(const Vehicle& vehicle, int modes_per_wheelset, int track_dofs) {
  StateLayout l;
  l.nv = vehicle.size();
  l.nm = modes_per_wheelset;
  l.t0 = l.nv + kWheelsets * l.nm;
  l.nt = track_dofs;
  l.nq = l.t0 + l.nt;
  l.s0 = 2 * l.nq;
  l.r0 = l.s0 + 4 * kContactSlots;
  l.nr = track_dofs > 0 ? kRailLoadSize * kWheels : 0;
  l.n = l.r0 + l.nr;
  for (int k = 1; k <= kWheelsets; ++k) {
    const auto& b = vehicle.wheelset_dofs(k);
    auto& d = l.rigid[static_cast<std::size_t>(k - 1)];
    d = {b.index[BodyDofs::kY], b.index[BodyDofs::kZ], b.index[BodyDofs::kRoll],
         b.index[BodyDofs::kYaw], b.index[BodyDofs::kPitch]};
    auto& rows = l.force_rows[static_cast<std::size_t>(k - 1)];
    for (int i : d)
      if (i >= 0) rows.push_back(i);
    for (int j = 0; j < l.nm; ++j) rows.push_back(l.modal(k, j));
  }
  return l;
}

std::string variable_name(const StateLayout& l, const Vehicle& vehicle, const TrackModel* track,
                          int i) {
  auto qname = [&](int j) {
    if (j < l.nv) return vehicle.layout().name(j);
    if (track && j >= l.t0) return "track." + track->layout().dof_name(j - l.t0);
    const int nm = std::max(l.nm, 1);
    return "ws" + std::to_string((j - l.nv) / nm + 1) + ".mode" +
           std::to_string((j - l.nv) % nm + 1);
  };
  if (i < l.nq) return qname(i);
  if (i < l.s0) return qname(i - l.nq) + "'";
  if (i >= l.r0) {
    static const char* component[] = {"Fy", "Fz", "Mx", "My", "Mz"};
    return wheel_name((i - l.r0) / kRailLoadSize) + ".rail_load." +
           component[(i - l.r0) % kRailLoadSize];
  }
  const int c = (i - l.s0) / 4, p = (i - l.s0) % 4;
  static const char* parameter[] = {"s_w", "theta", "x_r", "s_r"};
  std::string point = ".";
  if (slot_point(c) > 0) point += static_cast<char>('1' + slot_point(c)), point += '.';
  return wheel_name(slot_wheel(c)) + point + parameter[p];
}

}  // namespace railflex::model
