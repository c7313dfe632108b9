// Forward sensitivities with IDAS (solvers/ida_sensitivity.hpp) against the closed-form
// sensitivities of a damped oscillator with an algebraic output variable.
#include "solvers/ida_sensitivity.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "model/dae/dae_system.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;

namespace {

// m x'' + c x' + k x = 0 as y = [x, v, z]: F = [x' - v; m v' + c v + k x; z - k x] (z: the spring
// force, algebraic), x(0) = 1, v(0) = 0; parameter theta = (k, c).
class Oscillator final : public model::DaeSystem, public model::ParametricDae {
 public:
  Oscillator(double k, double c) : k_(k), c_(c), pattern_(model::SparsityPattern::dense(3, 3)) {}
  std::size_t size() const override { return 3; }
  const model::SparsityPattern& jacobian_pattern() const override { return pattern_; }
  bool has_jacobian() const override { return true; }
  DaeSystem& system() override { return *this; }
  std::size_t num_parameters() const override { return 2; }
  double parameter_scale(std::size_t j) const override { return j == 0 ? k_ : c_; }
  bool parameter_residual(std::size_t j, double, std::span<const double> y, std::span<const double>,
                          std::span<const double>, std::span<double> out) override {
    out[0] = 0.0;
    out[1] = j == 0 ? y[0] : y[1];
    out[2] = j == 0 ? -y[0] : 0.0;
    return true;
  }
  void initial_sensitivity(std::size_t j, std::span<double> s, std::span<double> sp) override {
    std::fill(s.begin(), s.end(), 0.0);
    std::fill(sp.begin(), sp.end(), 0.0);
    if (j == 0) s[2] = 1.0;  // z0 = k x0
  }

 protected:
  bool do_residual(double, std::span<const double> y, std::span<const double> yp,
                   std::span<double> r) override {
    r[0] = yp[0] - y[1];
    r[1] = yp[1] + c_ * y[1] + k_ * y[0];
    r[2] = y[2] - k_ * y[0];
    return true;
  }
  // Dense column-major J = dF/dy + cj dF/dy'.
  bool do_jacobian(double, std::span<const double>, std::span<const double>, double cj,
                   std::span<double> v) override {
    const double j[3][3] = {{cj, -1.0, 0.0}, {k_, cj + c_, 0.0}, {-k_, 0.0, 1.0}};  // [row][col]
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) v[static_cast<std::size_t>(3 * c + r)] = j[r][c];
    return true;
  }
  void do_variable_kinds(std::span<model::VariableKind> k) const override {
    k[0] = k[1] = model::VariableKind::Differential;
    k[2] = model::VariableKind::Algebraic;
  }
  void do_initial_guess(std::span<double> y0, std::span<double> yp0) override {
    y0[0] = 1.0, y0[1] = 0.0, y0[2] = k_;
    yp0[0] = 0.0, yp0[1] = -k_, yp0[2] = 0.0;
  }

 private:
  double k_, c_;
  model::SparsityPattern pattern_;
};

// x(t; k, c) of the underdamped oscillator (m = 1), x0 = 1, v0 = 0.
double x_exact(double t, double k, double c) {
  const double a = c / 2, wd = std::sqrt(k - a * a);
  return std::exp(-a * t) * (std::cos(wd * t) + a / wd * std::sin(wd * t));
}

}  // namespace

TEST_CASE("IDAS forward sensitivities of a damped oscillator match the closed form") {
  const double k = 400.0, c = 2.0;
  Oscillator dae(k, c);
  solvers::IntegratorOptions o;
  const double rtol = GENERATE(1e-9, 1e-7);
  o.rtol = rtol;
  o.atol = 1e-3 * rtol;
  INFO("rtol " << rtol);
  solvers::SensitivityRequest r;
  r.t_end = 1.0;
  for (int i = 1; i <= 10; ++i) r.output_times.push_back(0.1 * i);
  double worst_k = 0.0, worst_c = 0.0, worst_z = 0.0;
  r.observer = [&](double t, std::span<const double> y, std::span<const double>,
                   std::span<const std::span<const double>> s,
                   std::span<const std::span<const double>>) {
    // Reference derivatives: central differences of the closed form, step 1e-4 relative
    // (truncation ~1e-8 relative, far below the tolerance below).
    const double hk = 1e-4 * k, hc = 1e-4 * c;
    const double dxdk = (x_exact(t, k + hk, c) - x_exact(t, k - hk, c)) / (2 * hk);
    const double dxdc = (x_exact(t, k, c + hc) - x_exact(t, k, c - hc)) / (2 * hc);
    worst_k = std::max(worst_k, std::abs(s[0][0] - dxdk));
    worst_c = std::max(worst_c, std::abs(s[1][0] - dxdc));
    // z = k x: dz/dk = x + k dx/dk (the algebraic sensitivity).
    worst_z = std::max(worst_z, std::abs(s[0][2] - (y[0] + k * dxdk)));
    return true;
  };
  solvers::solve_with_sensitivities(dae, r, o);
  INFO("max errors: dx/dk " << worst_k << ", dx/dc " << worst_c << ", dz/dk " << worst_z);
  // |dx/dk| ~ t / (2 sqrt(k)) = 0.025 at t = 1 and |dx/dc| ~ t / 2 = 0.5: global errors of a
  // few hundred rtol of them (measured at 1e-9: 1.2e-9, 4.5e-9 and 4.7e-7 of dz/dk ~ 10); 1e3
  // rtol relative bounds.
  CHECK(worst_k < 1e3 * rtol * 0.025);
  CHECK(worst_c < 1e3 * rtol * 0.5);
  CHECK(worst_z < 1e3 * rtol * 0.025 * k);
}
