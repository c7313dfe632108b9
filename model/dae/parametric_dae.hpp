#pragma once
// A DAE F(t, y, y'; theta) = 0 that depends on parameters theta, for forward sensitivities
// s_j = dy/dtheta_j (docs/solvers.md, "Forward sensitivities"; docs/identification.md):
//
//   F_y s_j + F_y' s_j' + F_theta_j = 0,   s_j(t0) = dy0/dtheta_j.
//
// The model offers the DAE at theta (system()), the parameter derivative of its residual at a
// state F_theta_j(t, y, y') and the sensitivity of its start state. How it computes them is its
// own affair: analytically, or (identification/case_sensitivities.cpp) by the difference of the
// residuals of a second system built at theta + h_j e_j at the same (t, y, y'). Nothing here
// knows SUNDIALS: solvers/ida_sensitivity.hpp integrates it with IDAS.

#include <cstddef>
#include <span>

#include "model/dae/dae_system.hpp"

namespace railflex::model {

class ParametricDae {
 public:
  virtual ~ParametricDae() = default;
  // The DAE at theta; the integrator drives it as any DaeSystem (its step_completed(),
  // prepare_jacobian() and handle_event() keep whatever the parameter derivatives need in step).
  virtual DaeSystem& system() = 0;
  virtual std::size_t num_parameters() const = 0;
  // Typical magnitude of theta_j (the sensitivities' error weights scale by it).
  virtual double parameter_scale(std::size_t j) const = 0;
  // F_theta_j(t, y, y') into out (length n); res = F(t, y, y') at theta (given, for differences).
  // Must not allocate. false: recoverable, as DaeSystem::residual().
  virtual bool parameter_residual(std::size_t j, double t, std::span<const double> y,
                                  std::span<const double> yp, std::span<const double> res,
                                  std::span<double> out) = 0;
  // dy0/dtheta_j and dy0'/dtheta_j of the start state (the integrator's consistent-initial-
  // condition step corrects the derivatives and the algebraic components).
  virtual void initial_sensitivity(std::size_t j, std::span<double> s, std::span<double> sp) = 0;
  // dF/dy' does not depend on (t, y, y') (a constant mass matrix): solvers may evaluate it once.
  virtual bool constant_derivative_jacobian() const { return false; }
};

}  // namespace railflex::model
