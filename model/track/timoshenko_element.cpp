#include "model/track/timoshenko_element.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "model/contact/dual.hpp"

namespace railflex::model {

double shear_parameter(const BeamPlane& p, double length) {
  return 12.0 * p.ei / (p.kga * length * length);
}

void timoshenko_shape(double phi, double length, double xi, Eigen::Vector4d& nw,
                      Eigen::Vector4d& nt) {
  const double d = 1.0 / (1.0 + phi);
  const double x2 = xi * xi, x3 = x2 * xi;
  nw(0) = d * (2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi);
  nw(1) = d * length * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi);
  nw(2) = -d * (2.0 * x3 - 3.0 * x2 - phi * xi);
  nw(3) = d * length * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi);
  nt(0) = 6.0 * d * (x2 - xi) / length;
  nt(1) = d * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + phi);
  nt(2) = -nt(0);
  nt(3) = d * (3.0 * x2 - (2.0 - phi) * xi);
}

void timoshenko_shape_dx(double phi, double length, double xi, Eigen::Vector4d& dnw,
                         Eigen::Vector4d& dnt) {
  const double d = 1.0 / (1.0 + phi), il = 1.0 / length;
  dnw(0) = d * il * (6.0 * xi * xi - 6.0 * xi - phi);
  dnw(1) = d * (3.0 * xi * xi - (4.0 + phi) * xi + 1.0 + 0.5 * phi);
  dnw(2) = -dnw(0);
  dnw(3) = d * (3.0 * xi * xi - (2.0 - phi) * xi - 0.5 * phi);
  dnt(0) = 6.0 * d * (2.0 * xi - 1.0) * il * il;
  dnt(1) = d * il * (6.0 * xi - (4.0 + phi));
  dnt(2) = -dnt(0);
  dnt(3) = d * il * (6.0 * xi - (2.0 - phi));
}

Eigen::Matrix4d timoshenko_stiffness(const BeamPlane& p, double length) {
  const double l = length, phi = shear_parameter(p, l);
  const double f = p.ei / ((1.0 + phi) * l * l * l);
  Eigen::Matrix4d k;
  k << 12.0, 6.0 * l, -12.0, 6.0 * l,                               //
      6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l,  //
      -12.0, -6.0 * l, 12.0, -6.0 * l,                              //
      6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l;
  return f * k;
}

namespace {

// Gauss-Legendre abscissae and weights on [0, 1].
template <int N>
struct GaussRule {
  std::array<double, N> x, w;
};
const GaussRule<4>& gauss4() {
  static const GaussRule<4> r = [] {
    const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double wa = (18.0 + std::sqrt(30.0)) / 36.0, wb = (18.0 - std::sqrt(30.0)) / 36.0;
    GaussRule<4> g;
    g.x = {0.5 * (1 - b), 0.5 * (1 - a), 0.5 * (1 + a), 0.5 * (1 + b)};
    g.w = {0.5 * wb, 0.5 * wa, 0.5 * wa, 0.5 * wb};
    return g;
  }();
  return r;
}
const GaussRule<8>& gauss8() {
  static const GaussRule<8> r = [] {
    // Nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30).
    const double xs[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                          0.9602898564975363};
    const double ws[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                          0.1012285362903763};
    GaussRule<8> g{};
    for (std::size_t i = 0; i < 4; ++i) {
      g.x[3 - i] = 0.5 * (1.0 - xs[i]), g.w[3 - i] = 0.5 * ws[i];
      g.x[4 + i] = 0.5 * (1.0 + xs[i]), g.w[4 + i] = 0.5 * ws[i];
    }
    return g;
  }();
  return r;
}

}  // namespace

Eigen::Matrix4d timoshenko_mass(const BeamPlane& p, double length) {
  const GaussRule<4>& gauss = gauss4();
  const double phi = shear_parameter(p, length);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  Eigen::Vector4d nw, nt;
  for (int g = 0; g < 4; ++g) {
    timoshenko_shape(phi, length, gauss.x[g], nw, nt);
    const double wg = gauss.w[g] * length;
    m.noalias() += wg * (p.rho_a * nw * nw.transpose() + p.rho_i * nt * nt.transpose());
  }
  return m;
}

namespace {

using D1 = Dual<1>;

// The node block of the IIE stiffness (Przemieniecki eq. 5.116) of an element of length len:
// node a: [12, 6L; 6L, (4+Phi)L^2] f, node b: [12, -6L; -6L, (4+Phi)L^2] f,
// f = EI / ((1+Phi) L^3), Phi = 12 EI / (kGA L^2) (0 for a shear-rigid beam).
void node_block(const BeamPlane& p, const D1& len, double sign, D1 k[2][2]) {
  const D1 phi = std::isfinite(p.kga) ? 12.0 * p.ei / (p.kga * len * len) : D1(0.0);
  const D1 f = p.ei / ((1.0 + phi) * len * len * len);
  k[0][0] = 12.0 * f;
  k[0][1] = k[1][0] = sign * 6.0 * len * f;
  k[1][1] = (4.0 + phi) * len * len * f;
}

// 2x2 matrix of the node-b (at_end) or node-a columns of the shape functions' x-derivatives
// [dw/dx; dtheta/dx] of an element of length len.
Eigen::Matrix2d slope_columns(const BeamPlane& p, double len, bool at_end) {
  Eigen::Vector4d dnw, dnt;
  timoshenko_shape_dx(shear_parameter(p, len), len, at_end ? 1.0 : 0.0, dnw, dnt);
  const int c = at_end ? 2 : 0;
  Eigen::Matrix2d s;
  s << dnw(c), dnw(c + 1), dnt(c), dnt(c + 1);
  return s;
}

}  // namespace

ElementBubble bending_bubble(const BeamPlane& p, double length, double a) {
  a = std::clamp(a, 1e-6 * length, (1.0 - 1e-6) * length);
  const D1 x = D1::variable(a, 0);
  D1 k1[2][2], k2[2][2];
  node_block(p, x, -1.0, k1);          // sub-element [0, a], its node b
  node_block(p, length - x, 1.0, k2);  // sub-element [a, L], its node a
  const D1 k00 = k1[0][0] + k2[0][0], k01 = k1[0][1] + k2[0][1], k11 = k1[1][1] + k2[1][1];
  const D1 det = k00 * k11 - k01 * k01;
  const D1 g00 = k11 / det, g01 = -k01 / det, g11 = k00 / det;
  ElementBubble out;
  out.g << g00.v, g01.v, g01.v, g11.v;
  out.dg_da << g00.d[0], g01.d[0], g01.d[0], g11.d[0];
  const Eigen::Matrix2d slope =
      0.5 * (slope_columns(p, a, true) + slope_columns(p, length - a, false)) * out.g;
  out.rate = out.dg_da - slope;
  return out;
}

namespace {

// int_0^1 exp(-c xi) dxi and int_0^1 xi exp(-c xi) dxi (c >= 0.05 here: no cancellation worth
// a series).
double exp_mean(double c) { return -std::expm1(-c) / c; }
double exp_first_moment(double c) { return (1.0 - (1.0 + c) * std::exp(-c)) / (c * c); }

// The element's basis, shape coefficients, stiffness and mass.
struct VlasovBasis {
  bool hermite = false;
  Eigen::Matrix4d coeff, k, m;
};

VlasovBasis vlasov_basis(const TorsionSection& s, double l) {
  VlasovBasis out;
  const double mu = std::sqrt(s.gj / s.eiw) * l;
  const bool hermite = out.hermite = !(mu >= 0.05);
  // Nodal values of the basis: rows phi(0), phi'(0), phi(L), phi'(L).
  Eigen::Vector4d b0, d0, b1, d1;
  Eigen::Matrix4d g0, g1, g2;  // Gram matrices of the basis and its first two xi-derivatives
  if (hermite) {
    b0 << 1, 0, 0, 0;
    d0 << 0, 1, 0, 0;
    b1 << 1, 1, 1, 1;
    d1 << 0, 1, 2, 3;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        g0(i, j) = 1.0 / (i + j + 1);
        g1(i, j) = (i >= 1 && j >= 1) ? double(i * j) / (i + j - 1) : 0.0;
        g2(i, j) = (i >= 2 && j >= 2) ? double(i * (i - 1) * j * (j - 1)) / (i + j - 3) : 0.0;
      }
  } else {
    const double em = std::exp(-mu), e1 = exp_mean(mu), e2 = exp_mean(2 * mu);
    const double f1 = exp_first_moment(mu), mu2 = mu * mu;
    b0 << 1, 0, 1, em;
    d0 << 0, 1, -mu, mu * em;
    b1 << 1, 1, em, 1;
    d1 << 0, 1, -mu * em, mu;
    g0 << 1, 0.5, e1, e1,             //
        0.5, 1.0 / 3.0, f1, e1 - f1,  //
        e1, f1, e2, em,               //
        e1, e1 - f1, em, e2;
    g1 << 0, 0, 0, 0,                      //
        0, 1, -mu * e1, mu * e1,           //
        0, -mu * e1, mu2 * e2, -mu2 * em,  //
        0, mu * e1, -mu2 * em, mu2 * e2;
    g2.setZero();
    g2(2, 2) = g2(3, 3) = mu2 * mu2 * e2;
    g2(2, 3) = g2(3, 2) = mu2 * mu2 * em;
  }
  Eigen::Matrix4d a;
  a.row(0) = b0.transpose();
  a.row(1) = d0.transpose() / l;
  a.row(2) = b1.transpose();
  a.row(3) = d1.transpose() / l;
  const Eigen::Matrix4d c = out.coeff = a.inverse();
  const Eigen::Matrix4d k =
      s.gj / l * c.transpose() * g1 * c + s.eiw / (l * l * l) * c.transpose() * g2 * c;
  const Eigen::Matrix4d m =
      s.rho_ip * l * c.transpose() * g0 * c + s.rho_iw / l * c.transpose() * g1 * c;
  out.k = 0.5 * (k + k.transpose());
  out.m = 0.5 * (m + m.transpose());
  return out;
}

// Shape functions of a basis for an element of length l at xi (see VlasovElement::shape).
void basis_shape(bool hermite, const Eigen::Matrix4d& coeff, double mu, double l, double xi,
                 Eigen::Vector4d& n, Eigen::Vector4d& dn_dx) {
  Eigen::Vector4d v, dv;
  if (hermite) {
    v << 1, xi, xi * xi, xi * xi * xi;
    dv << 0, 1, 2 * xi, 3 * xi * xi;
  } else {
    const double e0 = std::exp(-mu * xi), e1 = std::exp(-mu * (1 - xi));
    v << 1, xi, e0, e1;
    dv << 0, 1, -mu * e0, mu * e1;
  }
  n.noalias() = coeff.transpose() * v;
  dn_dx.noalias() = coeff.transpose() * dv / l;
}

// A unit torque at a on the bar of length l held at both nodes: the exact sub-elements [0, a]
// and [a, l] and the twist and twist rate u at a (static condensation of a node at a). The
// field of piece 0 ([0, a]) or 1 ([a, l]) at its local coordinate xi is twist(piece, xi).
struct HeldTorque {
  double a, l, lambda;
  VlasovBasis left, right;
  Eigen::Vector2d u;
  HeldTorque(const TorsionSection& s, double lambda_, double a_, double l_)
      : a(a_), l(l_), lambda(lambda_), left(vlasov_basis(s, a_)), right(vlasov_basis(s, l_ - a_)) {
    const Eigen::Matrix2d k = left.k.block<2, 2>(2, 2) + right.k.block<2, 2>(0, 0);
    u = k.inverse().col(0);
  }
  // The twist (and, if wanted, its rate) at local xi of a piece.
  double twist(int piece, double xi, double* rate = nullptr) const {
    const VlasovBasis& b = piece == 0 ? left : right;
    const double len = piece == 0 ? a : l - a;
    const int c = piece == 0 ? 2 : 0;  // the piece's DOFs at the load point
    Eigen::Vector4d n, dn;
    basis_shape(b.hermite, b.coeff, lambda * len, len, xi, n, dn);
    if (rate) *rate = dn(c) * u(0) + dn(c + 1) * u(1);
    return n(c) * u(0) + n(c + 1) * u(1);
  }
};

}  // namespace

Eigen::Matrix<double, 4, 2> bending_bubble_mass(const BeamPlane& p, double length, double a) {
  const double l = length;
  a = std::clamp(a, 1e-6 * l, (1.0 - 1e-6) * l);
  const double b = l - a, phi = shear_parameter(p, l);
  const double phi1 = shear_parameter(p, a), phi2 = shear_parameter(p, b);
  const GaussRule<4>& gauss = gauss4();
  // Sub-element [0, a] carries the bubble through its node-b DOFs, [a, L] through its node-a
  // DOFs (the condensed node at a): fields [w; theta] = H_i(x) [w_a; theta_a].
  Eigen::Matrix<double, 4, 2> acc = Eigen::Matrix<double, 4, 2>::Zero();
  Eigen::Vector4d nw, nt, sw, st;
  for (int piece = 0; piece < 2; ++piece) {
    const double len = piece == 0 ? a : b, x0 = piece == 0 ? 0.0 : a;
    const double phis = piece == 0 ? phi1 : phi2;
    const int c = piece == 0 ? 2 : 0;  // the sub-element's DOFs at the load point
    for (int g = 0; g < 4; ++g) {
      const double x = x0 + gauss.x[g] * len, wgt = gauss.w[g] * len;
      timoshenko_shape(phi, l, x / l, nw, nt);
      timoshenko_shape(phis, len, gauss.x[g], sw, st);
      for (int k = 0; k < 2; ++k)
        acc.col(k) += wgt * (p.rho_a * sw(c + k) * nw + p.rho_i * st(c + k) * nt);
    }
  }
  return acc * bending_bubble(p, l, a).g;
}

VlasovElement::VlasovElement(const TorsionSection& s, double length)
    : s_(s), length_(length), lambda_(std::sqrt(s.gj / s.eiw)) {
  const VlasovBasis b = vlasov_basis(s, length);
  hermite_ = b.hermite;
  coeff_ = b.coeff;
  k_ = b.k;
  m_ = b.m;
  // The bubble table: fine enough for the boundary layers of width 1 / lambda at the nodes.
  const int n = std::clamp(static_cast<int>(std::ceil(32.0 * lambda_ * length)), 256, 4096);
  table_g_.resize(static_cast<std::size_t>(n) + 1);
  table_dg_.assign(static_cast<std::size_t>(n) + 1, 0.0);  // g' = 0 at the held nodes
  const double h = length / n, fd = 1e-6 * length;
  for (int i = 0; i <= n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    table_g_[si] = exact_compliance(i * h);
    if (i > 0 && i < n)
      table_dg_[si] = (exact_compliance(i * h + fd) - exact_compliance(i * h - fd)) / (2 * fd);
  }
}

void VlasovElement::shape(double xi, Eigen::Vector4d& n, Eigen::Vector4d& dn_dx) const noexcept {
  basis_shape(hermite_, coeff_, lambda_ * length_, length_, xi, n, dn_dx);
}

double VlasovElement::exact_compliance(double a) const {
  const double l = length_;
  if (!(a > 1e-9 * l && a < (1 - 1e-9) * l)) return 0.0;
  const Eigen::Matrix2d k =
      vlasov_basis(s_, a).k.block<2, 2>(2, 2) + vlasov_basis(s_, l - a).k.block<2, 2>(0, 0);
  return k(1, 1) / (k(0, 0) * k(1, 1) - k(0, 1) * k(1, 0));
}

Eigen::Vector4d VlasovElement::bubble_mass(double a) const {
  const double l = length_;
  a = std::clamp(a, 1e-6 * l, (1.0 - 1e-6) * l);
  const HeldTorque held(s_, lambda_, a, l);
  const GaussRule<4>& gauss = gauss4();
  constexpr int panels = 4;  // composite rule: the exponential basis is not a polynomial
  Eigen::Vector4d acc = Eigen::Vector4d::Zero(), n, dn;
  for (int piece = 0; piece < 2; ++piece) {
    const double len = piece == 0 ? a : l - a, x0 = piece == 0 ? 0.0 : a;
    for (int pnl = 0; pnl < panels; ++pnl)
      for (int g = 0; g < 4; ++g) {
        const double xi = (pnl + gauss.x[g]) / panels, x = x0 + xi * len;
        const double wgt = gauss.w[g] * len / panels;
        shape(x / l, n, dn);
        double dphi = 0.0;
        const double phi = held.twist(piece, xi, &dphi);
        acc += wgt * (s_.rho_ip * phi * n + s_.rho_iw * dphi * dn);
      }
  }
  return acc;
}

namespace {
// Cubic Hermite interpolation of a table of g and dg/da on [0, length] (n intervals).
TorsionBubble hermite_table(const std::vector<double>& g, const std::vector<double>& dg,
                            double length, double a) noexcept {
  TorsionBubble out;
  const int n = static_cast<int>(g.size()) - 1;
  if (n < 1) return out;
  const double h = length / n, u = std::clamp(a / h, 0.0, double(n));
  const int i = std::min(static_cast<int>(u), n - 1);
  const double t = u - i, t2 = t * t, t3 = t2 * t;
  const auto si = static_cast<std::size_t>(i);
  const double g0 = g[si], g1 = g[si + 1];
  const double d0 = h * dg[si], d1 = h * dg[si + 1];
  out.g = (2 * t3 - 3 * t2 + 1) * g0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * g1 +
          (t3 - t2) * d1;
  out.dg_da = ((6 * t2 - 6 * t) * g0 + (3 * t2 - 4 * t + 1) * d0 + (-6 * t2 + 6 * t) * g1 +
               (3 * t2 - 2 * t) * d1) /
              h;
  out.rate = 0.5 * out.dg_da;
  return out;
}

}  // namespace

TorsionBubble VlasovElement::bubble(double a) const noexcept {
  return hermite_table(table_g_, table_dg_, length_, a);
}

double VlasovElement::patch_compliance(double c, double eps) const {
  const double l = length_;
  if (!(eps > 0.0)) return exact_compliance(c);
  const GaussRule<8>& g = gauss8();
  auto kernel = [&](double r) { return 0.75 / eps * std::max(0.0, 1.0 - r * r / (eps * eps)); };
  double total = 0.0;
  // The parts of [c - eps, c + eps] in this element and its neighbours, in each one's local
  // coordinates: [lo, hi] with the patch centre at local `centre`.
  for (int side = -1; side <= 1; ++side) {
    const double centre = c - side * l;
    const double lo = std::max(0.0, centre - eps), hi = std::min(l, centre + eps);
    if (!(hi > lo)) continue;
    for (int j = 0; j < 8; ++j) {
      const double s = lo + (hi - lo) * g.x[j], ws = (hi - lo) * g.w[j] * kernel(s - centre);
      if (!(s > 1e-9 * l && s < (1 - 1e-9) * l)) continue;
      const HeldTorque held(s_, lambda_, s, l);
      double inner = 0.0;
      // [lo, s] on the sub-element [0, s], [s, hi] on [s, L]: smooth integrands.
      for (int piece = 0; piece < 2; ++piece) {
        const double a = piece == 0 ? lo : s, b = piece == 0 ? s : hi;
        if (!(b > a)) continue;
        for (int i = 0; i < 8; ++i) {
          const double r = a + (b - a) * g.x[i], wr = (b - a) * g.w[i] * kernel(r - centre);
          inner += wr * held.twist(piece, piece == 0 ? r / s : (r - s) / (l - s));
        }
      }
      total += ws * inner;
    }
  }
  return total;
}

void VlasovElement::tabulate_patch(double eps) {
  patch_ = eps > 0.0 ? std::min(eps, 0.5 * length_) : 0.0;
  patch_g_.clear(), patch_dg_.clear();
  if (patch_ == 0.0) return;
  const int n = static_cast<int>(table_g_.size()) - 1;
  const double h = length_ / n, fd = 1e-6 * length_;
  patch_g_.resize(static_cast<std::size_t>(n) + 1);
  patch_dg_.resize(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    patch_g_[si] = patch_compliance(i * h, patch_);
    // D(c) = D(L - c) (a symmetric element) and D is periodic in the element (elements
    // alike), so dD/dc = 0 at the nodes.
    patch_dg_[si] =
        i == 0 || i == n
            ? 0.0
            : (patch_compliance(i * h + fd, patch_) - patch_compliance(i * h - fd, patch_)) /
                  (2 * fd);
  }
}

TorsionBubble VlasovElement::patch_bubble(double c) const noexcept {
  return hermite_table(patch_g_, patch_dg_, length_, c);
}

}  // namespace railflex::model
