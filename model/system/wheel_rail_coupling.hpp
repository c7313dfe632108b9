#pragma once
// The wheel-rail coupling of one contact point (docs/coupled-model.md, "One contact"):
//
//   1. wheel pose: the wheelset's rigid pose plus the rim motion of its modes at the contact
//      section, u = sum_j eta_j Phi_j^rim (Zhong et al. 2016, sec. 2.2, the "dummy" wheel);
//   2. rail pose: the FE rail section under the wheel (moving-load interpolation,
//      model/track/track_model.hpp, plus the loaded element's own compliance under the wheel's
//      rail load r, an algebraic unknown) plus the irregularity offsets;
//   3. geometry: g(q, s) = 0 gives the contact point and normal (Shabana et al. 2008, sec. 4);
//   4. forces: Hertz N = C_H delta^(3/2) (Johnson 1985, sec. 4.2) on the penetration; the
//      creep law on the creepages of the wheel and rail material points (Kalker 1990);
//   5. loads: by virtual work on the wheelset's rigid DOFs and modes, and, opposite, on the rail
//      nodes through the consistent nodal loads h^T w.
// evaluate() is allocation-free and exception-free: outside the model's domain (a degenerate
// curvature, a non-finite geometry, a wheel off the FE rail) it returns false.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <span>

#include "model/contact/contact_point.hpp"
#include "model/contact/geometry_wheelset.hpp"
#include "model/system/state_layout.hpp"
#include "model/system/system_config.hpp"
#include "model/system/track_window.hpp"
#include "model/system/wheelset_modes.hpp"
#include "model/track/track_model.hpp"

namespace railflex::model {

// One wheel-rail contact, as output.
struct WheelContactState {
  double gap = 0;                                   // normal gap [m], < 0 = penetration
  double normal_force = 0;                          // N >= 0 [N]
  double force_track[3] = {0, 0, 0};                // total force rail -> wheel, track frame [N]
  double creep_fx = 0, creep_fy = 0, creep_mz = 0;  // contact frame, on the wheel [N, N m]
  double xi = 0, eta = 0, phi = 0;                  // creepages [-, -, 1/m]
  double y_wheel = 0, y_rail = 0;                   // s_w, s_r [m]
  double contact_angle = 0;                         // [rad]
  double c_hertz = 0;                               // normal stiffness C_H [N/m^1.5]
  // k_w + k_r, transverse [1/m]: > 0 at a regular point, -> 0 where the point folds away.
  double relative_curvature = 0;
  // (k_w + k_r) / (|k_w| + |k_r|) [-]: 1 for a point on a straight rail, -> 0 at a fold.
  double conformity = 1;
};

// The rail surface under one wheel: pose for the contact geometry (FE section + irregularity),
// and on the FE track the interpolation and the section velocity.
struct RailUnderWheel {
  RailPose pose;
  RailPoint point;  // FE track only
  // FE track only: the section velocity h v + V rate W, the wheel's rail load W (wrench on
  // the rail axis, from the rail-load unknowns) and the element's compliance under it.
  Vector6d velocity = Vector6d::Zero();
  Vector6d load = Vector6d::Zero();
  LoadCompliance compliance;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // the rail's rotation axis, track frame [m]
};

// An offset of the FE rail section's pose (v, w, roll, pitch, yaw; index 0 unused) and of its
// velocity under a wheel, added after the interpolation: the contact Jacobian's columns with
// respect to the section, from which the chain rule gives those of the rail DOFs and loads.
struct RailSectionOffset {
  std::array<double, 6> pose{}, rate{};
};

// Everything one evaluation of a contact point gives.
struct ContactEvaluation {
  std::array<double, 4> g{};  // g(q, s)
  // Generalised contact forces on the wheelset (StateLayout::force_rows order), forces ON the
  // wheelset: F_v gets -forces.
  Eigen::VectorXd wheelset_forces;
  // Generalised rail forces on the rail DOFs of the element under the wheel (FE track).
  std::array<double, kRailPointDofs> rail_forces{};
  std::array<int, kRailPointDofs> rail_dofs{};
  // The point's load on the rail: the wrench (Fx, Fy, Fz, Mx, My, Mz) on the rail axis whose
  // h^T is rail_forces (FE track).
  Vector6d rail_wrench = Vector6d::Zero();
  WheelContactState state;
  PoseVector pose = PoseVector::Zero();  // the contact geometry's pose vector
  RailUnderWheel rail;
  explicit ContactEvaluation(int force_rows = 0) : wheelset_forces(force_rows) {}
};

// The rail axis of the coupled model (the contact geometry's profile placement and the rail
// section's centroid depth): the FE track's rails lie at its |y| (vehicle_track_system.cpp).
RailAxis coupled_rail_axis(const SystemConfig& config);

class WheelRailCoupling {
 public:
  WheelRailCoupling(const SystemConfig& config, const StateLayout& layout,
                    const SelectedModes& modes, const TrackModel* track,
                    const TrackWindowState& window,
                    const std::array<double, kWheelsets>& wheelset_x_offsets);

  // Track x of wheelset ws (1..4) at t.
  double wheelset_x(int wheelset, double t) const {
    return start_position_ + x_offset_[static_cast<std::size_t>(wheelset - 1)] + speed_ * t;
  }
  double speed() const { return speed_; }
  // Its x on the FE track (from the track's node 0, which a moving window moves).
  double wheelset_track_x(int wheelset, double t) const {
    return wheelset_x(wheelset, t) - window_.origin();
  }
  // The rail under wheel w at (t, y); false if the wheel lies outside the FE rail.
  bool rail_under_wheel(double t, std::span<const double> y, int wheel, RailUnderWheel& out,
                        const RailSectionOffset* offset = nullptr) const;
  // What an evaluation computes: everything (forces, loads), or the geometry only (g, the
  // contact point, gap, conformity, positions: what the root functions and the active-set
  // rules read; state's forces, creepages and C_H are then 0).
  enum class Detail { kForces, kGeometry };
  // Contact slot c at (t, y) with its current s (y[s0 + 4 c ..]); false outside the domain.
  // offset (FE track): the rail section's pose and velocity moved by it (the Jacobian's
  // section columns).
  bool evaluate(double t, std::span<const double> y, int slot, ContactEvaluation& out,
                Detail detail = Detail::kForces, const RailSectionOffset* offset = nullptr) const;

  const WheelsetGeometry& geometry() const { return geometry_; }
  const WheelRailPair& pair(int wheel) const {
    return geometry_.pair(wheel_side(wheel) ? Side::right : Side::left);
  }
  // Spin of the free-rolling wheelset: V / spin_radius (refined by the static solve).
  double spin_radius() const { return spin_radius_; }
  void set_spin_radius(double r) { spin_radius_ = r; }
  // The rail section's axis (centroid, docs/track.md "Rail axis"): |y| and depth below the
  // rail top [m].
  const RailAxis& rail_axis() const { return axis_; }
  // FE track: rail-load unknown i of a wheel (0..4 = Fy, Fz, Mx, My, Mz) = scale(i) x the
  // load component [N, N m]; scale(i) is the loaded element's compliance at its midpoint, so
  // the unknowns are the element's own deflection there [m, rad] (tolerances as for q).
  double rail_load_scale(int i) const { return load_scale_(i + 1); }

 private:
  const SystemConfig& cfg_;
  const StateLayout& layout_;
  const SelectedModes& modes_;
  const TrackModel* track_;
  const TrackWindowState& window_;
  WheelsetGeometry geometry_;
  std::array<double, kWheelsets> x_offset_{};
  double start_position_ = 0, speed_ = 0;
  double estar_ = 0;
  RailAxis axis_;
  Vector6d load_scale_ = Vector6d::Ones();
  double spin_radius_ = 0;
  // What depends on the wheel's place alone (the irregularity, and on the FE track its
  // interpolation and the loaded element's compliance), kept per wheel for the last place:
  // the Newton iterations and the Jacobian's columns at one t all read it.
  struct PlaceCache {
    double x = std::numeric_limits<double>::quiet_NaN(), origin = 0.0;
    bool on_rail = false;
    RailPose irregularity;
    RailPoint point;
    LoadCompliance compliance;
  };
  mutable std::array<PlaceCache, kWheels> place_cache_{};
};

}  // namespace railflex::model
