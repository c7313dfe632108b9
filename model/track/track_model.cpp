#include "model/track/track_model.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "model/track/timoshenko_element.hpp"

namespace railflex::model {

namespace {

// The bubble's inertia coefficients of one plane (C = 2: [F, M]) or of torsion (C = 1):
// P''(a) at n + 1 knots (linear between them) and P' at both nodes, P the bubble's mass coupling
// (bending_bubble_mass, VlasovElement::bubble_mass).
template <int C>
struct BubbleInertia {
  using Mat = Eigen::Matrix<double, 4, C>;
  std::vector<Mat> d2;
  Mat d1_start = Mat::Zero(), d1_end = Mat::Zero();
  double le = 0.0;

  template <class P>
  void build(P&& p_of_a, double length, int n) {
    le = length;
    d2.resize(static_cast<std::size_t>(n) + 1);
    // Differences of the exact P: steps 1e-3 L (truncation ~1e-6, round-off ~1e-10 relative).
    const double fd = 1e-3 * le, h = le / n, tip = 1e-5 * le;
    for (int i = 0; i <= n; ++i) {
      const double a = std::clamp(i * h, 2 * fd, le - 2 * fd);  // the stencil clear of the node
      d2[static_cast<std::size_t>(i)] =
          (p_of_a(a + fd) - 2.0 * p_of_a(a) + p_of_a(a - fd)) / (fd * fd);
    }
    d1_start = p_of_a(tip) / tip;  // P(0) = P(L) = 0: the bubble vanishes at the nodes
    d1_end = -p_of_a(le - tip) / tip;
  }
  Mat second(double a) const {
    const int n = static_cast<int>(d2.size()) - 1;
    const double u = std::clamp(a / le * n, 0.0, double(n));
    const int i = std::min(static_cast<int>(u), n - 1);
    const double t = u - i;
    return (1.0 - t) * d2[static_cast<std::size_t>(i)] + t * d2[static_cast<std::size_t>(i) + 1];
  }
};

}  // namespace

struct TrackModel::Matrices {
  SparseMatrixD m, c, k;
  double phi_vertical = 0.0, phi_lateral = 0.0;  // element shear parameters
  BeamPlane vertical, lateral;                   // as the elements were built
  VlasovElement torsion;                         // every rail element's torsion
  BubbleInertia<2> inertia_vertical, inertia_lateral;
  BubbleInertia<1> inertia_torsion;
  Vector6d compliance_scale = Vector6d::Ones();
};

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// One term of a spring's elongation: delta = sum coeff * q[dof].
struct Term {
  int dof;
  double coeff;
};

// A spring-damper with elongation delta = g . q adds k g g^T to K and c g g^T
// to C (energy k delta^2 / 2, Rayleigh dissipation c delta'^2 / 2).
void add_spring(Triplets& k, Triplets& c, std::initializer_list<Term> g, const TrackSpring& sd) {
  for (const Term& a : g)
    for (const Term& b : g) {
      if (sd.k != 0.0) k.emplace_back(a.dof, b.dof, sd.k * a.coeff * b.coeff);
      if (sd.c != 0.0) c.emplace_back(a.dof, b.dof, sd.c * a.coeff * b.coeff);
    }
}

template <int N, typename Mat>
void add_block(Triplets& t, const std::array<int, N>& dofs, const Mat& a) {
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) t.emplace_back(dofs[i], dofs[j], a(i, j));
}

BeamPlane vertical_plane(const RailSection& r) {
  const double g = r.youngs_modulus / (2.0 * (1.0 + r.poisson_ratio));
  const double rho = r.mass_per_length / r.area;
  return {r.youngs_modulus * r.i_vertical, r.shear_coefficient_vertical * g * r.area,
          r.mass_per_length, rho * r.i_vertical};
}

BeamPlane lateral_plane(const RailSection& r) {
  const double g = r.youngs_modulus / (2.0 * (1.0 + r.poisson_ratio));
  const double rho = r.mass_per_length / r.area;
  return {r.youngs_modulus * r.i_lateral, r.shear_coefficient_lateral * g * r.area,
          r.mass_per_length, rho * r.i_lateral};
}

}  // namespace

TrackModel::TrackModel(const TrackParams& params)
    : params_(params), m_(std::make_unique<Matrices>()) {
  validate(params_);
  const TrackParams& p = params_;
  const int ne = p.elements_per_bay;
  const double le = p.sleeper_spacing / ne;
  layout_ = TrackLayout(p.sleeper_count, ne, le);
  const TrackLayout& lay = layout_;
  const int n = lay.size();

  BeamPlane pv = vertical_plane(p.rail), pl = lateral_plane(p.rail);
  if (p.rail_beam == TrackParams::Beam::kEulerBernoulli) {
    // Shear-rigid (Phi = 12 EI / (kGA L^2) = 0: the IIE element is the Hermite cubic) and
    // without rotary inertia.
    pv.kga = pl.kga = std::numeric_limits<double>::infinity();
    pv.rho_i = pl.rho_i = 0.0;
  }
  m_->phi_vertical = shear_parameter(pv, le);
  m_->phi_lateral = shear_parameter(pl, le);
  m_->vertical = pv, m_->lateral = pl;
  const Eigen::Matrix4d kv = timoshenko_stiffness(pv, le), mv = timoshenko_mass(pv, le);
  const Eigen::Matrix4d kl = timoshenko_stiffness(pl, le), ml = timoshenko_mass(pl, le);
  const double gmod = p.rail.youngs_modulus / (2.0 * (1.0 + p.rail.poisson_ratio));
  const double rho = p.rail.mass_per_length / p.rail.area;
  m_->torsion = VlasovElement(
      {gmod * p.rail.torsion_constant, p.rail.youngs_modulus * p.rail.warping_constant,
       rho * p.rail.polar_moment, rho * p.rail.warping_constant},
      le);
  constexpr int knots = 256;
  m_->inertia_vertical.build([&](double a) { return bending_bubble_mass(pv, le, a); }, le, knots);
  m_->inertia_lateral.build([&](double a) { return bending_bubble_mass(pl, le, a); }, le, knots);
  m_->inertia_torsion.build([&](double a) { return m_->torsion.bubble_mass(a); }, le, knots);
  const Eigen::Matrix4d& kt = m_->torsion.stiffness();
  const Eigen::Matrix4d& mt = m_->torsion.mass();

  Triplets tm, tc, tk;
  const std::size_t per_node = 2 * 60 + 40;
  tm.reserve(per_node * lay.rail_node_count());
  tk.reserve(2 * per_node * lay.rail_node_count());
  tc.reserve(per_node * lay.rail_node_count());

  // Rails: Timoshenko bending in both planes, torsion with warping; optional material damping
  // beta K_e (Rayleigh, stiffness-proportional: zeta = beta omega / 2).
  const double beta = p.rail_loss_factor / (2.0 * M_PI * p.rail_loss_frequency);
  for (Rail r : {Rail::left, Rail::right}) {
    for (int e = 0; e < lay.rail_element_count(); ++e) {
      auto d = [&](int node, RailDof dof) { return lay.rail_dof(r, e + node, dof); };
      const std::array<int, 4> vert{d(0, RailDof::z), d(0, RailDof::dz_dx), d(1, RailDof::z),
                                    d(1, RailDof::dz_dx)};
      const std::array<int, 4> lat{d(0, RailDof::y), d(0, RailDof::dy_dx), d(1, RailDof::y),
                                   d(1, RailDof::dy_dx)};
      const std::array<int, 4> tor{d(0, RailDof::roll), d(0, RailDof::droll_dx),
                                   d(1, RailDof::roll), d(1, RailDof::droll_dx)};
      add_block<4>(tk, vert, kv);
      add_block<4>(tm, vert, mv);
      add_block<4>(tk, lat, kl);
      add_block<4>(tm, lat, ml);
      add_block<4>(tk, tor, kt);
      add_block<4>(tm, tor, mt);
      if (beta > 0.0) {
        add_block<4>(tc, vert, (beta * kv).eval());
        add_block<4>(tc, lat, (beta * kl).eval());
        add_block<4>(tc, tor, (beta * kt).eval());
      }
    }
  }

  // Supports at every sleeper. The seat of rail r on the sleeper is the point
  // (y_r, 0) of the sleeper section: its vertical motion is z_s + y_r roll_s
  // (small rotation about x: dz = y phi). The lateral pad force acts at the rail
  // foot, centroid_height below the rail axis: dy_foot = v - h roll_r.
  const double h = p.rail.centroid_height;
  for (int j = 0; j < lay.sleeper_count(); ++j) {
    const int node = lay.sleeper_node(j);
    const int ys = lay.sleeper_dof(j, SleeperDof::y), zs = lay.sleeper_dof(j, SleeperDof::z);
    const int rs = lay.sleeper_dof(j, SleeperDof::roll);
    tm.emplace_back(ys, ys, p.sleeper_mass);
    tm.emplace_back(zs, zs, p.sleeper_mass);
    tm.emplace_back(rs, rs, p.sleeper_roll_inertia);
    add_spring(tk, tc, {{ys, 1.0}}, p.ballast_lateral);
    for (Rail r : {Rail::left, Rail::right}) {
      const double yr = rail_y(r);
      const int zb = lay.ballast_dof(j, r);
      const int wr = lay.rail_dof(r, node, RailDof::z), vr = lay.rail_dof(r, node, RailDof::y);
      const int fr = lay.rail_dof(r, node, RailDof::roll);
      add_spring(tk, tc, {{wr, 1.0}, {zs, -1.0}, {rs, -yr}}, p.pad_vertical);
      add_spring(tk, tc, {{vr, 1.0}, {fr, -h}, {ys, -1.0}}, p.pad_lateral);
      add_spring(tk, tc, {{fr, 1.0}, {rs, -1.0}}, p.pad_roll);
      tm.emplace_back(zb, zb, p.ballast_mass);
      add_spring(tk, tc, {{zs, 1.0}, {rs, yr}, {zb, -1.0}}, p.ballast_vertical);
      add_spring(tk, tc, {{zb, 1.0}}, p.subgrade);
      if (j + 1 < lay.sleeper_count())
        add_spring(tk, tc, {{zb, 1.0}, {lay.ballast_dof(j + 1, r), -1.0}}, p.ballast_shear);
    }
    add_spring(tk, tc,
               {{lay.ballast_dof(j, Rail::left), 1.0}, {lay.ballast_dof(j, Rail::right), -1.0}},
               p.ballast_shear_transverse);
  }

  // Graded damping zones (non-reflecting ends): c(d) = c_max (1 - d/L)^2 per
  // metre of rail, lumped at the nodes with their tributary length; the roll DOF
  // gets c r_p^2 with r_p^2 = I_p / A so torsional waves are absorbed alike.
  if (p.ends.length > 0.0 && p.ends.max_damping > 0.0) {
    const double rp2 = p.rail.polar_moment / p.rail.area;
    for (int i = 0; i < lay.rail_node_count(); ++i) {
      const double x = lay.node_x(i);
      const double d = std::min(x, lay.rail_length() - x);
      if (d >= p.ends.length) continue;
      const double s = 1.0 - d / p.ends.length;
      const double trib = (i == 0 || i == lay.rail_node_count() - 1) ? 0.5 * le : le;
      const double c = p.ends.max_damping * s * s * trib;
      for (Rail r : {Rail::left, Rail::right}) {
        tc.emplace_back(lay.rail_dof(r, i, RailDof::y), lay.rail_dof(r, i, RailDof::y), c);
        tc.emplace_back(lay.rail_dof(r, i, RailDof::z), lay.rail_dof(r, i, RailDof::z), c);
        tc.emplace_back(lay.rail_dof(r, i, RailDof::roll), lay.rail_dof(r, i, RailDof::roll),
                        c * rp2);
      }
    }
  }

  m_->m.resize(n, n);
  m_->c.resize(n, n);
  m_->k.resize(n, n);
  m_->m.setFromTriplets(tm.begin(), tm.end());
  m_->c.setFromTriplets(tc.begin(), tc.end());
  m_->k.setFromTriplets(tk.begin(), tk.end());
  m_->m.makeCompressed();
  m_->c.makeCompressed();
  m_->k.makeCompressed();

  RailPoint mid;
  rail_point(Rail::left, 0.5 * le, mid);
  LoadCompliance lc;
  load_compliance(mid, lc);
  for (int i = 1; i < 6; ++i) m_->compliance_scale(i) = lc.c(i, i);
}

TrackModel::~TrackModel() = default;
TrackModel::TrackModel(TrackModel&&) noexcept = default;
TrackModel& TrackModel::operator=(TrackModel&&) noexcept = default;

const SparseMatrixD& TrackModel::mass() const { return m_->m; }
const SparseMatrixD& TrackModel::damping() const { return m_->c; }
const SparseMatrixD& TrackModel::stiffness() const { return m_->k; }

double TrackModel::rigid_mass_z() const {
  const TrackParams& p = params_;
  return 2.0 * p.rail.mass_per_length * layout_.rail_length() +
         p.sleeper_count * (p.sleeper_mass + 2.0 * p.ballast_mass);
}

double TrackModel::rigid_mass_y() const {
  const TrackParams& p = params_;
  return 2.0 * p.rail.mass_per_length * layout_.rail_length() + p.sleeper_count * p.sleeper_mass;
}

std::vector<int> TrackModel::end_zone_dofs() const {
  std::vector<int> out;
  const double zone = params_.ends.length, length = layout_.rail_length();
  if (!(zone > 0.0)) return out;
  for (int node = 0; node < layout_.rail_node_count(); ++node) {
    const double x = layout_.node_x(node);
    if (std::min(x, length - x) >= zone) continue;
    for (int d = layout_.station_begin(node); d < layout_.station_end(node); ++d) out.push_back(d);
  }
  return out;
}

namespace {
// 3-point Gauss-Legendre on [-1, 1].
constexpr double kGaussX[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr double kGaussW[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

// The average of a point quantity f(a) (a: the place in its element, 0..le) over
// [x - eps, x + eps] with the parabolic weight 3/(4 eps) (1 - s^2/eps^2) of a Hertz line load:
// 3-point Gauss on each side of a node inside the window (exact for f of degree 3 there), the
// part beyond a node in the next element. Calls add(a, weight, element) per Gauss point.
template <class Add>
void hertz_average(double x, double eps, double le, Add&& add) {
  const int near = static_cast<int>(std::lround(x / le));
  const bool straddle = std::abs(x - near * le) < eps;
  const double cuts[3] = {x - eps, straddle ? near * le : x + eps, x + eps};
  for (int piece = 0; piece < (straddle ? 2 : 1); ++piece) {
    const double a = cuts[piece], b = cuts[piece + 1], half = 0.5 * (b - a), mid = 0.5 * (a + b);
    const int element = static_cast<int>(std::floor(mid / le));
    const double e0 = element * le;
    for (int g = 0; g < 3; ++g) {
      const double xg = mid + half * kGaussX[g], sg = (xg - x) / eps;
      add(std::clamp(xg - e0, 0.0, le), kGaussW[g] * half * 0.75 / eps * (1.0 - sg * sg), element);
    }
  }
}
}  // namespace

void TrackModel::point_h(double xi, int slot, double weight, RailPoint& p,
                         int parts) const noexcept {
  const double le = layout_.element_length();
  Eigen::Vector4d nwv, ntv, nwl, ntl, dwv, dtv, dwl, dtl;
  timoshenko_shape(m_->phi_vertical, le, xi, nwv, ntv);
  timoshenko_shape(m_->phi_lateral, le, xi, nwl, ntl);
  timoshenko_shape_dx(m_->phi_vertical, le, xi, dwv, dtv);
  timoshenko_shape_dx(m_->phi_lateral, le, xi, dwl, dtl);
  constexpr int y = static_cast<int>(RailDof::y), z = static_cast<int>(RailDof::z);
  constexpr int roll = static_cast<int>(RailDof::roll);
  constexpr int tz = static_cast<int>(RailDof::dz_dx), ty = static_cast<int>(RailDof::dy_dx);
  constexpr int b = kRailNodeDofs;
  const int o = slot * kRailNodeDofs;  // the element's first node in p
  const std::array<int, 4> lat{o + y, o + ty, o + b + y, o + b + ty},
      vert{o + z, o + tz, o + b + z, o + b + tz};
  for (int k = 0; k < 4 && (parts & kBendingRows); ++k) {
    p.h(1, lat[k]) += weight * nwl(k);   // v
    p.h(2, vert[k]) += weight * nwv(k);  // w
    p.h(4, vert[k]) -= weight * ntv(k);  // pitch = -dw/dx (rotation about y, z down)
    p.h(5, lat[k]) += weight * ntl(k);   // yaw = dv/dx
    p.dh_dx(1, lat[k]) += weight * dwl(k);
    p.dh_dx(2, vert[k]) += weight * dwv(k);
    p.dh_dx(4, vert[k]) -= weight * dtv(k);
    p.dh_dx(5, lat[k]) += weight * dtl(k);
  }
  if (!(parts & kTorsionRow)) return;
  constexpr int twist = static_cast<int>(RailDof::droll_dx);
  Eigen::Vector4d nr, dnr;
  m_->torsion.shape(xi, nr, dnr);
  const std::array<int, 4> tor{o + roll, o + twist, o + b + roll, o + b + twist};
  for (int k = 0; k < 4; ++k) {
    p.h(3, tor[k]) += weight * nr(k);
    p.dh_dx(3, tor[k]) += weight * dnr(k);
  }
}

bool TrackModel::rail_point(Rail rail, double x, RailPoint& p, int dof_offset,
                            double patch) const noexcept {
  const double len = layout_.rail_length();
  const double le = layout_.element_length();
  if (!(x >= 0.0 && x <= len)) return false;
  const int last_element = layout_.rail_element_count() - 1;
  auto element_of = [&](double xx) {
    return std::clamp(static_cast<int>(xx / le), 0, last_element);
  };
  const int e = element_of(x);
  p.rail = rail;
  p.element = e;
  p.xi = std::clamp((x - e * le) / le, 0.0, 1.0);
  p.patch = std::clamp(patch, 0.0, 0.45 * le);
  p.torque_patch = p.patch > 0.0 ? std::max(p.patch, m_->torsion.patch()) : 0.0;
  // The nodes: those of the element under x and the next (or, at the rail's end, the one
  // before); a patch over a node spans the elements either side of it.
  const double eps = p.torque_patch;
  int first = e;
  int straddle = -1;  // the node inside the patch, if any
  if (eps > 0.0) {
    const int near = static_cast<int>(std::lround(x / le));
    if (std::abs(x - near * le) < eps && near > 0 && near < layout_.rail_node_count() - 1)
      straddle = near, first = near - 1;
  }
  first = std::min(first, layout_.rail_node_count() - 3);
  p.first_node = first;
  p.dof_count = (straddle >= 0 ? 3 : 2) * kRailNodeDofs;
  for (int node = 0; node < 3; ++node)
    for (int d = 0; d < kRailNodeDofs; ++d)
      p.dofs[static_cast<std::size_t>(kRailNodeDofs * node + d)] =
          dof_offset + layout_.rail_dof(rail, first + node, static_cast<RailDof>(d));
  if (first != e) {  // the two used nodes must be the first ones in p.dofs
    if (straddle < 0) p.dof_count = 3 * kRailNodeDofs;
  }
  p.h.setZero();
  p.dh_dx.setZero();
  if (eps == 0.0) {
    point_h(p.xi, e - first, 1.0, p);
    return true;
  }
  // The load spread over [x - eps, x + eps] as the Hertz line load of a patch of half-length
  // eps, w(s) = 3 / (4 eps) (1 - s^2 / eps^2): h = int w(s) h_point(x + s) ds, by 3-point
  // Gauss on each side of a node inside the patch (exact for the degree-5 integrand of the
  // bending rows; for the torsion row's exponential basis the rule's error is about
  // (lambda eps)^6 / 15750, 3e-10 at 20 mm). The bending rows take the load patch, the torsion
  // row the torque patch.
  auto average = [&](double half_length, int parts) {
    hertz_average(x, half_length, le, [&](double a, double w, int element) {
      const int ep = std::clamp(element, 0, last_element);  // a part beyond a rail end
      point_h(std::clamp((a + (element - ep) * le) / le, 0.0, 1.0), ep - first, w, p, parts);
    });
  };
  if (p.torque_patch == p.patch) {
    average(p.patch, kAllRows);
  } else {
    average(p.patch, kBendingRows);
    average(p.torque_patch, kTorsionRow);
  }
  return true;
}

void TrackModel::load_compliance(const RailPoint& p, LoadCompliance& out) const noexcept {
  const double le = layout_.element_length();
  out.c.setZero();
  out.rate.setZero();
  // Bending planes: element DOFs (w, theta) -> pose rows. Vertical: (w, pitch = -theta_z),
  // lateral: (v, yaw = theta_y); the wrench enters the element DOFs by the same map
  // transposed (add_load), so the pose compliance is P g P^T.
  out.inertia.setZero();
  constexpr int y = static_cast<int>(RailDof::y), z = static_cast<int>(RailDof::z);
  constexpr int roll = static_cast<int>(RailDof::roll), twist = static_cast<int>(RailDof::droll_dx);
  constexpr int tz = static_cast<int>(RailDof::dz_dx), ty = static_cast<int>(RailDof::dy_dx);
  constexpr int nb = kRailNodeDofs;
  // The bubble's inertia coefficients of element e (its P'' or a node's P') into the columns
  // of p: vertical [F_z, -M_y] (pitch = -theta), lateral [F_y, M_z], torsion M_x.
  auto add_inertia = [&](int element, double weight, const Eigen::Matrix<double, 4, 2>& v,
                         const Eigen::Matrix<double, 4, 2>& l, const Eigen::Vector4d& t) {
    const int last = layout_.rail_element_count() - 1;
    const int o = (std::clamp(element, 0, last) - p.first_node) * nb;
    if (o < 0 || o + 2 * nb > kRailPointDofs) return;
    const std::array<int, 4> vert{o + z, o + tz, o + nb + z, o + nb + tz},
        lat{o + y, o + ty, o + nb + y, o + nb + ty},
        tor{o + roll, o + twist, o + nb + roll, o + nb + twist};
    for (int k = 0; k < 4; ++k) {
      out.inertia(vert[k], 2) += weight * v(k, 0);
      out.inertia(vert[k], 4) -= weight * v(k, 1);
      out.inertia(lat[k], 1) += weight * l(k, 0);
      out.inertia(lat[k], 5) += weight * l(k, 1);
      out.inertia(tor[k], 3) += weight * t(k);
    }
  };
  // parts: kBendingRows, kTorsionRow, and kTabledTorsion when the torsion compliance comes from
  // the torque patch's table (added once below, not per point).
  constexpr int kTabledTorsion = 4;
  auto add_at = [&](double a, double weight, int element, int parts) {
    if (parts & kBendingRows) {
      add_inertia(element, weight, m_->inertia_vertical.second(a), m_->inertia_lateral.second(a),
                  Eigen::Vector4d::Zero());
      auto plane = [&](const BeamPlane& bp, int rw, int rt, double sign) {
        const ElementBubble b = bending_bubble(bp, le, a);
        const int r[2] = {rw, rt};
        const double s[2] = {1.0, sign};
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) {
            out.c(r[i], r[j]) += weight * s[i] * s[j] * b.g(i, j);
            out.rate(r[i], r[j]) += weight * s[i] * s[j] * b.rate(i, j);
          }
      };
      plane(m_->vertical, 2, 4, -1.0);
      plane(m_->lateral, 1, 5, 1.0);
    }
    if (parts & kTorsionRow) {
      const Eigen::Matrix<double, 4, 2> none = Eigen::Matrix<double, 4, 2>::Zero();
      add_inertia(element, weight, none, none, m_->inertia_torsion.second(a));
      if (!(parts &
            kTabledTorsion)) {  // the point compliance, averaged (the load patch's approximation)
        const TorsionBubble t = m_->torsion.bubble(a);
        out.c(3, 3) += weight * t.g;
        out.rate(3, 3) += weight * t.rate;
      }
    }
  };
  // Over a node the averaged P'' also takes the jump of P' there (nonzero where the bubble
  // rises linearly from a node, the Timoshenko shear part): weight(node - x) [P'_+ - P'_-].
  auto add_node_jump = [&](double x, double eps, int parts) {
    const int near = static_cast<int>(std::lround(x / le));
    const double s = near * le - x;
    if (!(std::abs(s) < eps && near > 0 && near < layout_.rail_node_count() - 1)) return;
    const double w = 0.75 / eps * (1.0 - s * s / (eps * eps));
    const Eigen::Matrix<double, 4, 2> none = Eigen::Matrix<double, 4, 2>::Zero();
    const Eigen::Vector4d no_torsion = Eigen::Vector4d::Zero();
    const bool bend = parts & kBendingRows, tors = parts & kTorsionRow;
    add_inertia(near, w, bend ? m_->inertia_vertical.d1_start : none,
                bend ? m_->inertia_lateral.d1_start : none,
                tors ? m_->inertia_torsion.d1_start : no_torsion);
    add_inertia(near - 1, -w, bend ? m_->inertia_vertical.d1_end : none,
                bend ? m_->inertia_lateral.d1_end : none,
                tors ? m_->inertia_torsion.d1_end : no_torsion);
  };
  const double x = (p.element + p.xi) * le, eps = p.patch;
  if (eps == 0.0) {
    add_at(p.xi * le, 1.0, p.element, kAllRows);
    return;
  }
  // A patch load: the point quantities averaged with the patch's line load (the elements
  // alike, so a part beyond a node is the next element's), as the interpolation above. The
  // bilinear compliance of a torque spread wider than the load patch is the double average
  // (tabulated; the single average of the point compliance misses O((eps lambda)^2) of it).
  const bool wide_torque = p.torque_patch > eps && m_->torsion.patch() == p.torque_patch;
  auto add = [&](int parts) {
    return [&, parts](double a, double w, int element) { add_at(a, w, element, parts); };
  };
  if (!wide_torque) {
    hertz_average(x, eps, le, add(kAllRows));
    add_node_jump(x, eps, kAllRows);
    return;
  }
  hertz_average(x, eps, le, add(kBendingRows));
  add_node_jump(x, eps, kBendingRows);
  hertz_average(x, p.torque_patch, le, add(kTorsionRow | kTabledTorsion));
  add_node_jump(x, p.torque_patch, kTorsionRow);
  const TorsionBubble t = m_->torsion.patch_bubble(x - std::floor(x / le) * le);
  out.c(3, 3) += t.g;
  out.rate(3, 3) += t.rate;
}

void TrackModel::set_torque_patch(double eps) {
  const double le = layout_.element_length();
  m_->torsion.tabulate_patch(std::clamp(eps, 0.0, 0.45 * le));
}

double TrackModel::torque_patch() const { return m_->torsion.patch(); }

const Vector6d& TrackModel::load_compliance_scale() const { return m_->compliance_scale; }

Vector6d TrackModel::section(const RailPoint& p,
                             const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
  Eigen::Matrix<double, kRailPointDofs, 1> ql;
  for (int i = 0; i < kRailPointDofs; ++i) ql(i) = q(p.dofs[i]);
  return p.h * ql;
}

void TrackModel::add_load(const RailPoint& p, const Vector6d& wrench,
                          Eigen::Ref<Eigen::VectorXd> f) noexcept {
  const Eigen::Matrix<double, kRailPointDofs, 1> fl = p.h.transpose() * wrench;
  for (int i = 0; i < kRailPointDofs; ++i) f(p.dofs[i]) += fl(i);
}

NodeWindow TrackModel::node_window(Rail rail, double x, int half_elements) const {
  const double le = layout_.element_length();
  const int last_element = layout_.rail_element_count() - 1;
  const int e = std::clamp(static_cast<int>(std::floor(x / le)), 0, last_element);
  NodeWindow w;
  w.rail = rail;
  w.first_node = std::max(0, e - std::max(0, half_elements));
  w.last_node = std::min(layout_.rail_node_count() - 1, e + 1 + std::max(0, half_elements));
  w.x_min = layout_.node_x(w.first_node);
  w.x_max = layout_.node_x(w.last_node);
  return w;
}

void TrackModel::window_dofs(const NodeWindow& w, std::vector<int>& out, int dof_offset) const {
  out.clear();
  for (int i = w.first_node; i <= w.last_node; ++i)
    for (int d = 0; d < kRailNodeDofs; ++d)
      out.push_back(dof_offset + layout_.rail_dof(w.rail, i, static_cast<RailDof>(d)));
}

}  // namespace railflex::model
