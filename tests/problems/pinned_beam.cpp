#include "pinned_beam.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>

#include "model/track/timoshenko_element.hpp"

namespace railflex::testing {

namespace {
constexpr double kLength = 1.0, kEi = 1.0, kRhoA = 1.0;  // units chosen: w1 = pi^2
constexpr double kPi = std::numbers::pi;
}  // namespace

PinnedBeam::PinnedBeam(int elements, double a3) : n_(elements), a3_(a3) {
  // Node i: DOFs (w_i, theta_i); w_0 = w_n = 0 (pinned) are removed.
  const int nodes = n_ + 1;
  std::vector<int> free(static_cast<std::size_t>(2 * nodes), -1);
  int next = 0;
  for (int i = 0; i < nodes; ++i) {
    if (i > 0 && i < n_) free[static_cast<std::size_t>(2 * i)] = next++;
    free[static_cast<std::size_t>(2 * i + 1)] = next++;
  }
  m_ = static_cast<std::size_t>(next);
  k_.assign(m_ * m_, 0.0), mass_.assign(m_ * m_, 0.0);
  const double le = kLength / n_;
  model::BeamPlane p;
  p.ei = kEi, p.kga = std::numeric_limits<double>::infinity(), p.rho_a = kRhoA, p.rho_i = 0.0;
  const Eigen::Matrix4d ke = model::timoshenko_stiffness(p, le);
  const Eigen::Matrix4d me = model::timoshenko_mass(p, le);
  for (int e = 0; e < n_; ++e) {
    const int d[4] = {
        free[static_cast<std::size_t>(2 * e)], free[static_cast<std::size_t>(2 * e + 1)],
        free[static_cast<std::size_t>(2 * e + 2)], free[static_cast<std::size_t>(2 * e + 3)]};
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (d[a] >= 0 && d[b] >= 0) {
          k_[static_cast<std::size_t>(d[a]) * m_ + static_cast<std::size_t>(d[b])] += ke(a, b);
          mass_[static_cast<std::size_t>(d[a]) * m_ + static_cast<std::size_t>(d[b])] += me(a, b);
        }
  }
  dof_ = free;
  // Initial state: nodal values and slopes of w0.
  q0_.assign(m_, 0.0);
  for (int i = 0; i < nodes; ++i) {
    const double x = i * le, kx = kPi / kLength;
    const double w = std::sin(kx * x) + a3_ * std::sin(3 * kx * x);
    const double s = kx * std::cos(kx * x) + a3_ * 3 * kx * std::cos(3 * kx * x);
    if (free[static_cast<std::size_t>(2 * i)] >= 0)
      q0_[static_cast<std::size_t>(free[static_cast<std::size_t>(2 * i)])] = w;
    q0_[static_cast<std::size_t>(free[static_cast<std::size_t>(2 * i + 1)])] = s;
  }
  // Dense pattern (small problem).
  std::vector<std::pair<model::Index, model::Index>> e;
  const auto n = static_cast<model::Index>(2 * m_);
  for (model::Index j = 0; j < n; ++j)
    for (model::Index i = 0; i < n; ++i) e.emplace_back(i, j);
  pattern_ = model::SparsityPattern::from_entries(n, n, std::move(e));
}

double PinnedBeam::exact(double t) const {
  const double kx = kPi / kLength, x = 0.25 * kLength;
  const double w1 = kx * kx * std::sqrt(kEi / kRhoA), w3 = 9 * w1;
  return std::sin(kx * x) * std::cos(w1 * t) + a3_ * std::sin(3 * kx * x) * std::cos(w3 * t);
}

bool PinnedBeam::do_residual(double, std::span<const double> y, std::span<const double> yp,
                             std::span<double> res) {
  for (std::size_t i = 0; i < m_; ++i) res[i] = yp[i] - y[m_ + i];
  for (std::size_t i = 0; i < m_; ++i) {
    double r = 0.0;
    for (std::size_t j = 0; j < m_; ++j)
      r += mass_[i * m_ + j] * yp[m_ + j] + k_[i * m_ + j] * y[j];
    res[m_ + i] = r;
  }
  return true;
}

bool PinnedBeam::do_jacobian(double, std::span<const double>, std::span<const double>, double cj,
                             std::span<double> values) {
  // Dense column-major: column j, row i at j * n + i.
  const std::size_t n = 2 * m_;
  std::fill(values.begin(), values.end(), 0.0);
  auto at = [&](std::size_t i, std::size_t j) -> double& { return values[j * n + i]; };
  for (std::size_t i = 0; i < m_; ++i) at(i, i) = cj, at(i, m_ + i) = -1.0;
  for (std::size_t i = 0; i < m_; ++i)
    for (std::size_t j = 0; j < m_; ++j) {
      at(m_ + i, j) = k_[i * m_ + j];
      at(m_ + i, m_ + j) = cj * mass_[i * m_ + j];
    }
  return true;
}

void PinnedBeam::do_variable_kinds(std::span<model::VariableKind> kinds) const {
  std::fill(kinds.begin(), kinds.end(), model::VariableKind::Differential);
}

void PinnedBeam::do_initial_guess(std::span<double> y0, std::span<double> yp0) {
  // Consistent: q' = v = 0, v' = -M^-1 K q0 (the rotational DOFs' accelerations are large,
  // ~1e6 for small elements, which IDACalcIC's scaling does not take well).
  std::fill(y0.begin(), y0.end(), 0.0);
  std::fill(yp0.begin(), yp0.end(), 0.0);
  std::copy(q0_.begin(), q0_.end(), y0.begin());
  const auto m = static_cast<Eigen::Index>(m_);
  const Eigen::Map<const Eigen::MatrixXd> mm(mass_.data(), m, m), kk(k_.data(), m, m);
  const Eigen::Map<const Eigen::VectorXd> q(q0_.data(), m);
  const Eigen::VectorXd a = mm.ldlt().solve(-(kk * q));
  for (Eigen::Index i = 0; i < m; ++i) yp0[m_ + static_cast<std::size_t>(i)] = a(i);
}

void PinnedBeam::do_outputs(double, std::span<const double> y, std::span<const double>,
                            std::span<double> out) const {
  // Hermite interpolation inside the element holding x = L / 4.
  const double le = kLength / n_, x = 0.25 * kLength;
  const int e = std::min(static_cast<int>(x / le), n_ - 1);
  const double xi = (x - e * le) / le;
  Eigen::Vector4d nw, nt;
  model::timoshenko_shape(0.0, le, xi, nw, nt);
  double w = 0.0;
  for (int a = 0; a < 4; ++a) {
    const int d = dof_[static_cast<std::size_t>(2 * e + a)];
    if (d >= 0) w += nw(a) * y[static_cast<std::size_t>(d)];
  }
  out[0] = w;
}

}  // namespace railflex::testing
