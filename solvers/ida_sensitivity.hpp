#pragma once
// Forward sensitivities with IDAS (Hindmarsh et al., ACM TOMS 31 (2005) 363; Serban &
// Hindmarsh, "CVODES: the sensitivity-enabled ODE solver in SUNDIALS", 2005, for the method):
// the DAE of a model::ParametricDae and its sensitivity equations
//
//   F_y s_j + F_y' s_j' + F_theta_j = 0
//
// in one run: the same BDF steps, the staggered corrector (IDA_STAGGERED: the state's Newton
// iteration converges first, then the sensitivities' with the same iteration matrix) and the
// sensitivities in the local error test (IDASetSensErrCon, tolerances IDASensEEtolerances: the
// state's, scaled by the parameter's magnitude). The sensitivity residual is
//   F_y s_j + F_y' s_j' + F_theta_j = J(0) s_j + (J(1) - J(0)) s_j' + F_theta_j
// with the model's analytic iteration matrix J(cj) = F_y + cj F_y' (linear in cj): J(0) once per
// step (the staggered corrector holds the state while it solves for the sensitivities), F_y' once
// per pattern when the model declares it constant (ParametricDae::constant_derivative_jacobian),
// F_theta_j from the model. A model without an analytic Jacobian is refused
// (SensitivityUnavailable): central directional differences of the residual with IDAS's
// increment (one tolerance unit) were tried and left the sensitivities' corrector failing on a
// DAE with an algebraic unknown (their round-off, ~eps / rtol, against the sensitivities' own
// tolerances).
//
// Events: a root that fires (a contact switch, a window shift of the moving track) would need
// the sensitivities' jump conditions; this integrator does not carry them: it stops with
// SensitivityUnavailable, and the caller falls back to central differences
// (docs/identification.md).

#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

#include "model/dae/parametric_dae.hpp"
#include "solvers/integrator.hpp"

namespace railflex::solvers {

struct SensitivityUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Called at every requested output time with the state and the sensitivities s_j, s_j' (one
// span per parameter); false stops the solve.
using SensitivityObserver = std::function<bool(
    double t, std::span<const double> y, std::span<const double> yp,
    std::span<const std::span<const double>> s, std::span<const std::span<const double>> sp)>;

struct SensitivityRequest {
  double t_end = 0.0;
  std::vector<double> output_times;  // increasing, within (t0, t_end]
  SensitivityObserver observer;
};

// Options as IdaIntegrator's; throws SensitivityUnavailable at an event, IntegrationError on a
// failure.
SolveResult solve_with_sensitivities(model::ParametricDae& dae, const SensitivityRequest& request,
                                     const IntegratorOptions& options);

}  // namespace railflex::solvers
