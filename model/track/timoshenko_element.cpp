#include "model/track/timoshenko_element.hpp"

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

Eigen::Matrix4d timoshenko_mass(const BeamPlane& p, double length) {
  // 4-point Gauss-Legendre on [0, 1].
  const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double wa = (18.0 + std::sqrt(30.0)) / 36.0, wb = (18.0 - std::sqrt(30.0)) / 36.0;
  const std::array<double, 4> pts{-b, -a, a, b};
  const std::array<double, 4> wts{wb, wa, wa, wb};
  const double phi = shear_parameter(p, length);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  Eigen::Vector4d nw, nt;
  for (int g = 0; g < 4; ++g) {
    timoshenko_shape(phi, length, 0.5 * (pts[g] + 1.0), nw, nt);
    const double w = 0.5 * wts[g] * length;
    m.noalias() += w * (p.rho_a * nw * nw.transpose() + p.rho_i * nt * nt.transpose());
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

TorsionBubble torsion_bubble(double gj, double length, double a) {
  a = std::clamp(a, 1e-6 * length, (1.0 - 1e-6) * length);
  const double b = length - a;
  return {a * b / (gj * length), (b - a) / (gj * length), 0.5 * (b - a) / (gj * length)};
}

Eigen::Matrix2d torsion_stiffness(double gj, double length) {
  Eigen::Matrix2d k;
  k << 1.0, -1.0, -1.0, 1.0;
  return gj / length * k;
}

Eigen::Matrix2d torsion_mass(double rho_ip, double length) {
  Eigen::Matrix2d m;
  m << 2.0, 1.0, 1.0, 2.0;
  return rho_ip * length / 6.0 * m;
}

}  // namespace railflex::model
