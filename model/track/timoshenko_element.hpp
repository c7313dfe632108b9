#pragma once
// Two-node Timoshenko beam element with interdependent interpolation (IIE,
// Friedman & Kosmatka 1993, Comput. Struct. 47:473-481) and a torsion element with
// warping (Vlasov). Nodal DOFs of one bending plane: [w_a, theta_a, w_b, theta_b]
// where theta is the section rotation expressed as a slope (theta = dw/dx for
// Euler-Bernoulli). The IIE shape functions solve the static Timoshenko
// equations exactly, so the stiffness is exact and one element reproduces the
// static deflection of a loaded span.

#include <Eigen/Core>
#include <vector>

namespace railflex::model {

// Section properties of one bending plane.
struct BeamPlane {
  double ei = 0.0;     // bending stiffness E I [N m^2]
  double kga = 0.0;    // shear stiffness kappa G A [N]
  double rho_a = 0.0;  // mass per length [kg/m]
  double rho_i = 0.0;  // rotary inertia per length rho I [kg m]
};

// Phi = 12 E I / (kappa G A L^2): the shear-flexibility ratio of an element.
double shear_parameter(const BeamPlane& p, double length);

// IIE shape functions at xi = x / L in [0, 1]: w = nw . q, theta = nt . q.
//   nw1 = (2xi^3 - 3xi^2 - Phi xi + 1 + Phi) / (1 + Phi)
//   nw2 = L (xi^3 - (2 + Phi/2) xi^2 + (1 + Phi/2) xi) / (1 + Phi)
//   nw3 = -(2xi^3 - 3xi^2 - Phi xi) / (1 + Phi)
//   nw4 = L (xi^3 - (1 - Phi/2) xi^2 - (Phi/2) xi) / (1 + Phi)
//   nt1 = 6 (xi^2 - xi) / ((1 + Phi) L),  nt2 = (3xi^2 - (4 + Phi) xi + 1 + Phi) / (1 + Phi)
//   nt3 = -nt1,                            nt4 = (3xi^2 - (2 - Phi) xi) / (1 + Phi)
void timoshenko_shape(double phi, double length, double xi, Eigen::Vector4d& nw,
                      Eigen::Vector4d& nt);

// x-derivatives d/dx = (1/L) d/dxi of the same shape functions.
void timoshenko_shape_dx(double phi, double length, double xi, Eigen::Vector4d& dnw,
                         Eigen::Vector4d& dnt);

// K = E I / ((1 + Phi) L^3) [12, 6L, -12, 6L; 6L, (4+Phi)L^2, -6L, (2-Phi)L^2; ...]
// (Przemieniecki 1968, Theory of Matrix Structural Analysis, eq. 5.116).
Eigen::Matrix4d timoshenko_stiffness(const BeamPlane& p, double length);

// Consistent mass M = int_0^L (rho A nw^T nw + rho I nt^T nt) dx with the same
// shape functions (4-point Gauss, exact for the degree-6 integrand).
Eigen::Matrix4d timoshenko_mass(const BeamPlane& p, double length);

// The loaded element's own deflection at an interior load point x = a (b = L - a), the part a
// 2-node element cannot represent: with both nodes held, a force F and a moment M at a
// displace the section there by [w; theta] = g [F; M] (theta the element's rotation DOF).
// g = (K1_bb(a) + K2_aa(b))^-1, the stiffness at a of the two sub-elements [0, a] and [a, L]:
// as both are exact for the static Timoshenko beam (Euler-Bernoulli: kga = inf), g is the
// clamped-clamped beam's exact compliance at a (P a^3 b^3 / (3 EI L^3) + P a b / (kGA L) for
// the deflection under a force), and the exact static deflection at a of an element with
// its nodes displaced is the nodal interpolation plus g [F; M] (static condensation of a
// node at a). For a load moving at speed V along +x:
//   dg_da   the change of g with the load's place;
//   rate    the material rate of the bubble field at the load point per unit speed:
//           dg_da minus the field's mean slope either side of a (the field is kinked at a
//           load), so the section under the load moves at V rate [F; M] (+ g d[F; M]/dt).
// Reciprocity (Maxwell-Betti) gives rate + rate^T = dg_da. a is clamped to [1e-6 L,
// (1 - 1e-6) L]: g -> 0 at the nodes, rate stays finite.
struct ElementBubble {
  Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d dg_da = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d rate = Eigen::Matrix2d::Zero();
};
ElementBubble bending_bubble(const BeamPlane& p, double length, double a);

// The bubble's mass coupling to the element's nodal DOFs: P(a) = int_0^L (rho A n_w^T B_w(x, a)
// + rho I n_t^T B_t(x, a)) dx (4x2), B(x, a) the bubble field of a unit [F; M] at a (the
// sub-elements' exact static fields, scaled by g). The bubble is part of the rail's motion: by
// Lagrange's equations with the consistent mass, the nodes feel the inertia
// -d^2/dt^2 (P(a) [F; M]) of the mass it moves, -V^2 P''(a) [F; M] for a steady load moving at
// V (docs/track.md, "Bubble inertia"). 4-point Gauss on both sub-elements (exact: polynomial).
Eigen::Matrix<double, 4, 2> bending_bubble_mass(const BeamPlane& p, double length, double a);

// Torsion with warping (Vlasov 1961, Thin-walled elastic beams; Timoshenko & Gere 1961,
// Theory of Elastic Stability, sec. 5.2): the twist phi of a bar obeys
//   E I_w phi'''' - G J phi'' + rho I_p phi_tt - rho I_w phi''_tt = m_x,
// the torque carried is G J phi' - E I_w phi''' and the bimoment E I_w phi''. Nodal DOFs of
// the element: [phi_a, phi'_a, phi_b, phi'_b]. The shape functions solve the static equation
// exactly (basis 1, x, exp(-lambda x), exp(-lambda (L - x)), lambda = sqrt(G J / E I_w)), so
// the stiffness is exact and, as for the IIE beam, one element reproduces the static twist of
// a span; where lambda L < 0.05 the cubic Hermite basis is used (the two differ there by
// O((lambda L)^2) of the small St Venant share). The twist is C1 across nodes, so a torque
// moving over the rail changes the nodal loads smoothly.
struct TorsionSection {
  double gj = 0.0;      // St Venant stiffness G J [N m^2]
  double eiw = 0.0;     // warping stiffness E I_w [N m^4], > 0
  double rho_ip = 0.0;  // torsional inertia per length rho I_p [kg m]
  double rho_iw = 0.0;  // warping inertia per length rho I_w [kg m^3]
};

// The loaded element's own twist under a point torque T at a (as ElementBubble): g is the
// compliance there of the bar held at both nodes (phi = phi' = 0), dg_da its change with a,
// rate = dg_da / 2 (the field is C1 at the load and g(x, a) symmetric, so the material rate
// under a moving load is half the change of g: Maxwell-Betti).
struct TorsionBubble {
  double g = 0.0, dg_da = 0.0, rate = 0.0;
};

class VlasovElement {
 public:
  VlasovElement() = default;
  VlasovElement(const TorsionSection& s, double length);

  double length() const { return length_; }
  double lambda() const { return lambda_; }
  // Shape functions at xi = x / L in [0, 1]: phi = n . q, phi' = dn_dx . q. Allocation-free.
  void shape(double xi, Eigen::Vector4d& n, Eigen::Vector4d& dn_dx) const noexcept;
  // K = int (G J n'^T n' + E I_w n''^T n'') dx, M = int (rho I_p n^T n + rho I_w n'^T n') dx
  // (closed-form integrals of the basis).
  const Eigen::Matrix4d& stiffness() const { return k_; }
  const Eigen::Matrix4d& mass() const { return m_; }
  // The bubble at a in [0, L]: the exact compliance (exact_compliance) tabulated at
  // construction with its slope and interpolated by cubic Hermite in a. Allocation-free.
  TorsionBubble bubble(double a) const noexcept;
  // The compliance at a computed directly: static condensation of a node at a with the exact
  // sub-elements [0, a] and [a, L], g = ((K1_bb(a) + K2_aa(L - a))^-1)_00.
  double exact_compliance(double a) const;
  // The bubble's mass coupling P(a) = int (rho I_p n^T phi_b + rho I_w n'^T phi_b') dx for a unit
  // torque at a (as bending_bubble_mass; composite 4-point Gauss, 4 panels per sub-element).
  Eigen::Vector4d bubble_mass(double a) const;
  // A torque spread over [c - eps, c + eps] as the Hertz line load k(r) = 3/(4 eps)
  // (1 - r^2/eps^2), its twist read with the same weight: the compliance is the double average
  // D(c) = sum over elements e of int_e int_e k(r - c) k(s - c) G_e(r, s) dr ds (the elements
  // alike; a patch over a node loads and reads the element on either side; the held elements
  // do not couple). patch_compliance computes it directly (c in [0, L], eps <= L / 2): the inner
  // integral exactly, split at the source point where G_e has its third-derivative jump, the
  // outer by 8-point Gauss (the averaged field is smooth inside each part).
  double patch_compliance(double c, double eps) const;
  // Tabulates patch_compliance for eps (0: none) with its slope on the bubble table's grid;
  // patch_bubble(c) interpolates it by cubic Hermite (rate = dD/dc / 2, as for a point).
  void tabulate_patch(double eps);
  double patch() const { return patch_; }
  TorsionBubble patch_bubble(double c) const noexcept;

 private:
  TorsionSection s_;
  double length_ = 0.0, lambda_ = 0.0;
  bool hermite_ = false;                             // lambda L < 0.05: the cubic basis
  Eigen::Matrix4d coeff_ = Eigen::Matrix4d::Zero();  // n_j(xi) = sum_k basis_k(xi) coeff_(k, j)
  Eigen::Matrix4d k_ = Eigen::Matrix4d::Zero(), m_ = Eigen::Matrix4d::Zero();
  std::vector<double> table_g_, table_dg_;  // g and dg/da at a = i L / (size - 1)
  double patch_ = 0.0;
  std::vector<double> patch_g_, patch_dg_;  // D and dD/dc, same grid
};

}  // namespace railflex::model
