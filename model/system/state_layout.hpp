#pragma once
// Where every unknown of the coupled vehicle-track DAE lives (docs/coupled-model.md, "State"):
//
//   y = [q, v, s, r],  q = [vehicle DOFs | modal coordinates of wheelsets 1..4 | FE track DOFs],
//   v = q',  s = 4 contact-point parameters per contact slot, r (FE track only) = the load of
//   each wheel on its rail element, kRailLoadSize components per wheel (docs/coupled-model.md,
//   "A wheel inside a rail element").
//
// Wheels are numbered w = 0..7 (w1l, w1r, ..., w4r): wheelset w / 2 + 1, side w % 2 (0 left,
// 1 right). Each wheel has kPointsPerWheel contact points; point k of wheel w is contact slot
// c = w + kWheels k, whose parameters are s[4 c .. 4 c + 3]. Point 0 is always active.

#include <array>
#include <string>
#include <vector>

namespace railflex::model {

class Vehicle;
class TrackModel;

inline constexpr int kWheelsets = 4;
inline constexpr int kWheels = 2 * kWheelsets;
// Three: S1002 on 60E2 touches at tread, flange root and flange at once.
inline constexpr int kPointsPerWheel = 3;
inline constexpr int kContactSlots = kPointsPerWheel * kWheels;

// Rail load components per wheel: Fy, Fz, Mx, My, Mz on the rail axis (the wrench rows 1..5 of
// TrackModel::add_load; Fx has no rail DOF).
inline constexpr int kRailLoadSize = 5;

constexpr int contact_slot(int wheel, int point) { return wheel + kWheels * point; }
constexpr int slot_wheel(int slot) { return slot % kWheels; }
constexpr int slot_point(int slot) { return slot / kWheels; }
constexpr int wheel_wheelset(int wheel) { return wheel / 2 + 1; }  // 1..4
constexpr int wheel_side(int wheel) { return wheel % 2; }          // 0 left, 1 right
// "w1l", "w1r", ..., "w4r".
std::string wheel_name(int wheel);

struct StateLayout {
  int nv = 0;  // vehicle DOFs (model/vehicle/dof_layout.hpp)
  int nm = 0;  // modal coordinates per wheelset
  int t0 = 0;  // index in q of the first FE track DOF (= nv + 4 nm)
  int nt = 0;  // FE track DOFs (0 on rigid rails)
  int nq = 0;  // all generalised coordinates
  int s0 = 0;  // index in y of the first contact parameter (= 2 nq)
  int r0 = 0;  // index in y of the first rail-load unknown (= s0 + 4 kContactSlots)
  int nr = 0;  // rail-load unknowns (kRailLoadSize kWheels on the FE track, else 0)
  int n = 0;   // unknowns

  // Rigid DOFs of each wheelset: lateral y, vertical z, roll, yaw, spin (-1 without the spin
  // perturbation DOF).
  std::array<std::array<int, 5>, kWheelsets> rigid{};
  // q indices that receive a wheelset's contact forces: its rigid DOFs, then its modes.
  std::array<std::vector<int>, kWheelsets> force_rows;

  int modal(int wheelset, int mode) const { return nv + (wheelset - 1) * nm + mode; }
  int v(int q_index) const { return nq + q_index; }
  int s(int slot) const { return s0 + 4 * slot; }
  // First rail-load unknown of wheel w (FE track only).
  int rail_load(int wheel) const { return r0 + kRailLoadSize * wheel; }
  bool is_spin(int q_index) const;
};

StateLayout make_state_layout(const Vehicle& vehicle, int modes_per_wheelset, int track_dofs);

// Name of unknown i ("carbody.z", "ws2.mode3'", "track.rail.l.12.z", "w1l.2.theta").
std::string variable_name(const StateLayout& layout, const Vehicle& vehicle,
                          const TrackModel* track, int i);

}  // namespace railflex::model
