#include "model/system/jacobian_pattern.hpp"

#include <algorithm>
#include <cmath>

namespace railflex::model {

CouplingPattern::CouplingPattern(const StateLayout& layout,
                                 const std::vector<LinearJacobianEntry>& linear,
                                 const TrackModel* track, int window_half_elements,
                                 bool reserve_frozen_points)
    : layout_(layout),
      linear_(linear),
      track_(track),
      half_(window_half_elements),
      reserve_(reserve_frozen_points) {}

void CouplingPattern::build(const ContactActiveSet& active) {
  const StateLayout& l = layout_;
  std::vector<std::pair<Index, Index>> e;
  e.reserve(linear_.size() + 4096);
  for (const auto& lin : linear_) e.emplace_back(lin.row, lin.col);
  for (int i = l.r0; i < l.n; ++i) e.emplace_back(i, i);  // rail loads: d r / d r = I + ...
  std::vector<int> wcols, wrows, wdofs;
  for (int c = 0; c < kContactSlots; ++c) {
    built_for_[static_cast<std::size_t>(c)] = active.active(c);
    if (!active.active(c) && !reserve_) {
      for (int i = 0; i < 4; ++i) e.emplace_back(l.s(c) + i, l.s(c) + i);
      continue;
    }
    const auto& vr = l.force_rows[static_cast<std::size_t>(wheel_wheelset(slot_wheel(c)) - 1)];
    wcols.clear(), wrows.clear();
    for (int i : vr) wcols.push_back(i), wcols.push_back(l.v(i)), wrows.push_back(l.v(i));
    for (int i = 0; i < 4; ++i) wcols.push_back(l.s(c) + i), wrows.push_back(l.s(c) + i);
    if (track_)  // the wheel's rail load: the point's pose reads it, its wrench enters it
      for (int i = 0; i < kRailLoadSize; ++i)
        wcols.push_back(l.rail_load(slot_wheel(c)) + i),
            wrows.push_back(l.rail_load(slot_wheel(c)) + i);
    for (int col : wcols)
      for (int row : wrows) e.emplace_back(row, col);
    if (!track_) continue;
    const NodeWindow& w = window_[static_cast<std::size_t>(slot_wheel(c))];
    track_->window_dofs(w, wdofs, l.t0);
    for (int d : wdofs) {
      for (int col : wcols) e.emplace_back(l.v(d), col);
      for (int row : wrows) e.emplace_back(row, d), e.emplace_back(row, l.v(d));
    }
    // The contact couples the DOFs of the nodes under its load patch: the two of the element
    // under it, or three where the patch covers a node (TrackModel::rail_point).
    constexpr int nd = kRailNodeDofs;
    for (int node = w.first_node; node < w.last_node; ++node) {
      const int base = (node - w.first_node) * nd;  // window_dofs is node-major
      const int end = std::min(node + 2, w.last_node) - w.first_node + 1;
      for (int a = base; a < end * nd; ++a)
        for (int b = base; b < end * nd; ++b)
          e.emplace_back(l.v(wdofs[static_cast<std::size_t>(a)]),
                         wdofs[static_cast<std::size_t>(b)]),
              e.emplace_back(l.v(wdofs[static_cast<std::size_t>(a)]),
                             l.v(wdofs[static_cast<std::size_t>(b)]));
    }
  }
  pattern_ = SparsityPattern::from_entries(l.n, l.n, std::move(e));
  lin_y_.assign(static_cast<std::size_t>(pattern_.nnz()), 0.0);
  lin_yp_ = lin_y_;
  for (const auto& lin : linear_) {
    const auto k = static_cast<std::size_t>(pattern_.find(lin.row, lin.col));
    lin_y_[k] += lin.dy, lin_yp_[k] += lin.dyp;
  }
}

bool CouplingPattern::move_windows(const WheelRailCoupling& coupling,
                                   const ContactActiveSet& active,
                                   const TrackWindowState& track_window, double t, bool force) {
  if (!track_) {
    if (force) build(active);
    return force;
  }
  const double le = track_->layout().element_length();
  if (track_window.moving()) {
    if (!force) return false;
    // Each wheel's epoch range [x0, x0 + shift length], plus half_ elements either side.
    for (int w = 0; w < kWheels; ++w) {
      const double x0 = track_window.epoch_start_local(wheel_wheelset(w));
      const Rail rail = wheel_side(w) ? Rail::right : Rail::left;
      const NodeWindow a = track_->node_window(rail, x0, half_);
      const NodeWindow b = track_->node_window(rail, x0 + track_window.shift_length(), half_);
      NodeWindow& win = window_[static_cast<std::size_t>(w)];
      win = a;
      win.last_node = b.last_node, win.x_max = b.x_max;
    }
    build(active);
    ++revision_;
    ++window_moves_;
    return true;
  }
  bool need = force;
  for (int w = 0; w < kWheels && !need; ++w) {
    const double x = coupling.wheelset_track_x(wheel_wheelset(w), t);
    const NodeWindow& win = window_[static_cast<std::size_t>(w)];
    need = !(x >= win.x_min + le && x <= win.x_max - le);
  }
  if (!need) return false;
  for (int w = 0; w < kWheels; ++w) {
    const double x = coupling.wheelset_track_x(wheel_wheelset(w), t);
    window_[static_cast<std::size_t>(w)] =
        track_->node_window(wheel_side(w) ? Rail::right : Rail::left, x + (half_ - 1) * le, half_);
  }
  build(active);
  ++revision_;
  ++window_moves_;
  return true;
}

bool CouplingPattern::sync(const ContactActiveSet& active) {
  if (reserve_) return false;  // the pattern holds every slot
  bool same = true;
  for (int c = kWheels; c < kContactSlots && same; ++c)
    same = built_for_[static_cast<std::size_t>(c)] == active.active(c);
  if (same) return false;
  build(active);
  ++revision_;
  ++switches_;
  return true;
}

ContactJacobianScratch::ContactJacobianScratch(const StateLayout& layout)
    : y(static_cast<std::size_t>(layout.n)),
      base(static_cast<int>(layout.force_rows[0].size())),
      perturbed(static_cast<int>(layout.force_rows[0].size())) {
  const auto rows =
      static_cast<Eigen::Index>(layout.force_rows[0].size()) + 4 + kRailPointDofs + kRailLoadSize;
  column.resize(rows);
  for (auto& c : section) c.resize(rows);
}

bool contact_jacobian(const WheelRailCoupling& coupling, const ContactActiveSet& active,
                      const StateLayout& l, const CouplingPattern& cp, double t,
                      std::span<const double> y, double cj, std::span<double> values,
                      ContactJacobianScratch& sc) {
  const SparsityPattern& pattern = cp.pattern();
  const auto& lin_y = cp.linear_dy();
  const auto& lin_yp = cp.linear_dyp();
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = lin_y[i] + cj * lin_yp[i];
  std::copy(y.begin(), y.end(), sc.y.begin());
  const std::span<const double> yw(sc.y);
  auto add = [&](Index row, Index col, double v) {
    if (v == 0.0) return;
    const Index k = pattern.find(row, col);
    if (k >= 0) values[static_cast<std::size_t>(k)] += v;
  };
  const bool fe_track = l.nt > 0;
  for (int i = l.r0; i < l.n; ++i) add(i, i, 1.0);  // rail loads r - scale sum(wrench)
  for (int c = 0; c < kContactSlots; ++c) {
    if (!active.active(c)) {
      // Frozen point: d(s - s_frozen)/ds = I.
      for (int i = 0; i < 4; ++i) add(l.s(c) + i, l.s(c) + i, 1.0);
      continue;
    }
    const int wheel = slot_wheel(c);
    const auto& vr = l.force_rows[static_cast<std::size_t>(wheel_wheelset(wheel) - 1)];
    const auto nr = static_cast<Eigen::Index>(vr.size());
    if (!coupling.evaluate(t, y, c, sc.base)) return false;
    // The outputs' change (perturbed - base) / h into d: wheelset forces, g, rail forces, the
    // rail-load rows (-scale wrench).
    auto difference = [&](double h, Eigen::VectorXd& d) {
      const auto& f0 = sc.base.wheelset_forces;
      const auto& f1 = sc.perturbed.wheelset_forces;
      for (Eigen::Index r = 0; r < nr; ++r) d(r) = (f1(r) - f0(r)) / h;
      for (int r = 0; r < 4; ++r)
        d(nr + r) =
            (sc.perturbed.g[static_cast<std::size_t>(r)] - sc.base.g[static_cast<std::size_t>(r)]) /
            h;
      if (!fe_track) return;
      for (int r = 0; r < kRailPointDofs; ++r)
        d(nr + 4 + r) = (sc.perturbed.rail_forces[static_cast<std::size_t>(r)] -
                         sc.base.rail_forces[static_cast<std::size_t>(r)]) /
                        h;
      for (int r = 0; r < kRailLoadSize; ++r)
        d(nr + 4 + kRailPointDofs + r) =
            -coupling.rail_load_scale(r) *
            (sc.perturbed.rail_wrench(r + 1) - sc.base.rail_wrench(r + 1)) / h;
    };
    // Column col of J from d (F_v = ... - f_c: the force rows take -d).
    auto write = [&](int col, const Eigen::VectorXd& d) {
      for (Eigen::Index r = 0; r < nr; ++r) add(l.v(vr[static_cast<std::size_t>(r)]), col, -d(r));
      for (int r = 0; r < 4; ++r) add(l.s(c) + r, col, d(nr + r));
      if (!fe_track) return;
      for (int r = 0; r < kRailPointDofs; ++r)
        add(l.v(sc.base.rail_dofs[static_cast<std::size_t>(r)]), col, -d(nr + 4 + r));
      for (int r = 0; r < kRailLoadSize; ++r)
        add(l.rail_load(wheel) + r, col, d(nr + 4 + kRailPointDofs + r));
    };
    // Absolute step 1e-8 (m, rad, m/s): far above the ~1e-10 relative jitter of the Hertz
    // eccentricity solve, far below the penetration scale 1e-5 m (truncation ~1e-4).
    auto column = [&](int col) {
      const double y0 = y[static_cast<std::size_t>(col)];
      const double h = 1e-8 * std::max(1.0, std::abs(y0));
      sc.y[static_cast<std::size_t>(col)] = y0 + h;
      const bool ok = coupling.evaluate(t, yw, c, sc.perturbed);
      sc.y[static_cast<std::size_t>(col)] = y0;
      if (!ok) return false;
      difference(h, sc.column);
      write(col, sc.column);
      return true;
    };
    for (int i : vr)
      if (!column(i) || !column(l.v(i))) return false;
    for (int i = 0; i < 4; ++i)
      if (!column(l.s(c) + i)) return false;
    if (!fe_track) continue;
    // The section columns: pose (v, w, roll, pitch, yaw) and its velocity, step 1e-8.
    for (int k = 0; k < 10; ++k) {
      RailSectionOffset offset;
      const double h = 1e-8;
      (k < 5 ? offset.pose : offset.rate)[static_cast<std::size_t>(1 + k % 5)] = h;
      if (!coupling.evaluate(t, y, c, sc.perturbed, WheelRailCoupling::Detail::kForces, &offset))
        return false;
      difference(h, sc.section[static_cast<std::size_t>(k)]);
    }
    // Rail DOFs: pose = h q, velocity = h v.
    const RailPoint& point = sc.base.rail.point;
    for (int i = 0; i < point.dof_count; ++i) {
      const int d = sc.base.rail_dofs[static_cast<std::size_t>(i)];
      for (int part = 0; part < 2; ++part) {
        sc.column.setZero();
        for (int r = 1; r < 6; ++r)
          sc.column += point.h(r, i) * sc.section[static_cast<std::size_t>(5 * part + r - 1)];
        write(part == 0 ? d : l.v(d), sc.column);
      }
    }
    // Rail loads: the unknown x_j = scale_j W_j moves the pose by C(:, j) x_j / scale_j and the
    // velocity by V rate(:, j) x_j / scale_j.
    const LoadCompliance& lc = sc.base.rail.compliance;
    for (int j = 0; j < kRailLoadSize; ++j) {
      const double inv_scale = 1.0 / coupling.rail_load_scale(j);
      sc.column.setZero();
      for (int r = 1; r < 6; ++r)
        sc.column += inv_scale * (lc.c(r, j + 1) * sc.section[static_cast<std::size_t>(r - 1)] +
                                  coupling.speed() * lc.rate(r, j + 1) *
                                      sc.section[static_cast<std::size_t>(5 + r - 1)]);
      write(l.rail_load(wheel) + j, sc.column);
    }
  }
  return true;
}

}  // namespace railflex::model
