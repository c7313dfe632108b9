#include "model/system/static_equilibrium.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "model/common/errors.hpp"
#include "model/contact/search.hpp"
#include "model/vehicle/vehicle.hpp"

namespace railflex::model {

namespace {
using SpMat = Eigen::SparseMatrix<double>;

// The start guess: wheelsets on springs, lowered onto the rails, the FE track pre-deflected,
// contact points from the global search. Sets the coupling's spin radius to the centred one.
std::vector<double> start_guess(StaticSolveParts& p, const StaticSolveOptions& o) {
  const StateLayout& l = p.layout;
  std::vector<double> y(static_cast<std::size_t>(l.n), 0.0);
  const int nqv = l.t0;  // vehicle DOFs and modal coordinates
  SpMat ks = p.linear.stiffness.topLeftCorner(nqv, nqv);
  Triplets extra;
  const double e0 = p.tape_circle_y;
  for (const auto& d : l.rigid) {
    extra.emplace_back(d[1], d[1], o.vertical_spring);
    extra.emplace_back(d[2], d[2], o.vertical_spring * e0 * e0);
    extra.emplace_back(d[0], d[0], o.horizontal_spring);
    extra.emplace_back(d[3], d[3], o.horizontal_spring);
    if (d[4] >= 0) extra.emplace_back(d[4], d[4], o.horizontal_spring);
  }
  for (int i = l.nv; i < nqv; ++i) extra.emplace_back(i, i, 1.0);  // modal coordinates
  SpMat ke(nqv, nqv);
  ke.setFromTriplets(extra.begin(), extra.end());
  ks += ke;
  const Eigen::MatrixXd kd(ks);
  const Eigen::VectorXd q0 = kd.ldlt().solve(p.linear.gravity.head(nqv));
  for (int i = 0; i < nqv; ++i) y[static_cast<std::size_t>(i)] = q0(i);
  // Profiles need not touch at z = 0: lower each wheelset by its smallest gap there.
  double g0 = 0;
  std::array<double, 2> r_centred{};
  for (int side = 0; side < 2; ++side) {
    const ContactSet set =
        find_contacts(p.coupling.pair(side), pose_vector(WheelsetPose{}, RailPose{}), RailPose{});
    if (set.count == 0) throw ModelError("static equilibrium: the wheels do not meet the rails");
    g0 = std::max(g0, set.points[0].gap);
    r_centred[static_cast<std::size_t>(side)] = set.points[0].rolling_radius;
  }
  // Free rolling: the wheelsets spin at V / r_s with r_s from the centred contact (not the
  // nominal r0 of the geometry file, which the profiles need not meet: S1002 on 60E1 at 1:40
  // rolls 0.23 mm below it, and V / r0 braked every wheel with a creepage of 5e-4, a
  // quarter of mu N); the static solve refines r_s to zero net longitudinal creep.
  p.coupling.set_spin_radius(0.5 * (r_centred[0] + r_centred[1]));
  for (const auto& d : l.rigid) y[static_cast<std::size_t>(d[1])] += g0;
  RailUnderWheel ru;
  if (p.track) {
    // FE track: its deflection under an eighth of the vehicle weight per wheel, and the
    // vehicle lowered by the mean deflection under the wheels.
    Eigen::VectorXd f = Eigen::VectorXd::Zero(l.nq);
    Vector6d wrench = Vector6d::Zero();
    wrench(2) = p.linear.gravity.head(l.nv).sum() / kWheels;  // +m g on the z rows (z down)
    for (int w = 0; w < kWheels; ++w) {
      RailPoint rp;
      if (!p.track->rail_point(wheel_side(w) ? Rail::right : Rail::left,
                               p.coupling.wheelset_track_x(wheel_wheelset(w), 0.0), rp, l.t0))
        throw ModelError("static equilibrium: a wheel lies outside the FE track");
      TrackModel::add_load(rp, wrench, f);
    }
    const SpMat ktt = p.linear.stiffness.block(l.t0, l.t0, l.nt, l.nt);
    Eigen::SimplicialLDLT<SpMat> ldlt(ktt);
    if (ldlt.info() != Eigen::Success)
      throw ModelError("static equilibrium: the FE track stiffness is singular");
    const Eigen::VectorXd qt = ldlt.solve(f.segment(l.t0, l.nt));
    for (int i = 0; i < l.nt; ++i) y[static_cast<std::size_t>(l.t0 + i)] = qt(i);
    // Each wheel's rail load: the same eighth of the weight (Fz), scaled (rail_load_scale).
    for (int w = 0; w < kWheels; ++w)
      y[static_cast<std::size_t>(l.rail_load(w) + 1)] = p.coupling.rail_load_scale(1) * wrench(2);
    double mean = 0;
    std::array<double, kWheelsets> under{};
    for (int w = 0; w < kWheels; ++w) {
      p.coupling.rail_under_wheel(0.0, y, w, ru);
      under[static_cast<std::size_t>(wheel_wheelset(w) - 1)] += 0.5 * ru.pose.vertical;
      mean += ru.pose.vertical / kWheels;
    }
    for (int k = 0; k < kWheelsets; ++k)
      y[static_cast<std::size_t>(l.rigid[static_cast<std::size_t>(k)][1])] +=
          under[static_cast<std::size_t>(k)];
    for (int b = 0; b < 3; ++b) {
      const int iz = p.vehicle.body(b).index[BodyDofs::kZ];
      if (iz >= 0) y[static_cast<std::size_t>(iz)] += mean;
    }
  }
  // Contact points by the global search at that pose; points >= 1 start frozen there.
  std::array<ContactParams, kWheels> first{};
  for (int w = 0; w < kWheels; ++w) {
    const auto& d = l.rigid[static_cast<std::size_t>(wheel_wheelset(w) - 1)];
    if (!p.coupling.rail_under_wheel(0.0, y, w, ru))
      throw ModelError("static equilibrium: a wheel lies outside the track");
    auto at = [&](int i) { return y[static_cast<std::size_t>(i)]; };
    const PoseVector pv =
        pose_vector(WheelsetPose{at(d[0]), at(d[1]), at(d[2]), at(d[3])}, ru.pose);
    const ContactSet set = find_contacts(p.coupling.pair(w), pv, ru.pose);
    if (set.count == 0)
      throw ModelError("static equilibrium: no contact point found on wheel " + wheel_name(w));
    first[static_cast<std::size_t>(w)] = set.points[0].s;
    for (int k = 0; k < kPointsPerWheel; ++k)
      for (int i = 0; i < 4; ++i)
        y[static_cast<std::size_t>(l.s(contact_slot(w, k)) + i)] = set.points[0].s(i);
  }
  p.active.start(first);
  p.pattern.sync(p.active);
  return y;
}

// The static problem in the unknowns x = (q without the spin DOFs, s, the rail loads r on the
// FE track), equations their v-rows, the g rows and the rail-load rows of the full residual.
class StaticProblem final : public NewtonProblem {
 public:
  StaticProblem(StaticSolveParts& p, std::vector<double>& y, double force_scale,
                double length_scale)
      : p_(p), y_(y), fscale_(force_scale), lscale_(length_scale) {
    const StateLayout& l = p.layout;
    red_.assign(static_cast<std::size_t>(l.n), -1);
    for (int i = 0; i < l.nq; ++i)
      if (!l.is_spin(i)) red_[static_cast<std::size_t>(i)] = size(), unk_.push_back(i);
    for (int i = l.s0; i < l.n; ++i) red_[static_cast<std::size_t>(i)] = size(), unk_.push_back(i);
    zero_.assign(static_cast<std::size_t>(l.n), 0.0);
    res_.resize(static_cast<std::size_t>(l.n));
    work_ = y_;
  }
  int size() const override { return static_cast<int>(unk_.size()); }
  Eigen::VectorXd gather() const {
    Eigen::VectorXd x(size());
    for (int j = 0; j < size(); ++j)
      x(j) = y_[static_cast<std::size_t>(unk_[static_cast<std::size_t>(j)])];
    return x;
  }
  void scatter(const Eigen::VectorXd& x, std::vector<double>& y) const {
    for (int j = 0; j < size(); ++j)
      y[static_cast<std::size_t>(unk_[static_cast<std::size_t>(j)])] = x(j);
  }
  bool residual(const Eigen::VectorXd& x, Eigen::VectorXd& r) override {
    scatter(x, work_);
    if (!p_.residual(work_, res_)) return false;
    const int nq = p_.layout.nq;
    for (int j = 0; j < size(); ++j) {
      const int u = unk_[static_cast<std::size_t>(j)];
      r(j) = res_[static_cast<std::size_t>(u < nq ? nq + u : u)];
    }
    return true;
  }
  bool jacobian(const Eigen::VectorXd& x, SpMat& jac) override {
    scatter(x, work_);
    const SparsityPattern& pattern = p_.pattern.pattern();
    values_.resize(static_cast<std::size_t>(pattern.nnz()));  // a switch changes the pattern
    if (!p_.jacobian(work_, values_)) return false;
    // Rows = equations of the unknowns (v-row of q_i, g rows), cols = unknowns.
    const int nq = p_.layout.nq, s0 = p_.layout.s0, n = p_.layout.n;
    triplets_.clear();
    const auto cp = pattern.col_ptr();
    const auto ri = pattern.row_idx();
    for (Index col = 0; col < n; ++col) {
      const int jc = red_[static_cast<std::size_t>(col)];
      if (jc < 0) continue;
      for (Index k = cp[col]; k < cp[col + 1]; ++k) {
        const Index row = ri[k];
        int ir = -1;
        if (row >= nq && row < 2 * nq) ir = red_[static_cast<std::size_t>(row - nq)];
        if (row >= s0) ir = red_[static_cast<std::size_t>(row)];
        if (ir >= 0) triplets_.emplace_back(ir, jc, values_[static_cast<std::size_t>(k)]);
      }
    }
    jac.resize(size(), size());
    jac.setFromTriplets(triplets_.begin(), triplets_.end());
    jac.makeCompressed();
    return true;
  }
  std::uint64_t structure_revision() const override { return p_.pattern.revision(); }
  double norm(const Eigen::VectorXd& r) const override {
    const int ns = p_.layout.n - p_.layout.s0;  // contact parameters and rail loads [m]
    return std::sqrt(r.head(size() - ns).squaredNorm() / (fscale_ * fscale_) +
                     r.tail(ns).squaredNorm() / (lscale_ * lscale_));
  }
  bool update_discrete_state(Eigen::VectorXd& x) override {
    scatter(x, y_);
    if (!p_.active.classify(0.0, y_, {})) return false;
    p_.pattern.sync(p_.active);
    x = gather();
    return true;
  }

 private:
  StaticSolveParts& p_;
  std::vector<double>& y_;
  double fscale_, lscale_;
  std::vector<int> red_, unk_;
  std::vector<double> zero_, res_, work_, values_;
  Triplets triplets_;
};

// Net longitudinal creep force and normal force of all active points at y.
double total_creep_fx(StaticSolveParts& p, const std::vector<double>& y, double& normal) {
  ContactEvaluation e(static_cast<int>(p.layout.force_rows[0].size()));
  double fx = 0.0;
  normal = 0.0;
  for (int c = 0; c < kContactSlots; ++c) {
    if (!p.active.active(c)) continue;
    if (!p.coupling.evaluate(0.0, y, c, e))
      throw ModelError("static equilibrium: contact evaluation failed (free rolling)");
    fx += e.state.creep_fx, normal += e.state.normal_force;
  }
  return fx;
}
}  // namespace

StaticEquilibrium solve_static_equilibrium(StaticSolveParts& p, const StaticSolveOptions& o) {
  StaticEquilibrium out;
  out.y = start_guess(p, o);
  const double fscale = p.vehicle.body_mass(0) * p.vehicle.params().gravity;
  StaticProblem problem(p, out.y, fscale, o.length_scale);
  {
    Eigen::VectorXd r(problem.size());
    if (!problem.residual(problem.gather(), r))
      throw ModelError("static equilibrium: contact evaluation failed at the start");
  }
  int total_iterations = 0;
  double norm = 0.0;
  // Free rolling: the spin V / spin_radius must leave no net longitudinal creep force at the
  // static state. Two tread points per wheel (S1002 on 60E1) roll on different radii, so the
  // radius is the creep-weighted mean: secant steps on F_x(spin_radius) around the Newton solve.
  for (int pass = 0; pass < o.free_rolling_passes; ++pass) {
    Eigen::VectorXd x = problem.gather();
    const DampedNewtonResult nr = damped_newton(problem, x, o.newton);
    problem.scatter(x, out.y);
    total_iterations += nr.iterations;
    norm = nr.residual_norm;
    double normal = 0.0;
    const double fx = total_creep_fx(p, out.y, normal);
    if (std::abs(fx) < o.free_rolling_tolerance * normal || norm > o.tolerance) break;
    const double r_saved = p.coupling.spin_radius(), dr = o.spin_radius_step * r_saved;
    p.coupling.set_spin_radius(r_saved + dr);
    double n1 = 0.0;
    const double fx1 = total_creep_fx(p, out.y, n1);
    p.coupling.set_spin_radius(r_saved);
    if (fx1 == fx) break;
    p.coupling.set_spin_radius(r_saved - fx * dr / (fx1 - fx));
  }
  out.iterations = total_iterations;
  out.residual_norm = norm;
  if (!(norm < o.tolerance))
    throw ModelError("static equilibrium: Newton did not converge (scaled residual " +
                     std::to_string(norm) + " after " + std::to_string(total_iterations) +
                     " iterations)");
  return out;
}

}  // namespace railflex::model
