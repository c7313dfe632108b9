#pragma once
// Weighted least-squares fit of model parameters, with Ceres (Levenberg–Marquardt) and
// first-order uncertainties:
//
//   min_theta  1/2 sum_i r_i(theta)^2  (+ 1/2 sum_j ((u_j - u_prior,j) / s_j)^2, priors)
//
// r(theta): the weighted residuals of a ResidualModel, e.g. (y_k(t_i; theta) - m_k,i) / sigma_k
// for time series (Observation + Simulator below) or log-spectra of simulated against measured
// channels (identification/residuals.hpp). The optimiser works on scaled variables u:
// u = ln(theta / theta_0) for a positive parameter (log_scale), else u = (theta - theta_0) /
// |theta_0|, so that one step size suits every parameter. The Jacobian dr/du comes from the
// model's forward sensitivities where it offers them, else from central differences in u (two
// evaluations per parameter, run in parallel on FitOptions::jobs threads; the result does not
// depend on the number of threads).
//
// Uncertainty: with J the Jacobian of the weighted residuals at the optimum (priors included),
// cov(u) = (J^T J)^-1 (Gauss–Newton approximation of the inverse Fisher information for
// Gaussian noise of the given sigma; Bard, Nonlinear Parameter Estimation, 1974, ch. 7),
// cov(theta) = D cov(u) D with D = d theta / d u. When the sigmas are only a scale,
// `std_error_scaled` multiplies by sqrt(chi^2 / (m - p)) (reduced chi-square). The singular
// values of J name the poorly determined parameter combinations (FitResult::identifiability).
//
// A failed evaluation (an exception or `false`) makes Ceres reject the step and shrink its
// trust region; failures are counted by kind (failure_kind()) with the first message of each.

#include <Eigen/Dense>
#include <exception>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace railflex::identification {

struct FitParameter {
  std::string name;  // e.g. "track.pad.kz"
  double initial = 0.0;
  double lower = -1e300, upper = 1e300;  // bounds on theta
  bool log_scale = true;                 // needs initial, lower > 0
  // Optional Gaussian prior on the scaled variable u: an extra residual (u - u(prior_mean)) /
  // prior_sigma, prior_sigma in u units (log scale: the standard deviation of ln theta, 0.3 =
  // 30 %; linear: of theta / |initial|).
  std::optional<double> prior_mean;
  double prior_sigma = 0.0;
};

// The weighted residuals of a fit as a function of the parameters (in FitParameter order).
class ResidualModel {
 public:
  virtual ~ResidualModel() = default;
  virtual std::size_t size() const = 0;
  // r(theta) into r (length size()). Throws what went wrong (failure_kind()); a NaN in r counts
  // as a failure ("non_finite").
  virtual void residuals(std::span<const double> theta, std::span<double> r) const = 0;
  // Whether residuals() may run concurrently on several threads (central differences in
  // parallel).
  virtual bool thread_safe() const { return false; }
  // r and dr/dtheta (row-major size() x p) from one evaluation (e.g. forward sensitivities).
  // false: not available at theta (the fit falls back to central differences); throws like
  // residuals().
  virtual bool residuals_and_jacobian(std::span<const double> /*theta*/, std::span<double> /*r*/,
                                      std::span<double> /*drdtheta*/) const {
    return false;
  }
};

struct Observation {
  std::string channel;
  std::vector<double> times;   // s, increasing
  std::vector<double> values;  // measured samples at `times`
  double sigma = 1.0;          // noise standard deviation, in the channel's unit
};

// predicted[k][i]: channel of observation k at observation k's times[i], for parameter
// values theta (in FitParameter order). false or an exception: the simulation failed (an
// exception says why: failure_kind()).
using Simulator =
    std::function<bool(std::span<const double> theta, std::vector<std::vector<double>>& predicted)>;

// One line of the fit's progress (after every iteration).
struct FitProgress {
  int iteration = 0;
  double cost = 0.0;
  long evaluations = 0;     // residual evaluations so far (each one run per experiment)
  double step_sigma = 0.0;  // largest Gauss–Newton step / standard error (NaN: unknown)
  double elapsed_s = 0.0;
  double eta_s = 0.0;  // estimated seconds to convergence (NaN: unknown)
  bool step_successful = false;
};

// Stopping: the fit has converged when the Gauss–Newton step from the current point is below
// step_tolerance_sigma standard errors in every parameter (further iterations would move the
// estimate by less than that fraction of its uncertainty), when a step is rejected although the
// Gauss–Newton step is below 10 step_tolerance_sigma or its cost change missed the quadratic
// model's prediction by more than the whole Gauss–Newton step could still gain (the
// simulations' noise in the cost then exceeds the gain left), or when Ceres' own tolerances are
// met.
struct FitOptions {
  int max_iterations = 30;
  double step_tolerance_sigma = 0.02;
  double function_tolerance = 1e-10;  // Ceres: relative cost decrease to stop
  double parameter_tolerance = 1e-8;  // Ceres: relative step in u to stop
  double gradient_tolerance = 1e-12;
  double difference_step = 1e-3;  // central-difference step in u (0.1 % of theta)
  int jobs = 1;                   // threads for the central-difference evaluations
  // Ask the model for its own Jacobian (forward sensitivities) first; after the first time it
  // declines, central differences only.
  bool sensitivities = false;
  // The residuals are weighted by the true noise sigma (the step test and the identifiability
  // use the given-sigma errors), else by a scale only (the chi-square-scaled errors).
  bool sigma_known = true;
  bool covariance = true;
  std::function<void(const FitProgress&)> progress;  // may be empty
};

// Kind of a failed simulation, from the exception it threw: "integration:<flag>"
// (solvers::IntegrationError, e.g. "integration:IDA_CONV_FAIL"), "model" (ModelError: a
// numerical failure inside the model), "input" (InputError: the case rejected the values),
// "other" (any other exception). Without an exception (the simulator returned false):
// "simulator_false".
// EvaluationFailure: a failure of the given kind (e.g. "prediction_size", "non_finite").
std::string failure_kind(std::exception_ptr error);

struct EvaluationFailure : std::runtime_error {
  EvaluationFailure(std::string kind_, const std::string& what)
      : std::runtime_error(what), kind(std::move(kind_)) {}
  std::string kind;
};

// Failed simulations of one kind.
struct FailureKind {
  long count = 0;
  std::string message;  // of the first failure of this kind
};

// Singular values of the scaled Jacobian dr/du at the estimate (priors included) and the
// parameter combination it determines worst.
struct Identifiability {
  std::vector<double> singular_values;  // descending
  double condition_number = 0.0;        // s_max / s_min (inf when s_min = 0)
  std::vector<double> weakest;          // right singular vector of s_min (in u), unit norm
  double weakest_std_error = 0.0;       // 1 / s_min (x sqrt(reduced chi2) if !sigma_known)
  bool poorly_determined = false;       // weakest_std_error > 0.1 or condition > 1e3
  std::string message;                  // names the weakest combination
};

struct CostRecord {
  int iteration = 0;
  double cost = 0.0;
  long evaluations = 0;
  double elapsed_s = 0.0;
  bool step_successful = false;
};

struct FitResult {
  std::vector<std::string> names;
  std::vector<double> initial, estimate;
  std::vector<double> std_error;         // from the given sigmas
  std::vector<double> std_error_scaled;  // x sqrt(reduced chi-square)
  Eigen::MatrixXd correlation;           // p x p (empty if not computed)
  Eigen::MatrixXd covariance_u;          // p x p, of u from the given sigmas (empty if not)
  bool covariance_ok = false;
  double initial_cost = 0.0, final_cost = 0.0;  // 1/2 sum of squared weighted residuals
  double reduced_chi2 = 0.0;                    // 2 final_cost / (m - p)
  long num_residuals = 0;                       // measured residuals (priors excluded)
  long num_prior_residuals = 0;
  int iterations = 0;
  long simulations = 0, failed_simulations = 0;             // residual evaluations
  long jacobian_sensitivity = 0, jacobian_differences = 0;  // Jacobians by each route
  double sensitivity_s = 0.0, plain_s = 0.0;  // wall seconds in each kind of evaluation
  // failed_simulations by kind (failure_kind(); also "prediction_size": the simulator returned
  // the wrong number of samples, "non_finite": a NaN or infinite prediction).
  std::map<std::string, FailureKind> failures;
  std::vector<CostRecord> cost_history;
  Identifiability identifiability;
  Eigen::MatrixXd jacobian_u;     // m_total x p at the estimate (priors last)
  std::vector<double> residuals;  // at the estimate (priors last)
  bool converged = false;
  std::string termination;  // why it stopped
  double wall_s = 0.0;
};

// Throws std::invalid_argument for inconsistent input (no parameters, bad bounds, a log
// parameter that is not positive, a repeated name, a prior with sigma <= 0, fewer residuals
// than parameters, max_iterations < 1, jobs < 1).
FitResult fit(const std::vector<FitParameter>& parameters, const ResidualModel& model,
              const FitOptions& options = {});

// Time series: r = (y_k(t_i; theta) - m_k,i) / sigma_k from a Simulator. Throws
// std::invalid_argument for empty or mismatched observations, sigma <= 0.
FitResult fit(const std::vector<FitParameter>& parameters,
              const std::vector<Observation>& observations, const Simulator& simulate,
              const FitOptions& options = {});

// The solver-error check: the residuals and Jacobian at the estimate from `tight` (the same
// model at tighter integration tolerances) give the Gauss–Newton step that the fit would still
// take, delta u = -(J^T J)^-1 J^T r (priors included). Its size in standard errors bounds the
// bias that the integration error of the fit's simulations leaves in the estimate.
struct SolverCheck {
  bool done = false;
  std::string failure;  // why it could not be done
  double cost = 0.0, cost_tight = 0.0;
  std::vector<double> gradient_tight;  // J^T r in u
  std::vector<double> shift;           // theta units
  std::vector<double> shift_sigma;     // shift / std_error (the reported ones)
  double max_shift_sigma = 0.0;
  double threshold_sigma = 0.1;
  bool warning = false;
};
SolverCheck check_solver_error(const std::vector<FitParameter>& parameters, const FitResult& fit,
                               const ResidualModel& tight, const FitOptions& options,
                               double threshold_sigma = 0.1);

// Runs f(0) .. f(n - 1) on up to `jobs` threads (jobs <= 1: in order on this thread). f must
// not throw.
void parallel_for(int jobs, std::size_t n, const std::function<void(std::size_t)>& f);

}  // namespace railflex::identification
