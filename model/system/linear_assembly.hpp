#pragma once
// The linear parts of the coupled DAE, assembled once (docs/coupled-model.md, "Residual"):
//
//   F_v = M v' + C v + K q - f_g - f_e - f_c(t, q, v, s)
//
// M, C, K: the vehicle's bodies and suspension elements (model/vehicle), the primary elements
// with the bearing shapes of the wheelset modes on their wheelset end (virtual work:
// u_bearing = G q + Phi^b eta), the modal mass, damping 2 zeta omega m and stiffness
// omega^2 m of every kept mode, and the FE track block (model/track) at its offset.
// f_g gravity on the vehicle (the track's own weight is in its reference state); f_e the
// uniform lateral load m a_y of every body (SystemConfig::lateral_acceleration).
// Also the constant part of the Jacobian J = dF/dy + cj dF/dy' as (row, col, dy, dy') entries:
// q-rows (cj I | -I), v-rows (K | C + cj M).

#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "model/dae/sparsity.hpp"
#include "model/system/state_layout.hpp"
#include "model/system/wheelset_modes.hpp"
#include "model/vehicle/spring_damper.hpp"

namespace railflex::model {

struct LinearJacobianEntry {
  Index row, col;
  double dy, dyp;  // dF/dy and dF/dy' at (row, col)
};

struct LinearParts {
  Eigen::SparseMatrix<double> mass, damping, stiffness;  // nq x nq
  Eigen::VectorXd gravity, external;                     // f_g, f_e (nq)
  std::vector<LinearJacobianEntry> jacobian;             // the constant part of J
  // Wheelset end of each primary element (rigid map plus bearing modal columns), in the
  // order of Vehicle::axle_boxes(): the axle-box motion, for the acceleration channels.
  std::vector<PointMap> axle_box_maps;
};

// M v' + C v + K q in one pass: the union of the three row patterns, one column index and the
// three values per entry, so the residual reads each index once (the three row-major
// products took about half of a residual on the paper's FE cases).
class LinearRows {
 public:
  explicit LinearRows(const LinearParts& parts);
  // out_i = sum_j M_ij vp_j + C_ij v_j + K_ij q_j, for the nq rows. Allocation-free.
  void apply(const double* vp, const double* v, const double* q, double* out) const noexcept;

 private:
  struct Entry {
    double m, c, k;
  };
  std::vector<int> row_ptr_;
  std::vector<std::int32_t> col_;
  std::vector<Entry> val_;
};

LinearParts assemble_linear_parts(const Vehicle& vehicle, const StateLayout& layout,
                                  const SelectedModes& modes, const TrackModel* track,
                                  double lateral_acceleration);

}  // namespace railflex::model
