#pragma once
// The Jacobian J = dF/dy + cj dF/dy' of the coupled model (docs/coupled-model.md, "Jacobian"):
// the constant linear part (linear_assembly.hpp) plus, for every contact slot, the block of its
// wheelset's force rows and its 4 g-rows against its wheelset DOFs (q, v) and its contact
// parameters, and on the FE track the coupling of that block to every rail DOF of the contact's
// rail-node window and the rail-rail blocks of the window's elements. The contact blocks are
// forward differences of the contact evaluation.
//
// A window is the rail elements around the contact position, wide enough for the contact to
// stay inside it for many steps; move_windows() moves every window ahead of its wheel when
// one gets within an element of its window's edge, so the pattern (and KLU's symbolic
// analysis) changes every few metres, not every step.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "model/dae/sparsity.hpp"
#include "model/system/contact_active_set.hpp"
#include "model/system/linear_assembly.hpp"

namespace railflex::model {

class CouplingPattern {
 public:
  // reserve_frozen_points: a frozen slot keeps its full block (a switch never changes the
  // pattern) or only its diagonal (ContactConfig::reserve_frozen_points).
  CouplingPattern(const StateLayout& layout, const std::vector<LinearJacobianEntry>& linear,
                  const TrackModel* track, int window_half_elements, bool reserve_frozen_points);

  // Moves the windows if a wheel is within one element of its window's edge (or if forced)
  // and rebuilds the pattern (revision + 1); true if it did. On a moving track window the
  // windows cover each wheel's travel over an epoch (track_window.hpp): they are placed once
  // and never move, so the pattern stays the same through the shifts.
  bool move_windows(const WheelRailCoupling& coupling, const ContactActiveSet& active,
                    const TrackWindowState& track_window, double t, bool force);
  // Rebuilds the pattern if the active set differs from the one it was built for (frozen
  // points not reserved); true if it did.
  bool sync(const ContactActiveSet& active);

  const SparsityPattern& pattern() const { return pattern_; }
  std::uint64_t revision() const { return revision_; }
  int window_moves() const { return window_moves_; }
  long switches() const { return switches_; }
  // J's constant part on the pattern: values = linear_dy + cj linear_dyp.
  const std::vector<double>& linear_dy() const { return lin_y_; }
  const std::vector<double>& linear_dyp() const { return lin_yp_; }

 private:
  void build(const ContactActiveSet& active);
  const StateLayout& layout_;
  const std::vector<LinearJacobianEntry>& linear_;
  const TrackModel* track_;
  int half_;
  bool reserve_;
  SparsityPattern pattern_;
  std::vector<double> lin_y_, lin_yp_;
  std::array<NodeWindow, kWheels> window_{};
  std::array<bool, kContactSlots> built_for_{};  // the active set the pattern was built for
  std::uint64_t revision_ = 0;
  int window_moves_ = 0;
  long switches_ = 0;
};

// Scratch of contact_jacobian() (allocated once).
struct ContactJacobianScratch {
  explicit ContactJacobianScratch(const StateLayout& layout);
  std::vector<double> y;
  ContactEvaluation base, perturbed;
  // One column of the contact's outputs (wheelset forces, g, rail forces, rail-load rows), and
  // the ten columns with respect to the rail section's pose and velocity (FE track).
  Eigen::VectorXd column;
  std::array<Eigen::VectorXd, 10> section;
};

// J on the pattern: the linear part plus the forward-difference contact blocks at (t, y). On
// the FE track a contact sees the rail DOFs and its rail loads only through the section's pose
// and velocity under the wheel (h q + C W, h v + V rate W), so their columns are the ten
// section columns times h, C and V rate (10 differences instead of 2 dof_count + 5).
// False if a contact evaluation failed.
bool contact_jacobian(const WheelRailCoupling& coupling, const ContactActiveSet& active,
                      const StateLayout& layout, const CouplingPattern& pattern, double t,
                      std::span<const double> y, double cj, std::span<double> values,
                      ContactJacobianScratch& scratch);

}  // namespace railflex::model
