#include "model/system/vehicle_track_system.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>

#include "model/common/errors.hpp"
#include "model/system/contact_active_set.hpp"
#include "model/system/jacobian_pattern.hpp"
#include "model/system/linear_assembly.hpp"
#include "model/system/static_equilibrium.hpp"
#include "model/system/system_outputs.hpp"
#include "model/system/track_window.hpp"
#include "model/system/wheelset_modes.hpp"
#include "model/track/track_model.hpp"
#include "model/vehicle/vehicle.hpp"

namespace railflex::model {

namespace {
std::unique_ptr<TrackModel> make_track(const SystemConfig& c, const TrackWindowState& window) {
  if (c.track.kind != TrackKind::kFlexible) return nullptr;
  TrackParams p = c.track.params;
  p.sleeper_count = window.sleepers();  // a moving window: as many as the window needs
  // The rails lie where the contact geometry puts the section centroid of the inclined rail
  // (one definition for the track and the coupling, docs/track.md "Rail axis"); the track
  // file's half_spacing serves track-only studies.
  p.rail_half_spacing = coupled_rail_axis(c).y;
  if (window.moving()) p.ends.length = c.track.window_end_zone;
  auto track = std::make_unique<TrackModel>(p);
  track->set_torque_patch(c.contact.rail_torque_patch);
  return track;
}

std::array<double, kWheelsets> wheelset_start_x(const SystemConfig& c, const Vehicle& vehicle) {
  std::array<double, kWheelsets> x{};
  for (int k = 1; k <= kWheelsets; ++k)
    x[static_cast<std::size_t>(k - 1)] = c.start_position + vehicle.wheel_contact_point(k, 0).x();
  return x;
}

std::array<double, kWheelsets> wheelset_offsets(const Vehicle& vehicle) {
  std::array<double, kWheelsets> x{};
  for (int k = 1; k <= kWheelsets; ++k)
    x[static_cast<std::size_t>(k - 1)] = vehicle.wheel_contact_point(k, 0).x();
  return x;
}

ActiveSetOptions active_set_options(const ContactConfig& c) {
  ActiveSetOptions o;
  o.h_on = c.second_point_gap;
  o.h_off = 2 * c.second_point_gap;
  return o;
}
}  // namespace

// The parts, in construction order (each refers to the ones above it).
struct VehicleTrackSystem::Impl {
  SystemConfig cfg;
  Vehicle vehicle;
  SelectedModes modes;
  TrackWindowState window;  // where the FE track lies (moves at the shifts)
  std::unique_ptr<TrackModel> track;
  StateLayout layout;
  LinearParts linear;
  WheelRailCoupling coupling;
  ContactActiveSet active;
  CouplingPattern pattern;
  SystemOutputs outputs;
  // Start state: the static equilibrium, or a given state with its own active set.
  std::vector<double> y_static, y_init;
  ContactActiveSet::Slots active_init{};
  int static_iterations = 0;
  double static_residual = 0;
  // M, C, K by rows for the residual's one pass (linear parts in the residual below).
  LinearRows linear_rows;
  // Scratch (allocated once).
  ContactEvaluation eval;
  ContactJacobianScratch jac_scratch;

  explicit Impl(const SystemConfig& config)
      : cfg(config),
        vehicle(cfg.vehicle, VehicleOptions{cfg.wheelset_spin, cfg.speed}),
        modes(select_modes(cfg.wheelset)),
        window(cfg, wheelset_start_x(cfg, vehicle)),
        track(make_track(cfg, window)),
        layout(make_state_layout(vehicle, modes.count(), track ? track->size() : 0)),
        linear(
            assemble_linear_parts(vehicle, layout, modes, track.get(), cfg.lateral_acceleration)),
        coupling(cfg, layout, modes, track.get(), window, wheelset_offsets(vehicle)),
        active(coupling, layout, active_set_options(cfg.contact)),
        pattern(layout, linear.jacobian, track.get(), cfg.track.window_half_elements,
                cfg.contact.reserve_frozen_points),
        outputs(layout, coupling, active, linear, vehicle),
        linear_rows(linear),
        eval(static_cast<int>(layout.force_rows[0].size())),
        jac_scratch(layout) {
    if (track) {
      const double length = track->layout().rail_length();
      for (int k = 1; k <= kWheelsets; ++k) {
        const double x = coupling.wheelset_track_x(k, 0.0);
        if (x < 0.0 || x > length)
          throw InputError("run.x_start: wheelset " + std::to_string(k) +
                           " starts at x = " + std::to_string(x) + " m, outside the FE track [0, " +
                           std::to_string(length) + "] m");
      }
    }
    pattern.move_windows(coupling, active, window, 0.0, true);
  }

  // The shift of a moving track window: the track state (q, v and their derivatives) moves
  // back by the shift's bays, the origin forward.
  void shift_track(std::span<double> y, std::span<double> yp) {
    const TrackLayout& tl = track->layout();
    for (std::span<double> v : {y, yp})
      for (int block : {layout.t0, layout.nq + layout.t0})
        tl.shift_back(
            v.subspan(static_cast<std::size_t>(block), static_cast<std::size_t>(layout.nt)),
            window.shift_bays());
    window.shift();
  }
  // After a shift the end zones keep a residual in the force rows (their graded dashpots meet
  // shifted velocities; the bays entering at rest meet the field left ahead). F_v is linear in
  // v' with the constant, positive definite M, so v' -= M^-1 F_v makes (y, y') consistent
  // again exactly, without IDACalcIC (docs/track-window.md). False: the residual failed.
  bool make_consistent_after_shift(double t, std::span<const double> y, std::span<double> yp) {
    if (mass_factor.rows() == 0) {
      mass_factor.compute(linear.mass);
      if (mass_factor.info() != Eigen::Success) return false;
      shift_residual.resize(static_cast<std::size_t>(layout.n));
    }
    if (!residual(t, y, yp, shift_residual, true)) return false;
    const Eigen::Map<const Eigen::VectorXd> rv(shift_residual.data() + layout.nq, layout.nq);
    const Eigen::VectorXd dvp = mass_factor.solve(rv);
    for (int i = 0; i < layout.nq; ++i) yp[static_cast<std::size_t>(layout.nq + i)] -= dvp(i);
    return true;
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> mass_factor;  // at the first shift
  std::vector<double> shift_residual;
  // Index of the shift root (after the contact roots).
  static constexpr int kShiftRoot = ContactActiveSet::kRootsPerWheel * kWheels;

  // F(t, y, y'); with_external = false leaves out f_e (the static problem is under gravity).
  bool residual(double t, std::span<const double> y, std::span<const double> yp,
                std::span<double> res, bool with_external);
  void solve_static();
};

bool VehicleTrackSystem::Impl::residual(double t, std::span<const double> y,
                                        std::span<const double> yp, std::span<double> res,
                                        bool with_external) {
  const int nq = layout.nq;
  Eigen::Map<const Eigen::VectorXd> q(y.data(), nq), v(y.data() + nq, nq), qp(yp.data(), nq),
      vp(yp.data() + nq, nq);
  Eigen::Map<Eigen::VectorXd> rq(res.data(), nq), rv(res.data() + nq, nq);
  // Kinematics: q' - v = 0.
  rq = qp - v;
  // Dynamics: M v' + C v + K q - f_g - f_e - f_c = 0 (Zhong et al. 2016 eq. 1;
  // docs/coupled-model.md).
  // One pass over the union of the rows of M, C and K (LinearRows).
  linear_rows.apply(vp.data(), v.data(), q.data(), rv.data());
  rv -= linear.gravity;
  if (with_external) rv -= linear.external;
  // Contact: f_c on the wheelset DOFs, modes and rail DOFs; g(t, q, s) = 0 for the active
  // points, s - s_frozen = 0 for the frozen ones (docs/coupled-model.md, "Contact events");
  // on the FE track the rail loads r - scale sum(wrenches of the wheel's active points) = 0
  // (docs/coupled-model.md, "A wheel inside a rail element").
  for (int i = layout.r0; i < layout.n; ++i)
    res[static_cast<std::size_t>(i)] = y[static_cast<std::size_t>(i)];
  for (int c = 0; c < kContactSlots; ++c) {
    double* gc = res.data() + layout.s(c);
    if (!active.active(c)) {
      const ContactParams& fz = active.frozen(c);
      for (int i = 0; i < 4; ++i) gc[i] = y[static_cast<std::size_t>(layout.s(c) + i)] - fz(i);
      continue;
    }
    if (!coupling.evaluate(t, y, c, eval)) return false;
    for (int i = 0; i < 4; ++i) gc[i] = eval.g[static_cast<std::size_t>(i)];
    // Outside the model's domain: a point this close to its fold. The step is retried
    // shorter, so that the fold root is located first and the point switched.
    if (active.too_close_to_fold(eval.state.conformity)) return false;
    const auto& vr = layout.force_rows[static_cast<std::size_t>(wheel_wheelset(slot_wheel(c)) - 1)];
    for (std::size_t i = 0; i < vr.size(); ++i)
      rv(vr[i]) -= eval.wheelset_forces(static_cast<Eigen::Index>(i));
    if (track) {
      for (int i = 0; i < kRailPointDofs; ++i)
        rv(eval.rail_dofs[static_cast<std::size_t>(i)]) -=
            eval.rail_forces[static_cast<std::size_t>(i)];
      double* rr = res.data() + layout.rail_load(slot_wheel(c));
      for (int i = 0; i < kRailLoadSize; ++i)
        rr[i] -= coupling.rail_load_scale(i) * eval.rail_wrench(i + 1);
    }
  }
  return true;
}

void VehicleTrackSystem::Impl::solve_static() {
  StaticSolveParts parts{vehicle,
                         layout,
                         linear,
                         track.get(),
                         cfg.geometry.tape_circle_y(),
                         coupling,
                         active,
                         pattern,
                         [this](std::span<const double> yy, std::span<double> res) {
                           const std::vector<double> zero(yy.size(), 0.0);
                           return residual(0.0, yy, zero, res, false);
                         },
                         [this](std::span<const double> yy, std::span<double> values) {
                           return contact_jacobian(coupling, active, layout, pattern, 0.0, yy, 0.0,
                                                   values, jac_scratch);
                         }};
  StaticEquilibrium s = solve_static_equilibrium(parts);
  y_static = std::move(s.y);
  static_iterations = s.iterations;
  static_residual = s.residual_norm;
}

VehicleTrackSystem::VehicleTrackSystem(const SystemConfig& config) {
  validate(config);
  impl_ = std::make_unique<Impl>(config);
  impl_->solve_static();
  impl_->y_init = impl_->y_static;
  impl_->active_init = impl_->active.slots();
}
VehicleTrackSystem::~VehicleTrackSystem() = default;

void VehicleTrackSystem::set_initial_state(std::span<const double> y0) {
  if (y0.size() != size()) throw std::invalid_argument("set_initial_state: wrong size");
  impl_->y_init.assign(y0.begin(), y0.end());
  impl_->active.classify_initial(impl_->y_init);
  impl_->pattern.sync(impl_->active);
  impl_->active_init = impl_->active.slots();
}
std::span<const double> VehicleTrackSystem::static_state() const { return impl_->y_static; }

std::size_t VehicleTrackSystem::size() const { return static_cast<std::size_t>(impl_->layout.n); }
int VehicleTrackSystem::num_q() const { return impl_->layout.nq; }
int VehicleTrackSystem::num_vehicle_dofs() const { return impl_->layout.nv; }
int VehicleTrackSystem::track_offset() const { return impl_->layout.t0; }
const TrackModel* VehicleTrackSystem::track() const { return impl_->track.get(); }
std::vector<int> VehicleTrackSystem::end_zone_positions() const {
  if (!impl_->track) return {};
  auto dofs = impl_->track->end_zone_dofs();
  for (int& d : dofs) d += track_offset();
  return dofs;
}
int VehicleTrackSystem::num_modes_per_wheelset() const { return impl_->layout.nm; }
int VehicleTrackSystem::num_contacts() const { return kWheels; }
int VehicleTrackSystem::points_per_wheel() const { return kPointsPerWheel; }
int VehicleTrackSystem::active_points(int wheel) const {
  return impl_->active.active_points(wheel);
}
long VehicleTrackSystem::dropped_loaded_contacts() const { return impl_->active.dropped_loaded(); }
long VehicleTrackSystem::fold_jumps() const { return impl_->active.fold_jumps(); }
long VehicleTrackSystem::candidate_searches() const { return impl_->active.candidate_searches(); }
int VehicleTrackSystem::window_moves() const { return impl_->pattern.window_moves(); }
long VehicleTrackSystem::track_shifts() const { return static_cast<long>(impl_->window.shifts()); }
long VehicleTrackSystem::pattern_switches() const { return impl_->pattern.switches(); }
int VehicleTrackSystem::modal_index(int ws, int j) const { return impl_->layout.modal(ws, j); }
const Vehicle& VehicleTrackSystem::vehicle() const { return impl_->vehicle; }
const SystemConfig& VehicleTrackSystem::config() const { return impl_->cfg; }
int VehicleTrackSystem::static_iterations() const { return impl_->static_iterations; }
double VehicleTrackSystem::static_residual() const { return impl_->static_residual; }
const SparsityPattern& VehicleTrackSystem::jacobian_pattern() const {
  return impl_->pattern.pattern();
}
std::uint64_t VehicleTrackSystem::pattern_revision() const { return impl_->pattern.revision(); }
std::size_t VehicleTrackSystem::num_roots() const {
  return static_cast<std::size_t>(Impl::kShiftRoot + 1);
}
std::size_t VehicleTrackSystem::second_order_positions() const {
  return static_cast<std::size_t>(impl_->layout.nq);
}

bool VehicleTrackSystem::do_residual(double t, std::span<const double> y,
                                     std::span<const double> yp, std::span<double> res) {
  return impl_->residual(t, y, yp, res, true);
}

// J = dF/dy + cj dF/dy': constant linear part + forward differences on each contact's block.
bool VehicleTrackSystem::do_jacobian(double t, std::span<const double> y, std::span<const double>,
                                     double cj, std::span<double> values) {
  Impl& s = *impl_;
  return contact_jacobian(s.coupling, s.active, s.layout, s.pattern, t, y, cj, values,
                          s.jac_scratch);
}

void VehicleTrackSystem::do_prepare_jacobian(double t, std::span<const double>) {
  Impl& s = *impl_;
  if (!s.pattern.move_windows(s.coupling, s.active, s.window, t, false)) s.pattern.sync(s.active);
}

void VehicleTrackSystem::do_variable_kinds(std::span<VariableKind> kinds) const {
  for (int i = 0; i < impl_->layout.n; ++i)
    kinds[static_cast<std::size_t>(i)] =
        i < impl_->layout.s0 ? VariableKind::Differential : VariableKind::Algebraic;
}

void VehicleTrackSystem::do_initial_guess(std::span<double> y0, std::span<double> yp0) {
  // A solve starts from the initial state's active set of contact points and track window.
  impl_->active.restore(impl_->active_init);
  impl_->window.reset();
  impl_->pattern.sync(impl_->active);
  std::copy(impl_->y_init.begin(), impl_->y_init.end(), y0.begin());
  std::fill(yp0.begin(), yp0.end(), 0.0);
}

bool VehicleTrackSystem::do_roots(double t, std::span<const double> y, std::span<const double>,
                                  std::span<double> g) const {
  // Contact switches, then the shift of a moving track window: the leading wheelset's distance
  // to the next shift position (1 m on a fixed track: never crosses).
  const Impl& s = *impl_;
  g[Impl::kShiftRoot] =
      s.window.moving() ? s.window.next_shift_x() - s.coupling.wheelset_x(1, t) : 1.0;
  return s.active.roots(t, y, g.first(static_cast<std::size_t>(Impl::kShiftRoot)));
}

EventAction VehicleTrackSystem::do_handle_event(double t, std::span<double> y, std::span<double> yp,
                                                std::span<const int> direction) {
  Impl& s = *impl_;
  // A window shift moves the track state by whole bays: away from the window's ends an exact
  // translation; the residual it leaves in the end zones is removed through v' (above), so IDA
  // restarts from the shifted state as it stands. A contact switch asks for IDACalcIC.
  bool shifted = false, switched = false;
  if (direction[Impl::kShiftRoot] != 0) s.shift_track(y, yp), shifted = true;
  // Contact switches; root 0 (loss / regain of point 0) changes nothing in the DAE.
  const auto contact = direction.first(static_cast<std::size_t>(Impl::kShiftRoot));
  bool relevant = false;
  for (std::size_t i = kWheels; i < contact.size(); ++i) relevant |= contact[i] != 0;
  if (relevant && s.active.classify(t, y, contact)) s.pattern.sync(s.active), switched = true;
  if (switched) return EventAction::Reinitialise;
  if (shifted)
    return s.make_consistent_after_shift(t, y, yp) ? EventAction::Restart
                                                   : EventAction::Reinitialise;
  return EventAction::Continue;
}

void VehicleTrackSystem::do_step_completed(double t, std::span<const double> y,
                                           std::span<const double>) {
  impl_->active.advance(t, y);
}

bool VehicleTrackSystem::contact_state(double t, std::span<const double> y, int c,
                                       WheelContactState& out) const {
  if (c < 0 || c >= kContactSlots) return false;
  if (!impl_->active.active(c)) {
    out = WheelContactState{};
    out.gap = 1.0;  // frozen slot: no contact
    return true;
  }
  ContactEvaluation e(static_cast<int>(impl_->layout.force_rows[0].size()));
  if (!impl_->coupling.evaluate(t, y, c, e)) return false;
  out = e.state;
  return true;
}

double VehicleTrackSystem::energy(double t, std::span<const double> y) const {
  return impl_->outputs.energy(t, y);
}

std::vector<std::string> VehicleTrackSystem::output_names() const { return impl_->outputs.names(); }
std::vector<std::string> VehicleTrackSystem::output_units() const { return impl_->outputs.units(); }
void VehicleTrackSystem::do_outputs(double t, std::span<const double> y, std::span<const double> yp,
                                    std::span<double> out) const {
  impl_->outputs.evaluate(t, y, yp, out);
}

std::vector<ModelFigure> VehicleTrackSystem::model_figures() const {
  std::vector<ModelFigure> f;
  auto count = [&](std::string name, double value) { f.push_back({std::move(name), value, true}); };
  count("unknowns", static_cast<double>(size()));
  count("q", num_q());
  count("vehicle_dofs", num_vehicle_dofs());
  count("modes_per_wheelset", num_modes_per_wheelset());
  count("track_dofs", num_q() - track_offset());
  count("contact.wheels", num_contacts());
  count("contact.points_per_wheel", points_per_wheel());
  for (int w = 0; w < kWheels; ++w)
    count("contact.active_points_at_end." + wheel_name(w), active_points(w));
  count("contact.dropped_loaded_contacts", static_cast<double>(dropped_loaded_contacts()));
  count("contact.candidate_searches", static_cast<double>(candidate_searches()));
  count("contact.fold_jumps", static_cast<double>(fold_jumps()));
  count("contact.window_moves", window_moves());
  count("track.window_moving", impl_->window.moving() ? 1 : 0);
  count("track.window_sleepers", impl_->window.moving() ? impl_->window.sleepers() : 0);
  count("track.window_shifts", static_cast<double>(impl_->window.shifts()));
  // The kept wheelset modes (for plots and studies: the frequencies a flexible model resolves):
  // frequency [Hz], damping ratio, kind (0 bending, 1 umbrella, 2 torsion, 3 axial, 4 other) and
  // bending plane (0 none, 1 vertical, 2 horizontal).
  for (int j = 0; j < impl_->modes.count(); ++j) {
    const auto& m = impl_->modes.mode(j);
    const std::string key = "wheelset.mode" + std::to_string(j + 1) + ".";
    f.push_back({key + "frequency_hz", m.frequency_hz, false});
    f.push_back({key + "damping_ratio", impl_->modes.zeta[static_cast<std::size_t>(j)], false});
    count(key + "kind", static_cast<double>(static_cast<int>(m.kind)));
    count(key + "plane", static_cast<double>(static_cast<int>(m.plane)));
  }
  count("static_equilibrium.newton_iterations", static_iterations());
  f.push_back({"static_equilibrium.residual_norm", static_residual(), false});
  return f;
}

std::string VehicleTrackSystem::variable_name(std::size_t i) const {
  return model::variable_name(impl_->layout, impl_->vehicle, impl_->track.get(),
                              static_cast<int>(i));
}

}  // namespace railflex::model
