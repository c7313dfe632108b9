#pragma once
// Free vibration of a simply supported Euler-Bernoulli beam, discretised by n Hermite-cubic
// elements, as y = [q, v], F = [q' - v; M v' + K q]: a problem with a known solution for the
// discretisation ladder of the reference-solution driver. Released from rest in
// w0(x) = sin(pi x / L) + a3 sin(3 pi x / L); the exact motion is the modal superposition
//   w(x, t) = sin(pi x / L) cos(w1 t) + a3 sin(3 pi x / L) cos(w3 t),
//   w_k = (k pi / L)^2 sqrt(E I / (rho A))
// (Blevins, Formulas for Natural Frequency and Mode Shape, 1979, Table 8-1, pinned-pinned).
// The FE initial state interpolates w0 and its slope at the nodes; output: the deflection at
// x = L / 4 (not a node of symmetry, so both modes show).

#include <vector>

#include "model/dae/dae_system.hpp"

namespace railflex::testing {

class PinnedBeam final : public model::DaeSystem {
 public:
  // n elements (even, so that L / 4 lies inside an element for n >= 2... any n works).
  explicit PinnedBeam(int elements, double a3 = 0.3);
  std::size_t size() const override { return 2 * m_; }
  const model::SparsityPattern& jacobian_pattern() const override { return pattern_; }
  bool has_jacobian() const override { return true; }
  std::size_t second_order_positions() const override { return m_; }
  std::vector<std::string> output_names() const override { return {"w_quarter [m]"}; }
  // The exact deflection at L / 4.
  double exact(double t) const;

 protected:
  bool do_residual(double t, std::span<const double> y, std::span<const double> yp,
                   std::span<double> res) override;
  bool do_jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                   std::span<double> values) override;
  void do_variable_kinds(std::span<model::VariableKind> kinds) const override;
  void do_initial_guess(std::span<double> y0, std::span<double> yp0) override;
  void do_outputs(double t, std::span<const double> y, std::span<const double> yp,
                  std::span<double> out) const override;

 private:
  int n_;
  std::size_t m_ = 0;  // free DOFs (w at the interior nodes, slopes at all nodes)
  double a3_;
  std::vector<double> k_, mass_;  // dense m x m (small)
  std::vector<int> dof_;          // element-local DOF -> free index or -1
  model::SparsityPattern pattern_;
  std::vector<double> q0_;
};

}  // namespace railflex::testing
