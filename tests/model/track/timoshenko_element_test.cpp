// Timoshenko beam and warping torsion elements against closed-form beam theory.

#include "model/track/timoshenko_element.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

using namespace railflex::model;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// CHN60 vertical plane (docs/references.md §R1.5), kappa = 0.4 (cases/tracks/rails/chn60.toml).
BeamPlane chn60_vertical() {
  const double e = 2.059e11, g = e / (2.0 * 1.3), a = 7.745e-3, i = 3.217e-5, m = 60.64;
  return {e * i, 0.4 * g * a, m, m / a * i};
}

// Analytical simply supported Timoshenko frequencies (both branches), from
// w = W sin(kx), psi = P cos(kx), k = n pi / L in
//   kGA(w'' - psi') = rhoA w_tt,  EI psi'' + kGA(w' - psi) = rhoI psi_tt:
//   (kGA k^2 - rhoA w^2)(EI k^2 + kGA - rhoI w^2) - (kGA k)^2 = 0.
std::vector<double> ss_timoshenko_omegas(const BeamPlane& p, double length, int n_max) {
  std::vector<double> out;
  for (int n = 1; n <= n_max; ++n) {
    const double k = n * std::numbers::pi / length;
    const double a = p.rho_a * p.rho_i;
    const double b = -(p.rho_a * (p.ei * k * k + p.kga) + p.rho_i * p.kga * k * k);
    const double c = p.kga * k * k * (p.ei * k * k + p.kga) - p.kga * p.kga * k * k;
    const double disc = std::sqrt(b * b - 4.0 * a * c);
    out.push_back(std::sqrt((-b - disc) / (2.0 * a)));
    out.push_back(std::sqrt((-b + disc) / (2.0 * a)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// FE beam of n elements; returns the global K, M (DOFs w_i, theta_i interleaved).
void assemble_beam(const BeamPlane& p, double length, int n, Eigen::MatrixXd& k,
                   Eigen::MatrixXd& m) {
  const double le = length / n;
  const Eigen::Matrix4d ke = timoshenko_stiffness(p, le), me = timoshenko_mass(p, le);
  k = Eigen::MatrixXd::Zero(2 * n + 2, 2 * n + 2);
  m = k;
  for (int e = 0; e < n; ++e) {
    k.block<4, 4>(2 * e, 2 * e) += ke;
    m.block<4, 4>(2 * e, 2 * e) += me;
  }
}

Eigen::VectorXd sorted_omegas(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m);
  REQUIRE(es.info() == Eigen::Success);
  return es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

// Drops the rows and columns in `fixed`.
Eigen::MatrixXd reduce(const Eigen::MatrixXd& a, const std::vector<int>& fixed) {
  std::vector<int> keep;
  for (int i = 0; i < a.rows(); ++i)
    if (std::find(fixed.begin(), fixed.end(), i) == fixed.end()) keep.push_back(i);
  Eigen::MatrixXd r(keep.size(), keep.size());
  for (std::size_t i = 0; i < keep.size(); ++i)
    for (std::size_t j = 0; j < keep.size(); ++j) r(i, j) = a(keep[i], keep[j]);
  return r;
}

}  // namespace

TEST_CASE(
    "timoshenko element: stiffness equals the strain-energy integral of its shape functions") {
  // Independent route: K = int EI nt'^T nt' + kGA (nw' - nt)^T (nw' - nt) dx by
  // central differences and 6-point Gauss, against the closed form (Przemieniecki).
  const BeamPlane p = chn60_vertical();
  const double le = 0.2, phi = shear_parameter(p, le), h = 1e-6;
  const double xg[6] = {-0.9324695142, -0.6612093865, -0.2386191861,
                        0.2386191861,  0.6612093865,  0.9324695142};
  const double wg[6] = {0.1713244924, 0.3607615730, 0.4679139346,
                        0.4679139346, 0.3607615730, 0.1713244924};
  Eigen::Matrix4d k = Eigen::Matrix4d::Zero();
  for (int g = 0; g < 6; ++g) {
    const double xi = 0.5 * (xg[g] + 1.0);
    Eigen::Vector4d nw0, nt0, nw1, nt1, nw, nt;
    timoshenko_shape(phi, le, xi - h, nw0, nt0);
    timoshenko_shape(phi, le, xi + h, nw1, nt1);
    timoshenko_shape(phi, le, xi, nw, nt);
    const Eigen::Vector4d dnw = (nw1 - nw0) / (2.0 * h * le), dnt = (nt1 - nt0) / (2.0 * h * le);
    const Eigen::Vector4d gamma = dnw - nt;
    k += 0.5 * wg[g] * le * (p.ei * dnt * dnt.transpose() + p.kga * gamma * gamma.transpose());
  }
  const Eigen::Matrix4d kc = timoshenko_stiffness(p, le);
  // 1e-6: central-difference truncation (h^2 ~ 1e-12) and round-off (eps/h ~ 1e-10)
  // relative to the largest entry; 10-digit Gauss constants.
  CHECK((k - kc).cwiseAbs().maxCoeff() < 1e-6 * kc.cwiseAbs().maxCoeff());
}

TEST_CASE("timoshenko element: one element gives the exact cantilever tip deflection") {
  // Tip load P: w = P L^3 / (3 EI) + P L / (kappa G A) (Timoshenko & Gere).
  const BeamPlane p = chn60_vertical();
  const double p_tip = 1.0e4;
  for (double len : {0.2, 0.6, 3.0}) {
    const Eigen::Matrix4d k = timoshenko_stiffness(p, len);
    const Eigen::Vector2d u = k.block<2, 2>(2, 2).ldlt().solve(Eigen::Vector2d(p_tip, 0.0));
    const double exact = p_tip * len * len * len / (3.0 * p.ei) + p_tip * len / p.kga;
    // 1e-10: the IIE element is exact in statics; only round-off remains.
    CHECK_THAT(u(0), WithinRel(exact, 1e-10));
  }
}

TEST_CASE("timoshenko element: rigid-body motions carry no strain energy and the full mass") {
  const BeamPlane p = chn60_vertical();
  const double le = 0.2;
  const Eigen::Matrix4d k = timoshenko_stiffness(p, le), m = timoshenko_mass(p, le);
  const Eigen::Vector4d translation(1.0, 0.0, 1.0, 0.0), rotation(0.0, 1.0, le, 1.0);
  const double scale = k.cwiseAbs().maxCoeff();
  // 1e-12 relative to the largest stiffness entry: round-off only.
  CHECK((k * translation).cwiseAbs().maxCoeff() < 1e-12 * scale);
  CHECK((k * rotation).cwiseAbs().maxCoeff() < 1e-12 * scale);
  // Translation: kinetic energy of rhoA L exactly (4-point Gauss is exact for the
  // degree-6 integrand); 1e-13 is round-off.
  CHECK_THAT(translation.dot(m * translation), WithinRel(p.rho_a * le, 1e-13));
}

TEST_CASE("timoshenko beam: simply supported frequencies converge to Timoshenko theory") {
  // CHN60 vertical, L = 2 m: the first modes include noticeable shear and rotary
  // inertia (Phi of the whole span ~ 0.08).
  const BeamPlane p = chn60_vertical();
  const double len = 2.0;
  const std::vector<double> exact = ss_timoshenko_omegas(p, len, 30);
  std::vector<double> previous_error(4, 1e9);
  for (int n : {4, 8, 16, 32}) {
    Eigen::MatrixXd k, m;
    assemble_beam(p, len, n, k, m);
    const std::vector<int> pinned{0, 2 * n};  // w = 0 at both ends, rotations free
    const Eigen::VectorXd w = sorted_omegas(reduce(k, pinned), reduce(m, pinned));
    for (int mode = 0; mode < 4; ++mode) {
      const double err = std::abs(w(mode) - exact[mode]) / exact[mode];
      INFO("n = " << n << ", mode " << mode + 1 << ": FE " << w(mode) / (2 * std::numbers::pi)
                  << " Hz, Timoshenko " << exact[mode] / (2 * std::numbers::pi) << " Hz, error "
                  << err);
      // Convergence under refinement. The IIE shape functions depend on
      // Phi ~ 1/h^2, which tends to linear interpolation as h -> 0, so the
      // consistent-mass frequencies converge as h^2: halving h must cut the
      // error by >= 3.5 (4 asymptotically) once 2 elements span a half wave.
      if (n >= 8 && n / (mode + 1) >= 4) CHECK(previous_error[mode] / err > 3.5);
      previous_error[mode] = err;
      // 0.5 %: the measured h^2 constant at 8 elements per half wave (mode 4, n = 32).
      if (n == 32) CHECK(err < 5e-3);
    }
  }
  // Shear and rotary inertia matter: the Euler-Bernoulli value of mode 4 is > 10 % higher.
  const double k4 = 4.0 * std::numbers::pi / len;
  const double eb4 = k4 * k4 * std::sqrt(p.ei / p.rho_a);
  CHECK(eb4 > 1.10 * exact[3]);
}

namespace {
// CHN60 torsion (cases/tracks/rails/chn60.toml): G = E / 2(1 + nu), J = 2.104e-6 m^4,
// I_w = 1.8e-8 m^6, I_p = 3.741e-5 m^4, rho = m / A.
TorsionSection chn60_torsion(double iw = 1.8e-8) {
  const double e = 2.059e11, rho = 60.64 / 7.745e-3;
  return {e / 2.6 * 2.104e-6, e * iw, rho * 3.741e-5, rho * iw};
}

// n equal elements on [0, L]; DOFs (phi_i, phi'_i) interleaved.
void assemble_torsion(const TorsionSection& s, double length, int n, Eigen::MatrixXd& k,
                      Eigen::MatrixXd& m) {
  const VlasovElement e(s, length / n);
  k = Eigen::MatrixXd::Zero(2 * n + 2, 2 * n + 2);
  m = k;
  for (int i = 0; i < n; ++i) {
    k.block<4, 4>(2 * i, 2 * i) += e.stiffness();
    m.block<4, 4>(2 * i, 2 * i) += e.mass();
  }
}
}  // namespace

TEST_CASE("warping torsion element: one element gives the exact cantilever twist") {
  // Bar held at x = 0 (phi = phi' = 0, warping restrained), torque T at the free end (no
  // bimoment): phi(L) = T / GJ (L - tanh(lambda L) / lambda) (Timoshenko & Gere 1961,
  // Theory of Elastic Stability, sec. 5.2). lambda L = 0.8 and 4.5 (exponential basis).
  for (double len : {0.12, 0.7}) {
    const TorsionSection s = chn60_torsion();
    const double lambda = std::sqrt(s.gj / s.eiw), t = 250.0;
    const double exact = t / s.gj * (len - std::tanh(lambda * len) / lambda);
    for (int n : {1, 3}) {
      Eigen::MatrixXd k, m;
      assemble_torsion(s, len, n, k, m);
      const Eigen::MatrixXd kr = reduce(k, {0, 1});
      Eigen::VectorXd f = Eigen::VectorXd::Zero(kr.rows());
      f(kr.rows() - 2) = t;
      const Eigen::VectorXd u = kr.ldlt().solve(f);
      // 1e-10: the element is exact; round-off of the exponential basis.
      CHECK_THAT(u(kr.rows() - 2), WithinRel(exact, 1e-10));
    }
  }
  // lambda L = 0.02 (cubic basis): the warping cantilever T L^3 / (3 E I_w) with its St Venant
  // share; the cubic misses O((lambda L)^2) = 4e-4 of it.
  const TorsionSection s = chn60_torsion();
  const double lambda = std::sqrt(s.gj / s.eiw), len = 0.02 / lambda;
  Eigen::MatrixXd k, m;
  assemble_torsion(s, len, 1, k, m);
  const Eigen::MatrixXd kr = reduce(k, {0, 1});
  const Eigen::Vector2d u = kr.ldlt().solve(Eigen::Vector2d(1.0, 0.0));
  CHECK_THAT(u(0), WithinRel(1.0 / s.gj * (len - std::tanh(lambda * len) / lambda), 4e-4));
}

TEST_CASE("warping torsion element: rigid rotation carries no energy and the full inertia") {
  const TorsionSection s = chn60_torsion();
  for (double len : {0.005, 0.2, 2.0}) {  // cubic basis, and the exponential one
    const VlasovElement e(s, len);
    const Eigen::Vector4d rigid(1, 0, 1, 0);
    // 1e-9 of the element's stiffness scale: round-off of the basis inversion.
    CHECK((e.stiffness() * rigid).norm() < 1e-9 * e.stiffness().norm());
    CHECK_THAT(rigid.dot(e.mass() * rigid), WithinRel(s.rho_ip * len, 1e-10));
    CHECK((e.stiffness() - e.stiffness().transpose()).norm() < 1e-12 * e.stiffness().norm());
  }
}

TEST_CASE("warping torsion: simply supported frequencies converge to Vlasov theory") {
  // phi = sin(k x), k = n pi / L (phi = phi'' = 0 at the ends):
  //   omega^2 = (GJ k^2 + E I_w k^4) / (rho I_p + rho I_w k^2).
  const TorsionSection s = chn60_torsion();
  const double len = 3.0;
  double previous[3] = {0, 0, 0};
  for (int n : {8, 16, 32}) {
    Eigen::MatrixXd k, m;
    assemble_torsion(s, len, n, k, m);
    const std::vector<int> held{0, 2 * n};  // phi at both ends; phi' free (no bimoment)
    const Eigen::VectorXd w = sorted_omegas(reduce(k, held), reduce(m, held));
    for (int mode = 1; mode <= 3; ++mode) {
      const double kk = mode * std::numbers::pi / len;
      const double exact =
          std::sqrt((s.gj * kk * kk + s.eiw * kk * kk * kk * kk) / (s.rho_ip + s.rho_iw * kk * kk));
      const double err = std::abs(w(mode - 1) - exact) / exact;
      // The element is exact statically; its consistent mass converges as h^4: each halving
      // must cut the error by >= 10 (16 asymptotically).
      if (previous[mode - 1] > 0.0 && err > 1e-12) CHECK(previous[mode - 1] / err > 10.0);
      previous[mode - 1] = err;
      // 1e-4: 0.01 %, above the measured 3e-6 .. 3e-5 for modes 1 .. 3 at 32 elements.
      if (n == 32) CHECK(err < 1e-4);
    }
  }
}

TEST_CASE("warping torsion bubble: the held bar's compliance at the load point") {
  const TorsionSection s = chn60_torsion();
  const double lambda = std::sqrt(s.gj / s.eiw);
  for (double len : {0.05, 0.2, 0.6}) {
    const VlasovElement e(s, len);
    // Midpoint: by symmetry the half bar, held at 0, slope-free at L/2, carries T/2:
    //   g(L/2) = 1 / (2 GJ) (L/2 - 2 tanh(lambda L / 4) / lambda).
    const double mid = 0.5 / s.gj * (0.5 * len - 2.0 * std::tanh(0.25 * lambda * len) / lambda);
    CHECK_THAT(e.exact_compliance(0.5 * len), WithinRel(mid, 1e-9));  // round-off
    for (double frac : {0.0, 0.013, 0.1, 0.37, 0.5, 0.81, 0.999, 1.0}) {
      const double a = frac * len;
      const TorsionBubble b = e.bubble(a);
      const double g = e.exact_compliance(a), h = 1e-6 * len;
      // The table (>= 256 cubic Hermite intervals): 1e-6 of the midpoint value.
      CHECK_THAT(b.g, WithinAbs(g, 1e-6 * mid));
      if (frac > 0.0 && frac < 1.0) {
        const double slope = (e.exact_compliance(a + h) - e.exact_compliance(a - h)) / (2 * h);
        INFO("L " << len << " a/L " << frac << ": dg/da " << b.dg_da << ", exact " << slope);
        CHECK_THAT(b.dg_da, WithinAbs(slope, 1e-4 * mid / len));  // table slope, 1e-4
      }
      CHECK_THAT(2 * b.rate, WithinRel(b.dg_da, 1e-14));
    }
    // Held at both nodes: g and its slope vanish there (the C1 field cannot kink at a node).
    CHECK_THAT(e.bubble(0.0).dg_da, WithinAbs(0.0, 1e-12 * mid / len));
    CHECK_THAT(e.bubble(len).dg_da, WithinAbs(0.0, 1e-12 * mid / len));
  }
  // Limits: St Venant (I_w -> 0) a b / (GJ L) away from the nodes; pure warping (GJ -> 0 in
  // effect, lambda L << 1) the clamped beam's a^3 b^3 / (3 E I_w L^3) (Roark, Table 8.1 1e).
  {
    const TorsionSection sv = chn60_torsion(1e-13);  // lambda L = 460 on 0.2 m
    const VlasovElement e(sv, 0.2);
    // 2 / (lambda a): the boundary layers of width 1 / lambda at both held nodes.
    const double a = 0.07, b = 0.13;
    CHECK_THAT(e.exact_compliance(a),
               WithinRel(a * b / (sv.gj * 0.2), 2.0 / (std::sqrt(sv.gj / sv.eiw) * a)));
  }
  {
    const double len = 0.01;  // lambda L = 0.07
    const VlasovElement e(s, len);
    const double a = 0.3 * len, b = len - a;
    const double beam = a * a * a * b * b * b / (3.0 * s.eiw * len * len * len);
    // The St Venant share lowers it by O((lambda L)^2 / 30) ~ 2e-4.
    CHECK_THAT(e.exact_compliance(a), WithinRel(beam, 1e-3));
    CHECK(e.exact_compliance(a) < beam);
  }
}

namespace {
// Fixed-fixed beam under a point load P at a (b = L - a), deflection for x <= a (Roark's
// Formulas for Stress and Strain, 7th ed., Table 8.1 case 1e): w = P b^2 x^2 (3 a L - 3 a x - b x)
// / (6 EI L^3); for x >= a the mirror image (x -> L - x, a <-> b).
double fixed_fixed_w(double ei, double len, double a, double x) {
  if (x > a) return fixed_fixed_w(ei, len, len - a, len - x);
  const double b = len - a;
  return b * b * x * x * (3 * a * len - 3 * a * x - b * x) / (6 * ei * len * len * len);
}
}  // namespace

TEST_CASE("element bubble: the clamped-clamped compliance at the load point is the beam's") {
  const BeamPlane tim = chn60_vertical();
  BeamPlane eb = tim;
  eb.kga = std::numeric_limits<double>::infinity();
  const double len = 0.2;
  for (double a : {0.02, 0.05, 0.1, 0.137, 0.19}) {
    const double b = len - a, l3 = len * len * len;
    const ElementBubble e = bending_bubble(eb, len, a);
    // Roark: w(a) = P a^3 b^3 / (3 EI L^3), w'(a) = P a^2 b^2 (b - a) / (2 EI L^3); the
    // rotation under a moment follows by reciprocity (g symmetric). 1e-9: round-off of the
    // 2x2 inverse of sub-element stiffnesses ~ EI / a^3.
    CHECK_THAT(e.g(0, 0), WithinRel(a * a * a * b * b * b / (3 * eb.ei * l3), 1e-9));
    CHECK_THAT(e.g(1, 0), WithinRel(a * a * b * b * (b - a) / (2 * eb.ei * l3), 1e-9));
    CHECK_THAT(e.g(0, 1), WithinRel(e.g(1, 0), 1e-12));
    // Timoshenko: the force method on the cantilever [0, L] with the end reactions (R, M)
    // at L as redundants, Timoshenko cantilever flexibilities (bending as Euler-Bernoulli,
    // shear w = V x / kGA, the section rotation from bending only): w(L) = psi(L) = 0.
    // (At mid-span this is P L^3 / (192 EI) + P L / (4 kGA); elsewhere the shear also
    // changes the redundants, so the sum of the two parts is only approximate.)
    const double ei = tim.ei, kga = tim.kga;
    Eigen::Matrix2d f;
    f << l3 / (3 * ei) + len / kga, len * len / (2 * ei), len * len / (2 * ei), len / ei;
    const Eigen::Vector2d load(a * a * (3 * len - a) / (6 * ei) + a / kga, a * a / (2 * ei));
    const Eigen::Vector2d red = f.partialPivLu().solve(-load);
    const double w_exact = a * a * a / (3 * ei) + a / kga +
                           red(0) * (a * a * (3 * len - a) / (6 * ei) + a / kga) +
                           red(1) * a * a / (2 * ei);
    const ElementBubble t = bending_bubble(tim, len, a);
    CHECK_THAT(t.g(0, 0), WithinRel(w_exact, 1e-9));
    // Reciprocity: rate + rate^T = dg/da; and dg/da is the derivative of g (central
    // difference, step 1e-6 m: truncation and round-off ~1e-8 relative).
    for (const BeamPlane* p : std::array<const BeamPlane*, 2>{&eb, &tim}) {
      const ElementBubble x = bending_bubble(*p, len, a);
      const double h = 1e-6;
      const Eigen::Matrix2d fd =
          (bending_bubble(*p, len, a + h).g - bending_bubble(*p, len, a - h).g) / (2 * h);
      const double scale = x.dg_da.cwiseAbs().maxCoeff();
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          CHECK_THAT(x.dg_da(i, j), WithinAbs(fd(i, j), 1e-6 * scale));
          CHECK_THAT(x.rate(i, j) + x.rate(j, i), WithinAbs(x.dg_da(i, j), 1e-9 * scale));
        }
    }
    // The material rate of the field under a load moving along the fixed-fixed beam,
    // d/da w(x, a) at x = a (Roark's field, the mean of the one-sided central differences;
    // w is C1 at the load for Euler-Bernoulli, so both sides agree): rate(0, 0).
    const double h = 1e-7;
    const double rate_left = (fixed_fixed_w(eb.ei, len, a + h, a - 2 * h) -
                              fixed_fixed_w(eb.ei, len, a - h, a - 2 * h)) /
                             (2 * h);
    const double rate_right = (fixed_fixed_w(eb.ei, len, a + h, a + 2 * h) -
                               fixed_fixed_w(eb.ei, len, a - h, a + 2 * h)) /
                              (2 * h);
    // 1e-4: the offset 2h of the sample point from the load (relative ~ 2h / a).
    CHECK_THAT(e.rate(0, 0), WithinRel(0.5 * (rate_left + rate_right), 1e-4));
  }
  // At the nodes the bubble vanishes.
  CHECK(bending_bubble(tim, len, 0.0).g.norm() < 1e-5 * bending_bubble(tim, len, 0.1).g.norm());
}

namespace {
// Polynomials as coefficient vectors c[k] x^k.
using Poly = std::vector<double>;
Poly integrate(const Poly& p) {
  Poly q(p.size() + 1, 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) q[k + 1] = p[k] / static_cast<double>(k + 1);
  return q;
}
double eval(const Poly& p, double x, int derivative = 0) {
  double s = 0.0;
  for (std::size_t k = static_cast<std::size_t>(derivative); k < p.size(); ++k) {
    double c = p[k];
    for (int d = 0; d < derivative; ++d) c *= static_cast<double>(k) - d;
    s += c * std::pow(x, static_cast<double>(k) - derivative);
  }
  return s;
}
}  // namespace

TEST_CASE("bubble mass: the bubble's coupling is the held beam's deflection under rho A n_j") {
  // By Maxwell-Betti, int rho A n_j(x) G(x, a) dx (force column) is the deflection at a, and the
  // moment column the slope there, of the beam clamped at both ends under the distributed load
  // q = rho A n_j(x). Euler-Bernoulli: EI u'''' = q, u = u' = 0 at 0 and L, solved here in
  // closed form (four integrals of the cubic q plus the cubic fixed by the four conditions).
  BeamPlane eb = chn60_vertical();
  eb.kga = std::numeric_limits<double>::infinity();
  eb.rho_i = 0.0;
  const double len = 0.2;
  for (int j = 0; j < 4; ++j) {
    // Hermite shape n_j(x) as a polynomial in x.
    const double l = len;
    const std::array<Poly, 4> shapes{
        Poly{1, 0, -3 / (l * l), 2 / (l * l * l)}, Poly{0, 1, -2 / l, 1 / (l * l)},
        Poly{0, 0, 3 / (l * l), -2 / (l * l * l)}, Poly{0, 0, -1 / l, 1 / (l * l)}};
    Poly q = shapes[static_cast<std::size_t>(j)];
    for (double& c : q) c *= eb.rho_a / eb.ei;
    Poly u = integrate(integrate(integrate(integrate(q))));
    // u += c0 + c1 x + c2 x^2 + c3 x^3 with u(0) = u'(0) = 0 (c0 = c1 = 0) and u(L) = u'(L) = 0.
    Eigen::Matrix2d m;
    m << l * l, l * l * l, 2 * l, 3 * l * l;
    const Eigen::Vector2d c = m.inverse() * -Eigen::Vector2d(eval(u, l), eval(u, l, 1));
    u[2] += c(0), u[3] += c(1);
    for (double frac : {0.1, 0.3, 0.5, 0.77}) {
      const double a = frac * len;
      const Eigen::Matrix<double, 4, 2> p = bending_bubble_mass(eb, len, a);
      INFO("n_" << j << ", a = " << a);
      // 1e-9 of the column's scale: round-off (4-point Gauss is exact for these polynomials).
      CHECK_THAT(p(j, 0), WithinAbs(eval(u, a), 1e-9 * eb.rho_a * std::pow(len, 5) / eb.ei));
      CHECK_THAT(p(j, 1), WithinAbs(eval(u, a, 1), 1e-9 * eb.rho_a * std::pow(len, 4) / eb.ei));
    }
  }
  // Timoshenko and warping torsion: the same Maxwell-Betti reading on a fine mesh of the held
  // element (64 sub-elements, a node at a, the distributed load's consistent nodal loads).
  const BeamPlane tim = chn60_vertical();
  const TorsionSection tor = chn60_torsion();
  const int n = 64, at = 19;
  const double a = at * len / n;  // a node of the fine mesh, 0.297 L
  const VlasovElement coarse(tor, len), fine_t(tor, len / n);
  const Eigen::Matrix4d kb = timoshenko_stiffness(tim, len / n);
  for (int j = 0; j < 4; ++j) {
    Eigen::MatrixXd kt = Eigen::MatrixXd::Zero(2 * n + 2, 2 * n + 2), k = kt;
    Eigen::VectorXd ft = Eigen::VectorXd::Zero(2 * n + 2), f = ft;
    for (int e = 0; e < n; ++e) {
      k.block<4, 4>(2 * e, 2 * e) += kb;
      kt.block<4, 4>(2 * e, 2 * e) += fine_t.stiffness();
      // Consistent loads of q = rho A n_j (Timoshenko: the coarse element's n_w) and of the
      // torque rho I_p n_j with the bimoment rho I_w n_j', by 4-point Gauss per sub-element.
      const double ga = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
      const double gb = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
      const double wa = (18.0 + std::sqrt(30.0)) / 72.0, wb = (18.0 - std::sqrt(30.0)) / 72.0;
      const std::array<double, 4> gx{0.5 * (1 - gb), 0.5 * (1 - ga), 0.5 * (1 + ga),
                                     0.5 * (1 + gb)};
      const std::array<double, 4> gw{wb, wa, wa, wb};
      for (int g = 0; g < 4; ++g) {
        const double h = len / n, x = (e + gx[static_cast<std::size_t>(g)]) * h;
        const double w = gw[static_cast<std::size_t>(g)] * h;
        Eigen::Vector4d nw, nt, sw, st, cn, cdn, sn, sdn;
        timoshenko_shape(shear_parameter(tim, len), len, x / len, nw, nt);
        timoshenko_shape(shear_parameter(tim, h), h, gx[static_cast<std::size_t>(g)], sw, st);
        f.segment<4>(2 * e) += w * (tim.rho_a * nw(j) * sw + tim.rho_i * nt(j) * st);
        coarse.shape(x / len, cn, cdn);
        fine_t.shape(gx[static_cast<std::size_t>(g)], sn, sdn);
        ft.segment<4>(2 * e) += w * (tor.rho_ip * cn(j) * sn + tor.rho_iw * cdn(j) * sdn);
      }
    }
    const std::vector<int> held{0, 1, 2 * n, 2 * n + 1};
    auto reduced_solve = [&](const Eigen::MatrixXd& kk, const Eigen::VectorXd& ff) {
      const Eigen::MatrixXd kr = reduce(kk, held);
      Eigen::VectorXd fr(kr.rows());
      for (int i = 2; i < 2 * n; ++i) fr(i - 2) = ff(i);
      return Eigen::VectorXd(kr.ldlt().solve(fr));
    };
    const Eigen::VectorXd u = reduced_solve(k, f), ut = reduced_solve(kt, ft);
    const Eigen::Matrix<double, 4, 2> p = bending_bubble_mass(tim, len, a);
    const Eigen::Vector4d pt = coarse.bubble_mass(a);
    INFO("n_" << j);
    // 1e-4: the fine mesh's consistent loads of a load that is not of the IIE/Vlasov
    // sub-element's own shape (measured convergence: 1e-5 at 64 sub-elements).
    CHECK_THAT(p(j, 0), WithinRel(u(2 * at - 2), 1e-4));
    CHECK_THAT(p(j, 1), WithinRel(u(2 * at - 1), 1e-4));
    CHECK_THAT(pt(j), WithinRel(ut(2 * at - 2), 1e-4));
  }
}

namespace {
// A torque k(r) = 3/(4 eps) (1 - r^2/eps^2) on [c - eps, c + eps] over a chain of alike bars of
// length L held at every node (phi = phi' = 0), the twist read with the same weight: each bar
// meshed with nodes only at the composite-Simpson points of the patch (and its ends), the
// torque put on those nodes with the Simpson weights. The warping element is exact for nodal
// loads, so this is the 2D Simpson rule on exact values of the Green's function, computed by
// a global solve (independent of the static condensation in VlasovElement).
double nodal_patch_reference(const TorsionSection& s, double len, double c, double eps,
                             int intervals) {
  const double h = 2.0 * eps / intervals;
  double total = 0.0;
  for (int side = -1; side <= 1; ++side) {
    const double centre = c - side * len;  // the patch centre in this bar's coordinates
    std::vector<double> x{0.0}, w{0.0};
    for (int i = 0; i <= intervals; ++i) {
      const double xi = centre - eps + i * h;
      if (!(xi > 1e-12 * len && xi < (1 - 1e-12) * len)) continue;
      const double r = (xi - centre) / eps;
      const double simpson = (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      x.push_back(xi);
      w.push_back(h / 3.0 * simpson * 0.75 / eps * std::max(0.0, 1.0 - r * r));
    }
    if (x.size() == 1) continue;
    x.push_back(len);
    w.push_back(0.0);
    const int nn = static_cast<int>(x.size());
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(2 * nn, 2 * nn);
    for (int i = 0; i + 1 < nn; ++i)
      k.block<4, 4>(2 * i, 2 * i) += VlasovElement(s, x[i + 1] - x[i]).stiffness();
    const Eigen::MatrixXd kr = reduce(k, {0, 1, 2 * nn - 2, 2 * nn - 1});
    Eigen::VectorXd f = Eigen::VectorXd::Zero(kr.rows());
    for (int i = 1; i + 1 < nn; ++i) f(2 * (i - 1)) = w[static_cast<std::size_t>(i)];
    const Eigen::VectorXd u = kr.ldlt().solve(f);
    total += f.dot(u);
  }
  return total;
}
}  // namespace

TEST_CASE("warping torsion patch: the double-averaged compliance of a spread torque") {
  const TorsionSection s = chn60_torsion();
  const double len = 0.2;  // the paper cases' rail element
  const VlasovElement e(s, len);
  struct Case {
    double eps, c;
  };
  // Inside the element, centred on a node, and straddling a node off-centre (the node on a
  // Simpson point of 80 intervals).
  for (const Case k : {Case{0.005, 0.1}, Case{0.005, 0.0}, Case{0.02, 0.1}, Case{0.02, 0.0},
                       Case{0.02, 0.187}, Case{0.05, 0.03}, Case{0.05, 0.12}}) {
    const double ref = nodal_patch_reference(s, len, k.c, k.eps, 160);
    const double coarse = nodal_patch_reference(s, len, k.c, k.eps, 80);
    const double d = e.patch_compliance(k.c, k.eps);
    // The point compliance averaged once (the load patch's approximation).
    double single = 0.0;
    {
      const int n = 160;
      const double h = 2 * k.eps / n;
      for (int i = 0; i <= n; ++i) {
        const double xi = k.c - k.eps + i * h, r = (xi - k.c) / k.eps;
        const double local = xi - std::floor(xi / len) * len;
        const double simpson = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        single += h / 3.0 * simpson * 0.75 / k.eps * (1.0 - r * r) * e.exact_compliance(local);
      }
    }
    INFO("eps " << k.eps << " c " << k.c << ": D " << d << ", reference " << ref
                << " (80: " << coarse << "), single average " << single);
    // The reference's own error: Simpson across the Green's function's third-derivative jump on
    // the diagonal, O(h^3); 80 against 160 intervals bounds it.
    const double ref_error = std::abs(ref - coarse);
    CHECK(ref_error < 2e-6 * ref);
    // 1e-5: the 8 x 8-point Gauss outer rule on the smooth averaged field, the exact inner
    // integrals, against a reference good to < 2e-6.
    CHECK_THAT(d, WithinRel(ref, 1e-5));
    // The test resolves what the single average misses (O((lambda eps)^2) and the straddled
    // node): by more than 10x its tolerance where the patch is wide.
    if (k.eps >= 0.02) CHECK(std::abs(single - ref) > 1e-4 * ref);
  }
  // The table: D and its slope by cubic Hermite on >= 256 intervals; rate = dD/dc / 2.
  VlasovElement t(s, len);
  t.tabulate_patch(0.02);
  CHECK(t.patch() == 0.02);
  const double mid = t.patch_compliance(0.1, 0.02);
  for (double c : {0.0, 0.004, 0.019, 0.021, 0.05, 0.1, 0.1333, 0.185, 0.2}) {
    const TorsionBubble b = t.patch_bubble(c);
    CHECK_THAT(b.g, WithinAbs(t.patch_compliance(c, 0.02), 1e-6 * mid));  // table, 1e-6
    const double fd = 1e-5;
    const double slope = (t.patch_compliance(std::min(c + fd, len), 0.02) -
                          t.patch_compliance(std::max(c - fd, 0.0), 0.02)) /
                         (std::min(c + fd, len) - std::max(c - fd, 0.0));
    // 1e-3 of mid / L: the table's slope against a central difference (one-sided at the nodes,
    // where the slope is zero by symmetry and periodicity).
    CHECK_THAT(b.dg_da, WithinAbs(c == 0.0 || c == len ? 0.0 : slope, 1e-3 * mid / len));
    CHECK_THAT(2 * b.rate, WithinRel(b.dg_da, 1e-14));
  }
}
