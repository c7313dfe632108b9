#pragma once
// The discretely supported ballasted track (Zhai's triple-layer model) as linear
// sparse matrices M, C, K, assembled once, and the moving-load operators the
// wheel-rail coupling evaluates at the contact position.
//
// Coupling into the residual DAE  M v' + C v + K q = f(t, q, v, s):
//   - TrackModel::mass()/damping()/stiffness() are the track block of M, C, K
//     in the numbering of layout(); the DAE adds them at the track block's
//     first index `offset`.
//   - rail_point(rail, x, p, offset) fills a fixed-size RailPoint without allocating:
//     pose = p.h * q[p.dofs] is the rail section pose at x (u, v, w, roll,
//     pitch, yaw) in the track frame, and the same h gives the velocity.
//   - add_load(p, wrench, f) adds p.h^T * wrench to f[p.dofs]: the consistent
//     nodal loads of a force (Fx, Fy, Fz) and moment (Mx, My, Mz) at x acting on
//     the rail axis. It is the exact transpose of the interpolation.
//   - node_window(rail, x, half) names the rail nodes around x whose DOFs a
//     contact at x couples to; the DAE keeps a fixed Jacobian pattern while
//     window.contains(x) holds.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "model/track/track_layout.hpp"
#include "model/track/track_params.hpp"

namespace Eigen {
template <typename Scalar, int Options, typename StorageIndex>
class SparseMatrix;
}  // namespace Eigen

namespace railflex::model {

using SparseMatrixD = Eigen::SparseMatrix<double, 0, int>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// Interpolation at one point of one rail: up to 3 nodes x 5 DOFs (a load spread over a patch
// that covers a node reaches the elements either side of it; a point load, 2 nodes).
inline constexpr int kRailPointDofs = 3 * kRailNodeDofs;
struct RailPoint {
  Rail rail = Rail::left;
  int element = -1;                        // rail element containing x
  double xi = 0.0;                         // local coordinate of x in it, [0, 1]
  double patch = 0.0;                      // half-length of the load patch [m] (0: a point)
  double torque_patch = 0.0;               // half-length over which its torque is spread (>= patch)
  int first_node = 0;                      // the nodes first_node, +1, +2 (dofs node-major)
  int dof_count = 2 * kRailNodeDofs;       // dofs[0 .. dof_count) carry weight; the rest are 0
  std::array<int, kRailPointDofs> dofs{};  // layout() indices + dof_offset
  // Rows: u (always 0: no axial DOF), v, w, roll, pitch = -dz_dx, yaw = dy_dx.
  Eigen::Matrix<double, 6, kRailPointDofs> h = Eigen::Matrix<double, 6, kRailPointDofs>::Zero();
  // dh/dx: the change of the pose with the position x at fixed q, for the
  // contact Jacobian with respect to x and for convective terms (V dpose/dx).
  // Row w gives dw/dx (for Timoshenko dw/dx = -pitch + shear strain).
  Eigen::Matrix<double, 6, kRailPointDofs> dh_dx = Eigen::Matrix<double, 6, kRailPointDofs>::Zero();
};

// The loaded element's own compliance at a rail point (docs/track.md, "A load inside an
// element"): a wrench w = (Fx, Fy, Fz, Mx, My, Mz) on the rail axis at the point makes the
// section pose there h q + c w, the exact static deflection of the rail between its nodes
// (the 2-node element's interpolation alone misses the element's own deflection under the
// load: T a b / (G J L) in torsion, P a^3 b^3 / (3 EI L^3) + P a b / (kGA L) in bending);
// a load moving at V along +x adds V rate w to the section's material velocity there.
// Row and column order as in RailPoint::h (u, v, w, roll, pitch, yaw); u is zero.
// inertia: the bubble's inertia on the nodes (docs/track.md, "Bubble inertia"): a load w moving
// at V makes the nodal loads h^T w - V^2 inertia w; columns in RailPoint::dofs order.
struct LoadCompliance {
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> rate = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, kRailPointDofs, 6> inertia =
      Eigen::Matrix<double, kRailPointDofs, 6>::Zero();
};

// The rail nodes [first_node, last_node] around a position; the window is valid
// for contact positions x_min <= x <= x_max.
struct NodeWindow {
  Rail rail = Rail::left;
  int first_node = 0, last_node = 0;
  double x_min = 0.0, x_max = 0.0;
  bool contains(double x) const { return x >= x_min && x <= x_max; }
  int node_count() const { return last_node - first_node + 1; }
  int dof_count() const { return kRailNodeDofs * node_count(); }
};

class TrackModel {
 public:
  explicit TrackModel(const TrackParams& params);  // validates, then assembles once
  ~TrackModel();
  TrackModel(TrackModel&&) noexcept;
  TrackModel& operator=(TrackModel&&) noexcept;

  const TrackParams& params() const { return params_; }
  const TrackLayout& layout() const { return layout_; }
  int size() const { return layout_.size(); }

  const SparseMatrixD& mass() const;
  const SparseMatrixD& damping() const;  // includes the end-zone dashpots
  const SparseMatrixD& stiffness() const;

  // Fills p for the point x on rail, 0 <= x <= rail_length(); false (p
  // untouched) if x lies outside the rail. Allocation-free. dof_offset is added
  // to every index, for a track block embedded at that offset in a larger system.
  // patch > 0: the load (and the pose it reads) spread over [x - patch, x + patch] as the
  // line load of a Hertz patch of that half-length, 3/(4 patch) (1 - s^2/patch^2) (at most
  // 0.45 element lengths): its nodal loads then change smoothly as it crosses a node
  // (docs/track.md, "A load inside an element").
  // The torque M_x of a patch load is spread over max(patch, torque_patch()) (set_torque_patch).
  bool rail_point(Rail rail, double x, RailPoint& p, int dof_offset = 0,
                  double patch = 0.0) const noexcept;
  // Spreads the torque of patch loads over [x - eps, x + eps] with the same Hertz weight
  // (0: over the load patch; at most 0.45 element lengths are used), with the double-averaged
  // compliance a distributed torque needs (VlasovElement::patch_compliance, tabulated here;
  // docs/track.md, "Torque patch"). Call before the hot path.
  void set_torque_patch(double eps);
  double torque_patch() const;

  // The loaded element's compliance at p (filled by rail_point; for a patch, the point
  // compliance averaged with the patch's line load). Allocation-free.
  void load_compliance(const RailPoint& p, LoadCompliance& out) const noexcept;
  // Its diagonal at an element's midpoint, a scale of each component [m/N, rad/(N m)];
  // component u gets 1.
  const Vector6d& load_compliance_scale() const;

  // pose = h q_local (or velocity from v). Allocation-free.
  static Vector6d section(const RailPoint& p, const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;
  // f[p.dofs] += h^T wrench. Wrench = (Fx, Fy, Fz, Mx, My, Mz) on the rail axis.
  static void add_load(const RailPoint& p, const Vector6d& wrench,
                       Eigen::Ref<Eigen::VectorXd> f) noexcept;

  // The nodes of the elements within half_elements of the element holding x.
  NodeWindow node_window(Rail rail, double x, int half_elements) const;
  // The global DOFs of a window, ascending (out is resized; call outside the hot path).
  void window_dofs(const NodeWindow& w, std::vector<int>& out, int dof_offset = 0) const;

  // Lateral position of a rail axis: -b (left), +b (right).
  double rail_y(Rail r) const {
    return r == Rail::left ? -params_.rail_half_spacing : params_.rail_half_spacing;
  }
  // Total mass that moves with a rigid vertical (z) or lateral (y) translation.
  double rigid_mass_z() const;
  double rigid_mass_y() const;
  // The DOFs of the stations inside the absorbing end zones (distance from a rail end below
  // params().ends.length), ascending; empty without zones.
  std::vector<int> end_zone_dofs() const;

 private:
  // Which parts of a rail point's interpolation (or compliance) a call adds: the bending rows,
  // the torsion row.
  static constexpr int kBendingRows = 1, kTorsionRow = 2, kAllRows = kBendingRows | kTorsionRow;
  // Adds weight x the point interpolation at xi of the element whose first node is node
  // `slot` of p: the rows in `parts`.
  void point_h(double xi, int slot, double weight, RailPoint& p,
               int parts = kAllRows) const noexcept;
  struct Matrices;
  TrackParams params_;
  TrackLayout layout_;
  std::unique_ptr<Matrices> m_;
};

}  // namespace railflex::model
