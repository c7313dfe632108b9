#pragma once
// The coupled vehicle-track model as one residual DAE (docs/coupled-model.md):
//
//   y = [q, v, s],   F = [ q' - v ;
//                          M v' + C v + K q - f_c(t, q, v, s) - f_g - f_e ;
//                          g(t, q, s) ]
//
// This file orchestrates the parts, each of which can be read alone:
//   state_layout       where every unknown lives (q, v, s; wheels, contact slots, names);
//   wheelset_modes     the modes a wheelset model keeps (Models I-IV);
//   linear_assembly    M, C, K, f_g, f_e and the constant Jacobian part, assembled once;
//   wheel_rail_coupling one contact point: wheel and rail poses, g, Hertz, creep, loads;
//   contact_active_set the discrete contact state: active points, roots, switching rules;
//   jacobian_pattern   the Jacobian pattern, the rail-node windows, the FD contact blocks;
//   static_equilibrium the start state (damped Newton on the static problem);
//   system_outputs     the output channels and the energy.
// Track: rigid rails carrying the profiles and the irregularities (TrackKind::kRigid), or the
// FE ballasted track (model/track), whose DOFs follow the modal coordinates in q.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "model/dae/dae_system.hpp"
#include "model/system/system_config.hpp"
#include "model/system/wheel_rail_coupling.hpp"

namespace railflex::model {

class Vehicle;
class TrackModel;

class VehicleTrackSystem final : public DaeSystem {
 public:
  // Validates the configuration (InputError), assembles M, C, K once and computes the static
  // equilibrium (ModelError if Newton fails).
  explicit VehicleTrackSystem(const SystemConfig& config);
  ~VehicleTrackSystem() override;

  std::size_t size() const override;
  const SparsityPattern& jacobian_pattern() const override;
  bool has_jacobian() const override { return true; }
  std::uint64_t pattern_revision() const override;
  // Roots: per wheel, the gap of its first point (loss / regain of contact), then the extra
  // points' switches (docs/coupled-model.md, "Contact events").
  std::size_t num_roots() const override;
  // Channel names exactly as the output contract (docs/channels.md gives unit and sign).
  std::vector<std::string> output_names() const override;
  std::vector<std::string> output_units() const override;
  // Sizes, contact counters and the static solve (docs/run.md, summary.json "model").
  std::vector<ModelFigure> model_figures() const override;
  // Layout y = [q, v, s] with F_q = q' - v (num_q() positions); the fixed-step second-order
  // methods take the nested form instead (the contact parameters s).
  std::size_t second_order_positions() const override;
  bool second_order_methods_apply() const override { return false; }
  std::string variable_name(std::size_t i) const override;

  // Replaces the initial state (default: the static equilibrium) returned by initial_guess(),
  // e.g. the equilibrium plus an initial velocity; y0 has size(); y'0 is returned as 0 and
  // made consistent by the integrator's initial-condition step.
  void set_initial_state(std::span<const double> y0);
  // The static equilibrium state (y, with v = 0 and consistent s).
  std::span<const double> static_state() const;

  // Sizes and layout.
  int num_q() const;                // vehicle DOFs + modal coordinates + track DOFs
  int track_offset() const;         // index in q of the first FE track DOF (num_q() if rigid)
  const TrackModel* track() const;  // null on rigid rails
  // Indices in q of the track DOFs inside the FE track's absorbing end zones (ascending; empty
  // on rigid rails): artificial boundary regions whose state matters only through what they
  // reflect, so that the solver may hold them to a looser absolute tolerance
  // (solver.end_zone_atol_factor, docs/track-window.md).
  std::vector<int> end_zone_positions() const;
  int num_vehicle_dofs() const;  // first num_vehicle_dofs() entries of q
  int num_modes_per_wheelset() const;
  int num_contacts() const;  // 8 (one per wheel, w1l, w1r, ..., w4r)
  // Contact points per wheel (3): point k of wheel w is contact slot w + 8 k of
  // contact_state(); point 0 is always active, the others when the events made them so.
  int points_per_wheel() const;
  int active_points(int wheel) const;  // 1..points_per_wheel(), now
  // Loaded points given up for a penetrating extra point (0 unless all slots were in use).
  long dropped_loaded_contacts() const;
  long candidate_searches() const;  // global searches done for second-point candidates
  long fold_jumps() const;          // first points moved at a fold (their minimum vanished)
  int window_moves() const;         // rail-node window moves so far (FE track)
  long track_shifts() const;        // moving track window: bay shifts so far
  long pattern_switches() const;    // pattern rebuilds for a changed active set
  int modal_index(int wheelset, int mode) const;  // index in q of mode j (0-based) of ws k (1..4)
  const Vehicle& vehicle() const;
  const SystemConfig& config() const;

  // Contact state of contact slot c at (t, y): point c / 8 of wheel c % 8 (c < 8: the first
  // point; zero force and gap 1 m for an inactive point); false if the geometry failed.
  bool contact_state(double t, std::span<const double> y, int c, WheelContactState& out) const;
  // Mechanical energy at y: 1/2 v^T M v + 1/2 q^T K q - f_g^T q (+ contact potential
  // int N d(delta) = 2/5 C_H delta^(5/2) with C_H frozen at y) [J].
  double energy(double t, std::span<const double> y) const;
  // Newton iterations and final residual norm of the static solve.
  int static_iterations() const;
  double static_residual() const;

 protected:
  bool do_residual(double t, std::span<const double> y, std::span<const double> yp,
                   std::span<double> res) override;
  bool do_jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                   std::span<double> values) override;
  // Moves the rail-node windows (FE track) so that each wheel stays inside its window; the
  // pattern then changes (pattern_revision() + 1) every few metres of travel. With
  // ContactConfig::reserve_frozen_points = false the pattern holds the blocks of the active
  // contact points only (a frozen point: its diagonal), so a contact switch changes it too.
  void do_prepare_jacobian(double t, std::span<const double> y) override;
  void do_variable_kinds(std::span<VariableKind> kinds) const override;
  // Restores the initial state's active contact set.
  void do_initial_guess(std::span<double> y0, std::span<double> yp0) override;
  bool do_roots(double t, std::span<const double> y, std::span<const double> yp,
                std::span<double> g) const override;
  EventAction do_handle_event(double t, std::span<double> y, std::span<double> yp,
                              std::span<const int> direction) override;
  void do_outputs(double t, std::span<const double> y, std::span<const double> yp,
                  std::span<double> out) const override;
  // The candidate contact points follow the accepted state.
  void do_step_completed(double t, std::span<const double> y, std::span<const double> yp) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace railflex::model
