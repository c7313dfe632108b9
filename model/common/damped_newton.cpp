#include "model/common/damped_newton.hpp"

#include <Eigen/SparseLU>
#include <string>

#include "model/common/errors.hpp"

namespace railflex::model {

DampedNewtonResult damped_newton(NewtonProblem& p, Eigen::VectorXd& x,
                                 const DampedNewtonOptions& o) {
  const int n = p.size();
  Eigen::VectorXd r(n), r1(n), xt(n);
  if (!p.residual(x, r)) throw ModelError("damped Newton: the residual fails at the start");
  Eigen::SparseMatrix<double> jac(n, n);
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  bool analysed = false;
  std::uint64_t analysed_revision = 0;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    if (it > 0 && p.update_discrete_state(x) && !p.residual(x, r))
      throw ModelError("damped Newton: the residual fails after a switch of the discrete state");
    const double r0n = p.norm(r);
    if (!p.jacobian(x, jac)) throw ModelError("damped Newton: the Jacobian fails");
    if (!analysed || analysed_revision != p.structure_revision())
      lu.analyzePattern(jac), analysed = true, analysed_revision = p.structure_revision();
    lu.factorize(jac);
    if (lu.info() != Eigen::Success)
      throw ModelError(
          "damped Newton: the Newton matrix is singular: an unknown that no equation depends on "
          "(a zero column) or a dependent set of equations; a stiffness, support or mass of 0 "
          "leaves a body free (sparse LU: " +
          lu.lastErrorMessage() + ")");
    const Eigen::VectorXd dx = lu.solve(-r);
    double lam = 1.0;
    bool ok = false;
    for (int ls = 0; ls < o.max_halvings && !ok; ++ls, lam *= 0.5) {
      xt = x + lam * dx;
      if (p.residual(xt, r1) && p.norm(r1) < (1 - o.sufficient_decrease * lam) * r0n + 1e-300)
        x = xt, r = r1, ok = true;
    }
    if (!ok) {
      // Stuck (e.g. a point not yet in the discrete state): switch if that helps.
      if (p.update_discrete_state(x) && p.residual(x, r)) continue;
      break;
    }
    if (dx.lpNorm<Eigen::Infinity>() < o.step_tolerance) {
      if (p.update_discrete_state(x)) {
        if (!p.residual(x, r)) throw ModelError("damped Newton: the residual fails after a switch");
        continue;
      }
      ++it;
      break;
    }
  }
  return {it, p.norm(r)};
}

}  // namespace railflex::model
