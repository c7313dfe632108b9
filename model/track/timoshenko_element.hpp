#pragma once
// Two-node Timoshenko beam element with interdependent interpolation (IIE,
// Friedman & Kosmatka 1993, Comput. Struct. 47:473-481) and a linear St Venant
// torsion element. Nodal DOFs of one bending plane: [w_a, theta_a, w_b, theta_b]
// where theta is the section rotation expressed as a slope (theta = dw/dx for
// Euler-Bernoulli). The IIE shape functions solve the static Timoshenko
// equations exactly, so the stiffness is exact and one element reproduces the
// static deflection of a loaded span.

#include <Eigen/Core>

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

// The same for the linear torsion element (a point torque T at a): g = a b / (G J L),
// dg_da = (b - a) / (G J L), rate = (b - a) / (2 G J L).
struct TorsionBubble {
  double g = 0.0, dg_da = 0.0, rate = 0.0;
};
TorsionBubble torsion_bubble(double gj, double length, double a);

// St Venant torsion, linear interpolation: K = G J / L [1 -1; -1 1],
// M = rho I_p L / 6 [2 1; 1 2].
Eigen::Matrix2d torsion_stiffness(double gj, double length);
Eigen::Matrix2d torsion_mass(double rho_ip, double length);

}  // namespace railflex::model
