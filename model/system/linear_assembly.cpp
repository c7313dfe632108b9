#include "model/system/linear_assembly.hpp"

#include <algorithm>

#include "model/track/track_model.hpp"
#include "model/vehicle/vehicle.hpp"

namespace railflex::model {

LinearParts assemble_linear_parts(const Vehicle& vehicle, const StateLayout& l,
                                  const SelectedModes& modes, const TrackModel* track,
                                  double lateral_acceleration) {
  using SpMat = Eigen::SparseMatrix<double>;
  LinearParts p;
  Triplets mt, ct, kt;
  // The vehicle without its primary elements, then the primary elements with the bearing
  // modal columns on their wheelset end.
  std::vector<int> primary;
  for (const auto& ab : vehicle.axle_boxes()) primary.push_back(ab.element);
  vehicle.append(mt, ct, kt, 0, primary);
  for (const auto& ab : vehicle.axle_boxes()) {
    SpringDamper e = vehicle.elements()[static_cast<std::size_t>(ab.element)].shifted(0);
    for (int j = 0; j < modes.count(); ++j) {
      const auto& phb = ab.side ? modes.mode(j).bearing_right : modes.mode(j).bearing_left;
      for (int r = 0; r < 3; ++r)
        e.a.add(r, l.modal(ab.wheelset, j), phb[static_cast<std::size_t>(r)]);
    }
    e.append(kt, ct, 0);
    p.axle_box_maps.push_back(e.a);
  }
  // Modal mass, damping 2 zeta omega m, stiffness omega^2 m (free-free modes are mass- and
  // stiffness-orthogonal to the rigid motion: no inertial coupling to the rigid DOFs).
  for (int k = 1; k <= kWheelsets; ++k)
    for (int j = 0; j < modes.count(); ++j) {
      const int i = l.modal(k, j);
      const double mm = modes.mass[static_cast<std::size_t>(j)];
      const double w = modes.omega[static_cast<std::size_t>(j)];
      mt.emplace_back(i, i, mm);
      ct.emplace_back(i, i, 2 * modes.zeta[static_cast<std::size_t>(j)] * w * mm);
      kt.emplace_back(i, i, w * w * mm);
    }
  if (track) {
    // Track block (model/track/track_model.hpp), at offset t0.
    auto add_track = [&](const SparseMatrixD& a, Triplets& dst) {
      for (int cc = 0; cc < a.outerSize(); ++cc)
        for (SparseMatrixD::InnerIterator it(a, cc); it; ++it)
          dst.emplace_back(l.t0 + it.row(), l.t0 + it.col(), it.value());
    };
    add_track(track->mass(), mt), add_track(track->damping(), ct),
        add_track(track->stiffness(), kt);
  }
  p.mass.resize(l.nq, l.nq), p.damping.resize(l.nq, l.nq), p.stiffness.resize(l.nq, l.nq);
  p.mass.setFromTriplets(mt.begin(), mt.end());
  p.damping.setFromTriplets(ct.begin(), ct.end());
  p.stiffness.setFromTriplets(kt.begin(), kt.end());
  p.mass.makeCompressed(), p.damping.makeCompressed(), p.stiffness.makeCompressed();
  p.gravity = Eigen::VectorXd::Zero(l.nq);
  p.gravity.head(l.nv) = vehicle.gravity();
  p.external = Eigen::VectorXd::Zero(l.nq);
  for (int b = 0; b < 3 + kWheelsets; ++b)
    p.external(vehicle.body(b).index[BodyDofs::kY]) = vehicle.body_mass(b) * lateral_acceleration;
  // Constant part of J: q-rows (cj I | -I), v-rows (K | C + cj M).
  for (int i = 0; i < l.nq; ++i) {
    p.jacobian.push_back({i, i, 0.0, 1.0});
    p.jacobian.push_back({i, l.nq + i, -1.0, 0.0});
  }
  auto add_linear = [&](const SpMat& a, int col_off, bool dyp) {
    for (int cc = 0; cc < a.outerSize(); ++cc)
      for (SpMat::InnerIterator it(a, cc); it; ++it)
        p.jacobian.push_back(
            {l.nq + it.row(), col_off + it.col(), dyp ? 0.0 : it.value(), dyp ? it.value() : 0.0});
  };
  add_linear(p.stiffness, 0, false), add_linear(p.damping, l.nq, false),
      add_linear(p.mass, l.nq, true);
  return p;
}

LinearRows::LinearRows(const LinearParts& parts) {
  using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  const RowMajor m(parts.mass), c(parts.damping), k(parts.stiffness);
  const auto n = static_cast<int>(m.rows());
  row_ptr_.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<std::pair<int, Entry>> row;
  for (int i = 0; i < n; ++i) {
    row.clear();
    auto add = [&](const RowMajor& a, double Entry::*field) {
      for (RowMajor::InnerIterator it(a, i); it; ++it) {
        auto at = std::find_if(row.begin(), row.end(),
                               [&](const auto& e) { return e.first == it.index(); });
        if (at == row.end()) at = row.insert(row.end(), {static_cast<int>(it.index()), {0, 0, 0}});
        at->second.*field += it.value();
      }
    };
    add(m, &Entry::m), add(c, &Entry::c), add(k, &Entry::k);
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [j, e] : row) col_.push_back(j), val_.push_back(e);
    row_ptr_[static_cast<std::size_t>(i) + 1] = static_cast<int>(col_.size());
  }
}

void LinearRows::apply(const double* vp, const double* v, const double* q,
                       double* out) const noexcept {
  const auto n = static_cast<int>(row_ptr_.size()) - 1;
  const std::int32_t* col = col_.data();
  const Entry* val = val_.data();
  for (int i = 0; i < n; ++i) {
    double acc = 0.0;
    for (int p = row_ptr_[static_cast<std::size_t>(i)];
         p < row_ptr_[static_cast<std::size_t>(i) + 1]; ++p) {
      const int j = col[p];
      acc += val[p].m * vp[j] + val[p].c * v[j] + val[p].k * q[j];
    }
    out[i] = acc;
  }
}

}  // namespace railflex::model
