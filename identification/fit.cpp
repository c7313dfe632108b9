#include "identification/fit.hpp"

#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "model/common/errors.hpp"
#include "solvers/integrator.hpp"

namespace railflex::identification {

std::string failure_kind(std::exception_ptr error) {
  if (!error) return "simulator_false";
  try {
    std::rethrow_exception(error);
  } catch (const EvaluationFailure& e) {
    return e.kind;
  } catch (const solvers::IntegrationError& e) {
    return "integration:" + e.flag();
  } catch (const InputError&) {
    return "input";
  } catch (const ModelError&) {
    return "model";
  } catch (...) {
    return "other";
  }
}

void parallel_for(int jobs, std::size_t n, const std::function<void(std::size_t)>& f) {
  const auto workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), n);
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  pool.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < n; i = next++) f(i);
    });
  for (auto& t : pool) t.join();
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// theta(u) and d theta / d u of the scaled optimisation variable (fit.hpp); validate() ensures
// theta0 > 0 for log scaling and theta0 != 0 otherwise.
struct Scaling {
  double theta0 = 1.0;
  bool log = true;
  double theta(double u) const {
    return log ? theta0 * std::exp(u) : theta0 + std::abs(theta0) * u;
  }
  double dtheta(double u) const { return log ? theta0 * std::exp(u) : std::abs(theta0); }
  double u(double theta) const {
    return log ? std::log(theta / theta0) : (theta - theta0) / std::abs(theta0);
  }
};

std::vector<Scaling> scalings(const std::vector<FitParameter>& parameters) {
  std::vector<Scaling> s;
  for (const auto& p : parameters) s.push_back({p.initial, p.log_scale});
  return s;
}

// The weighted residuals of the model plus the prior rows, as functions of u, with their
// Jacobian (sensitivities or parallel central differences), counts and failures by kind.
class Evaluator {
 public:
  Evaluator(const std::vector<FitParameter>& parameters, const ResidualModel& model,
            const FitOptions& options, FitResult& counts)
      : scaling_(scalings(parameters)),
        model_(model),
        options_(options),
        counts_(counts),
        p_(parameters.size()),
        m_model_(model.size()) {
    for (std::size_t j = 0; j < p_; ++j)
      if (parameters[j].prior_mean) {
        priors_.push_back({j, scaling_[j].u(*parameters[j].prior_mean), parameters[j].prior_sigma});
      }
    m_ = m_model_ + priors_.size();
  }

  std::size_t size() const { return m_; }
  std::size_t model_size() const { return m_model_; }
  std::size_t num_parameters() const { return p_; }
  const std::vector<Scaling>& scaling() const { return scaling_; }

  // r(u) (length size()); false when the evaluation failed (counted).
  bool residuals(const double* u, double* r) {
    if (!last_u_.empty() && std::equal(last_u_.begin(), last_u_.end(), u)) {
      std::copy(last_r_.begin(), last_r_.end(), r);
      return true;
    }
    const auto t0 = Clock::now();
    const bool ok = evaluate(u, std::span<double>(r, m_));
    counts_.plain_s += seconds_since(t0);
    if (ok) remember(u, r);
    return ok;
  }

  // r(u) and J = dr/du (row-major size() x p); false on failure.
  bool jacobian(const double* u, double* r, double* jac) {
    if (!last_ju_.empty() && std::equal(last_ju_.begin(), last_ju_.end(), u)) {
      std::copy(last_jr_.begin(), last_jr_.end(), r);
      std::copy(last_j_.begin(), last_j_.end(), jac);
      return true;
    }
    if (sensitivity_jacobian(u, r, jac) || difference_jacobian(u, r, jac)) {
      last_ju_.assign(u, u + p_);
      last_jr_.assign(r, r + m_);
      last_j_.assign(jac, jac + m_ * p_);
      return true;
    }
    return false;
  }

  // The last Jacobian evaluated (at last_jacobian_u()); empty before the first.
  const std::vector<double>& last_jacobian_u() const { return last_ju_; }
  const std::vector<double>& last_jacobian() const { return last_j_; }
  const std::vector<double>& last_jacobian_r() const { return last_jr_; }

 private:
  struct Prior {
    std::size_t j;
    double mean_u, sigma_u;
  };

  void remember(const double* u, const double* r) {
    last_u_.assign(u, u + p_);
    last_r_.assign(r, r + m_);
  }

  void theta_of(const double* u, std::vector<double>& theta) const {
    theta.resize(p_);
    for (std::size_t j = 0; j < p_; ++j) theta[j] = scaling_[j].theta(u[j]);
  }

  void prior_rows(const double* u, double* r, double* jac) const {
    for (std::size_t k = 0; k < priors_.size(); ++k) {
      const auto& pr = priors_[k];
      r[m_model_ + k] = (u[pr.j] - pr.mean_u) / pr.sigma_u;
      if (!jac) continue;
      double* row = jac + (m_model_ + k) * p_;
      std::fill(row, row + p_, 0.0);
      row[pr.j] = 1.0 / pr.sigma_u;
    }
  }

  // One evaluation of the model at u (thread-safe when the model is): false on failure.
  bool evaluate(const double* u, std::span<double> r) {
    std::vector<double> theta;
    theta_of(u, theta);
    {
      const std::lock_guard lock(mutex_);
      ++counts_.simulations;
    }
    try {
      model_.residuals(theta, r.first(m_model_));
    } catch (const std::exception& e) {
      return failed(failure_kind(std::current_exception()), e.what());
    }
    if (!check_finite(r.first(m_model_), theta)) return false;
    prior_rows(u, r.data(), nullptr);
    return true;
  }

  bool check_finite(std::span<const double> r, const std::vector<double>& theta) {
    for (std::size_t i = 0; i < r.size(); ++i)
      if (!std::isfinite(r[i])) {
        std::string at;
        for (double t : theta) at += fmt::format("{}{:.6g}", at.empty() ? "" : ", ", t);
        return failed("non_finite", fmt::format("residual {} is {} at theta = ({})", i, r[i], at));
      }
    return true;
  }

  bool failed(const std::string& kind, const std::string& message) {
    const std::lock_guard lock(mutex_);
    ++counts_.failed_simulations;
    auto& f = counts_.failures[kind];
    if (f.count++ == 0) f.message = message;
    return false;
  }

  // The model's own Jacobian (forward sensitivities), chained to u.
  bool sensitivity_jacobian(const double* u, double* r, double* jac) {
    if (!options_.sensitivities || sensitivities_off_) return false;
    std::vector<double> theta;
    theta_of(u, theta);
    std::vector<double> dr(m_model_ * p_);
    const auto t0 = Clock::now();
    bool ok = false;
    try {
      ok = model_.residuals_and_jacobian(theta, std::span<double>(r, m_model_), dr);
    } catch (const std::exception& e) {
      ++counts_.simulations;
      counts_.sensitivity_s += seconds_since(t0);
      failed(failure_kind(std::current_exception()), e.what());
      return false;
    }
    if (!ok) {
      sensitivities_off_ = true;  // e.g. events in the run: central differences from now on
      counts_.sensitivity_s += seconds_since(t0);
      return false;
    }
    ++counts_.simulations;
    ++counts_.jacobian_sensitivity;
    counts_.sensitivity_s += seconds_since(t0);
    if (!check_finite(std::span<const double>(r, m_model_), theta) || !check_finite(dr, theta))
      return false;
    for (std::size_t i = 0; i < m_model_; ++i)
      for (std::size_t j = 0; j < p_; ++j)
        jac[i * p_ + j] = dr[i * p_ + j] * scaling_[j].dtheta(u[j]);
    prior_rows(u, r, jac);
    remember(u, r);
    return true;
  }

  // Central differences in u: d r_i / d u_j = (r_i(u + h e_j) - r_i(u - h e_j)) / 2h, the 2p
  // evaluations on up to options.jobs threads (each writes its own buffer: the result does not
  // depend on the order).
  bool difference_jacobian(const double* u, double* r, double* jac) {
    if (!residuals(u, r)) return false;
    const double h = options_.difference_step;
    std::vector<std::vector<double>> side(2 * p_, std::vector<double>(m_));
    std::vector<char> ok(2 * p_, 0);
    const int jobs = model_.thread_safe() ? options_.jobs : 1;
    const auto t0 = Clock::now();
    parallel_for(jobs, 2 * p_, [&](std::size_t k) {
      std::vector<double> up(u, u + p_);
      up[k / 2] += k % 2 == 0 ? h : -h;
      ok[k] = evaluate(up.data(), side[k]) ? 1 : 0;
    });
    counts_.plain_s += seconds_since(t0);
    if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return false;
    ++counts_.jacobian_differences;
    for (std::size_t j = 0; j < p_; ++j)
      for (std::size_t i = 0; i < m_; ++i)
        jac[i * p_ + j] = (side[2 * j][i] - side[2 * j + 1][i]) / (2.0 * h);
    prior_rows(u, r, jac);  // exact rows
    return true;
  }

  std::vector<Scaling> scaling_;
  const ResidualModel& model_;
  const FitOptions& options_;
  FitResult& counts_;
  std::size_t p_, m_model_, m_ = 0;
  std::vector<Prior> priors_;
  bool sensitivities_off_ = false;
  std::mutex mutex_;
  std::vector<double> last_u_, last_r_, last_ju_, last_jr_, last_j_;
};

class CostFunction final : public ceres::CostFunction {
 public:
  explicit CostFunction(Evaluator& e) : e_(e) {
    set_num_residuals(static_cast<int>(e.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(e.num_parameters()));
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (!jacobians || !jacobians[0]) return e_.residuals(parameters[0], residuals);
    return e_.jacobian(parameters[0], residuals, jacobians[0]);
  }

 private:
  Evaluator& e_;
};

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The Gauss–Newton step -(J^T J)^+ J^T r and cov(u) = (J^T J)^+ from a thin SVD of J.
struct GaussNewton {
  Eigen::VectorXd step, singular;
  Eigen::MatrixXd v, cov;
  bool full_rank = false;
};
GaussNewton gauss_newton(const std::vector<double>& jac, const std::vector<double>& r,
                         std::size_t p) {
  const auto m = static_cast<Eigen::Index>(r.size());
  const Eigen::Map<const Matrix> j(jac.data(), m, static_cast<Eigen::Index>(p));
  const Eigen::Map<const Eigen::VectorXd> rv(r.data(), m);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU | Eigen::ComputeThinV);
  GaussNewton g;
  g.singular = svd.singularValues();
  g.v = svd.matrixV();
  const double smax = g.singular.size() ? g.singular(0) : 0.0;
  const double smin = g.singular.size() ? g.singular(g.singular.size() - 1) : 0.0;
  // Ceres' DENSE_SVD covariance criterion: reciprocal condition of J^T J below 1e-14.
  g.full_rank = smin > 0.0 && (smin * smin) / (smax * smax) >= 1e-14;
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(g.singular.size());
  for (Eigen::Index k = 0; k < g.singular.size(); ++k)
    if (g.singular(k) > 0.0 && g.singular(k) >= 1e-7 * smax) inv(k) = 1.0 / g.singular(k);
  g.step = -(g.v * inv.asDiagonal() * svd.matrixU().transpose() * rv);
  g.cov = g.v * inv.array().square().matrix().asDiagonal() * g.v.transpose();
  return g;
}

// The largest |step_j| / sigma_j, sigma_j from cov(u) (x sqrt(chi2) when sigma is a scale).
double step_in_sigma(const GaussNewton& g, double chi2_scale) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < g.step.size(); ++j) {
    const double s = std::sqrt(g.cov(j, j)) * chi2_scale;
    if (!(s > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    worst = std::max(worst, std::abs(g.step(j)) / s);
  }
  return worst;
}

double reduced_chi2_of(const std::vector<double>& r, std::size_t m_model, std::size_t p) {
  double s = 0.0;
  for (std::size_t i = 0; i < m_model; ++i) s += r[i] * r[i];
  return s / static_cast<double>(m_model - std::min(m_model - 1, p));
}

// Progress, cost history and the step-size stopping rule after every iteration.
class Monitor final : public ceres::IterationCallback {
 public:
  Monitor(Evaluator& e, const double* u, const FitOptions& o, FitResult& result,
          Clock::time_point t0)
      : e_(e), u_(u), o_(o), result_(result), t0_(t0) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double elapsed = seconds_since(t0_);
    result_.cost_history.push_back(
        {s.iteration, s.cost, result_.simulations, elapsed, s.step_is_successful});
    double step_sigma = std::numeric_limits<double>::quiet_NaN();
    const auto& ju = e_.last_jacobian_u();
    const std::size_t p = e_.num_parameters();
    if (!ju.empty() && std::equal(ju.begin(), ju.end(), u_)) {
      const auto g = gauss_newton(e_.last_jacobian(), e_.last_jacobian_r(), p);
      const double scale =
          o_.sigma_known ? 1.0
                         : std::sqrt(reduced_chi2_of(e_.last_jacobian_r(), e_.model_size(), p));
      if (g.full_rank) step_sigma = step_in_sigma(g, scale);
    }
    const double eta = estimate_eta(s.iteration, step_sigma, elapsed);
    if (o_.progress)
      o_.progress({s.iteration, s.cost, result_.simulations, step_sigma, elapsed, eta,
                   s.step_is_successful});
    const bool converged = std::isfinite(step_sigma) && step_sigma < o_.step_tolerance_sigma;
    // A rejected step when the quadratic model expected to gain only 1/2 (10 tol)^2 of cost,
    // or when the step's cost change missed the model's prediction by more than the whole
    // Gauss-Newton step could still gain (1/2 step^2 in cost units, with the chi-square scale
    // when sigma is unknown): the simulations' noise in the cost exceeds what is left to gain.
    bool noise_limited = false;
    if (s.iteration > 0 && !s.step_is_successful && std::isfinite(step_sigma)) {
      const double chi2_scale =
          o_.sigma_known ? 1.0 : reduced_chi2_of(e_.last_jacobian_r(), e_.model_size(), p);
      const double gain_left = 0.5 * step_sigma * step_sigma * chi2_scale;
      const double predicted =
          s.relative_decrease != 0.0 ? s.cost_change / s.relative_decrease : 0.0;
      const double miss = std::abs(s.cost_change - predicted);
      // (A step whose simulation failed has the cost DBL_MAX: its change says nothing of noise.)
      const bool evaluated = std::abs(s.cost_change) < 0.5 * std::numeric_limits<double>::max();
      noise_limited = step_sigma < 10.0 * o_.step_tolerance_sigma ||
                      (evaluated && std::isfinite(miss) && miss > gain_left);
    }
    if (converged || noise_limited) {
      converged_ = true;
      noise_limited_ = !converged;
      final_step_sigma_ = step_sigma;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool converged() const { return converged_; }
  bool noise_limited() const { return noise_limited_; }
  double final_step_sigma() const { return final_step_sigma_; }

 private:
  // Remaining time: the Gauss–Newton step shrinks by the ratio of the last two steps per
  // iteration; iterations needed to reach the tolerance times the mean iteration time.
  double estimate_eta(int iteration, double step_sigma, double elapsed) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (iteration == 0 || !std::isfinite(step_sigma)) {
      last_step_sigma_ = step_sigma;
      return nan;
    }
    if (step_sigma == last_step_sigma_ && std::isfinite(last_eta_)) {
      // A rejected step (the same point): the last estimate less the time since.
      last_eta_ = std::max(0.0, last_eta_ - (elapsed - last_elapsed_));
      last_elapsed_ = elapsed;
      return last_eta_;
    }
    const double per_iteration = elapsed / iteration;
    double remaining = o_.max_iterations - iteration;
    if (step_sigma < o_.step_tolerance_sigma) {
      remaining = 0;
    } else if (std::isfinite(last_step_sigma_) && step_sigma < last_step_sigma_) {
      const double rate = step_sigma / last_step_sigma_;
      const double need = std::log(o_.step_tolerance_sigma / step_sigma) / std::log(rate);
      remaining = std::min(remaining, std::ceil(std::max(need, 1.0)));
    }
    last_step_sigma_ = step_sigma;
    last_eta_ = remaining * per_iteration;
    last_elapsed_ = elapsed;
    return last_eta_;
  }

  Evaluator& e_;
  const double* u_;
  const FitOptions& o_;
  FitResult& result_;
  Clock::time_point t0_;
  bool converged_ = false, noise_limited_ = false;
  double final_step_sigma_ = 0.0;
  double last_step_sigma_ = std::numeric_limits<double>::quiet_NaN();
  double last_eta_ = std::numeric_limits<double>::quiet_NaN(), last_elapsed_ = 0.0;
};

void validate(const std::vector<FitParameter>& parameters, std::size_t num_residuals,
              const FitOptions& options) {
  if (parameters.empty()) throw std::invalid_argument("fit: no parameters to fit");
  std::set<std::string> names;
  for (const auto& p : parameters) {
    if (!names.insert(p.name).second)
      throw std::invalid_argument(fmt::format("fit: parameter {} is given twice", p.name));
    if (!(p.lower <= p.initial && p.initial <= p.upper))
      throw std::invalid_argument(
          fmt::format("fit: parameter {}: initial value {} outside its bounds [{}, {}]", p.name,
                      p.initial, p.lower, p.upper));
    if (p.log_scale && !(p.initial > 0.0 && p.lower >= 0.0))
      throw std::invalid_argument(fmt::format(
          "fit: parameter {}: log scaling needs a positive initial value and lower bound >= 0 "
          "(got {} and {})",
          p.name, p.initial, p.lower));
    if (!p.log_scale && p.initial == 0.0)
      throw std::invalid_argument(
          fmt::format("fit: parameter {}: linear scaling needs a non-zero initial value", p.name));
    if (p.prior_mean && (!(p.prior_sigma > 0.0) || !std::isfinite(p.prior_sigma) ||
                         (p.log_scale && !(*p.prior_mean > 0.0))))
      throw std::invalid_argument(fmt::format(
          "fit: parameter {}: a prior needs sigma > 0 (and a positive mean for a log-scaled "
          "parameter)",
          p.name));
  }
  if (num_residuals <= parameters.size())
    throw std::invalid_argument(
        fmt::format("fit: {} residuals for {} parameters: need more residuals than parameters",
                    num_residuals, parameters.size()));
  if (options.max_iterations < 1)
    throw std::invalid_argument(
        fmt::format("fit: max_iterations = {} must be >= 1", options.max_iterations));
  if (options.jobs < 1)
    throw std::invalid_argument(fmt::format("fit: jobs = {} must be >= 1", options.jobs));
}

// Singular values, condition number and the weakest combination, named.
Identifiability identifiability(const GaussNewton& g, const std::vector<FitParameter>& parameters,
                                double chi2_scale) {
  Identifiability id;
  const auto p = static_cast<Eigen::Index>(parameters.size());
  for (Eigen::Index k = 0; k < g.singular.size(); ++k) id.singular_values.push_back(g.singular(k));
  if (g.singular.size() == 0) return id;
  const double smax = g.singular(0), smin = g.singular(g.singular.size() - 1);
  id.condition_number = smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity();
  id.weakest_std_error = smin > 0.0 ? chi2_scale / smin : std::numeric_limits<double>::infinity();
  Eigen::VectorXd w = g.v.col(g.v.cols() - 1);
  // Sign convention: the largest component positive.
  Eigen::Index big = 0;
  w.cwiseAbs().maxCoeff(&big);
  if (w(big) < 0) w = -w;
  std::string combo;
  for (Eigen::Index j = 0; j < p; ++j) {
    id.weakest.push_back(w(j));
    if (std::abs(w(j)) < 0.05) continue;
    const auto& par = parameters[static_cast<std::size_t>(j)];
    const std::string var = par.log_scale
                                ? "ln(" + par.name + ")"
                                : fmt::format("{}/{:.3g}", par.name, std::abs(par.initial));
    combo += fmt::format("{}{:.2f} {}", combo.empty() ? "" : (w(j) < 0 ? " - " : " + "),
                         combo.empty() ? w(j) : std::abs(w(j)), var);
  }
  id.poorly_determined = id.weakest_std_error > 0.1 || id.condition_number > 1e3;
  id.message = fmt::format(
      "{}: the combination {} has a standard error of {:.3g} ({}; condition number {:.3g})",
      id.poorly_determined ? "poorly determined" : "well determined", combo, id.weakest_std_error,
      parameters.size() == 1 ? "one parameter"
                             : "the smallest singular value of the scaled Jacobian",
      id.condition_number);
  return id;
}

}  // namespace

FitResult fit(const std::vector<FitParameter>& parameters, const ResidualModel& model,
              const FitOptions& options) {
  validate(parameters, model.size(), options);
  const auto wall0 = Clock::now();
  const std::size_t p = parameters.size();
  FitResult result;
  Evaluator eval(parameters, model, options, result);
  const auto& scaling = eval.scaling();
  std::vector<double> u(p, 0.0);
  // Ceres takes ownership of the cost function (default Problem options).
  ceres::Problem problem;
  problem.AddResidualBlock(new CostFunction(eval), nullptr, u.data());
  for (std::size_t j = 0; j < p; ++j) {
    const auto& par = parameters[j];
    const auto jj = static_cast<int>(j);
    if (par.log_scale) {
      if (par.lower > 0.0) problem.SetParameterLowerBound(u.data(), jj, scaling[j].u(par.lower));
    } else if (par.lower > -1e300) {
      problem.SetParameterLowerBound(u.data(), jj, scaling[j].u(par.lower));
    }
    if (par.upper < 1e300) problem.SetParameterUpperBound(u.data(), jj, scaling[j].u(par.upper));
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.num_threads = 1;  // deterministic
  so.logging_type = ceres::SILENT;
  so.update_state_every_iteration = true;  // the monitor reads u
  // No projected line search with bounds (Ceres >= 2.1 does one when this is > 0): each of its
  // points would cost a Jacobian, i.e. 2p + 1 simulations.
  so.max_num_line_search_step_size_iterations = 0;
  Monitor monitor(eval, u.data(), options, result, wall0);
  so.callbacks.push_back(&monitor);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  result.names.reserve(p);
  for (const auto& par : parameters) result.names.push_back(par.name);
  for (std::size_t j = 0; j < p; ++j) {
    result.initial.push_back(parameters[j].initial);
    result.estimate.push_back(scaling[j].theta(u[j]));
  }
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.num_residuals = static_cast<long>(eval.model_size());
  result.num_prior_residuals = static_cast<long>(eval.size() - eval.model_size());
  result.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  if (monitor.converged()) {
    result.converged = true;
    result.termination = fmt::format(
        "converged: the Gauss-Newton step is {:.2g} standard errors (tolerance {:.2g}){}",
        monitor.final_step_sigma(), options.step_tolerance_sigma,
        monitor.noise_limited()
            ? "; a step was rejected: the simulations' noise in the cost exceeds the gain left"
            : "");
  } else {
    result.converged = summary.termination_type == ceres::CONVERGENCE;
    result.termination = summary.message;
  }

  result.std_error.assign(p, std::nan(""));
  result.std_error_scaled.assign(p, std::nan(""));
  if (options.covariance && summary.IsSolutionUsable()) {
    std::vector<double> r(eval.size()), jac(eval.size() * p);
    if (eval.jacobian(u.data(), r.data(), jac.data())) {
      const auto g = gauss_newton(jac, r, p);
      result.jacobian_u = Eigen::Map<const Matrix>(jac.data(), static_cast<Eigen::Index>(r.size()),
                                                   static_cast<Eigen::Index>(p));
      result.residuals = r;
      double model_cost = 0.0;
      for (std::size_t i = 0; i < eval.model_size(); ++i) model_cost += 0.5 * r[i] * r[i];
      const long dof = result.num_residuals - static_cast<long>(p);
      result.reduced_chi2 = 2.0 * model_cost / static_cast<double>(std::max(dof, 1L));
      const double chi = std::sqrt(result.reduced_chi2);
      result.identifiability = identifiability(g, parameters, options.sigma_known ? 1.0 : chi);
      if (g.full_rank) {
        result.covariance_u = g.cov;
        result.correlation.resize(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
        for (std::size_t i = 0; i < p; ++i) {
          const auto ii = static_cast<Eigen::Index>(i);
          const double d = scaling[i].dtheta(u[i]);
          result.std_error[i] = std::abs(d) * std::sqrt(g.cov(ii, ii));
          result.std_error_scaled[i] = result.std_error[i] * chi;
          for (std::size_t k = 0; k < p; ++k) {
            const auto kk = static_cast<Eigen::Index>(k);
            result.correlation(ii, kk) = g.cov(ii, kk) / std::sqrt(g.cov(ii, ii) * g.cov(kk, kk));
          }
        }
        result.covariance_ok = true;
      }
    }
  }
  if (result.residuals.empty()) {
    const long dof = result.num_residuals - static_cast<long>(p);
    result.reduced_chi2 = 2.0 * result.final_cost / static_cast<double>(std::max(dof, 1L));
  }
  result.wall_s = seconds_since(wall0);
  return result;
}

namespace {

// Time series as a ResidualModel: r = (y - m) / sigma, channel after channel.
class ObservationResiduals final : public ResidualModel {
 public:
  ObservationResiduals(const std::vector<Observation>& obs, const Simulator& simulate)
      : obs_(obs), simulate_(simulate) {
    for (const auto& o : obs) m_ += o.values.size();
  }
  std::size_t size() const override { return m_; }
  void residuals(std::span<const double> theta, std::span<double> r) const override {
    std::vector<std::vector<double>> predicted;
    if (!simulate_(theta, predicted))
      throw EvaluationFailure("simulator_false", "the simulator reported a failure");
    if (predicted.size() != obs_.size())
      throw EvaluationFailure(
          "prediction_size",
          fmt::format("{} predicted channels for {} observations", predicted.size(), obs_.size()));
    std::size_t i = 0;
    for (std::size_t k = 0; k < obs_.size(); ++k) {
      if (predicted[k].size() != obs_[k].values.size())
        throw EvaluationFailure(
            "prediction_size",
            fmt::format("observation {}: {} predicted samples for {} measured", obs_[k].channel,
                        predicted[k].size(), obs_[k].values.size()));
      for (std::size_t s = 0; s < obs_[k].values.size(); ++s, ++i) {
        r[i] = (predicted[k][s] - obs_[k].values[s]) / obs_[k].sigma;
        if (!std::isfinite(r[i]))
          throw EvaluationFailure("non_finite",
                                  fmt::format("observation {}: prediction {} at t = {} s",
                                              obs_[k].channel, predicted[k][s], obs_[k].times[s]));
      }
    }
  }

 private:
  const std::vector<Observation>& obs_;
  const Simulator& simulate_;
  std::size_t m_ = 0;
};

}  // namespace

FitResult fit(const std::vector<FitParameter>& parameters,
              const std::vector<Observation>& observations, const Simulator& simulate,
              const FitOptions& options) {
  for (const auto& o : observations) {
    if (o.times.empty() || o.times.size() != o.values.size())
      throw std::invalid_argument(fmt::format(
          "fit: observation {}: {} times and {} values (need the same, non-zero number)", o.channel,
          o.times.size(), o.values.size()));
    if (!(o.sigma > 0.0) || !std::isfinite(o.sigma))
      throw std::invalid_argument(
          fmt::format("fit: observation {}: sigma = {} must be > 0", o.channel, o.sigma));
  }
  const ObservationResiduals model(observations, simulate);
  return fit(parameters, model, options);
}

SolverCheck check_solver_error(const std::vector<FitParameter>& parameters, const FitResult& fit,
                               const ResidualModel& tight, const FitOptions& options,
                               double threshold_sigma) {
  SolverCheck c;
  c.threshold_sigma = threshold_sigma;
  const std::size_t p = parameters.size();
  if (!fit.covariance_ok || fit.residuals.empty()) {
    c.failure = "no covariance at the estimate";
    return c;
  }
  FitResult counts;
  Evaluator eval(parameters, tight, options, counts);
  std::vector<double> u(p);
  for (std::size_t j = 0; j < p; ++j) u[j] = eval.scaling()[j].u(fit.estimate[j]);
  std::vector<double> r(eval.size()), jac(eval.size() * p);
  if (!eval.jacobian(u.data(), r.data(), jac.data())) {
    c.failure = counts.failures.empty() ? "the tight-tolerance evaluation failed"
                                        : counts.failures.begin()->first + ": " +
                                              counts.failures.begin()->second.message;
    return c;
  }
  std::vector<double> jfit(fit.jacobian_u.size());
  Eigen::Map<Matrix>(jfit.data(), fit.jacobian_u.rows(), fit.jacobian_u.cols()) = fit.jacobian_u;
  const auto loose = gauss_newton(jfit, fit.residuals, p);
  const auto tight_gn = gauss_newton(jac, r, p);
  for (double x : fit.residuals) c.cost += 0.5 * x * x;
  for (double x : r) c.cost_tight += 0.5 * x * x;
  const Eigen::Map<const Matrix> jt(jac.data(), static_cast<Eigen::Index>(r.size()),
                                    static_cast<Eigen::Index>(p));
  const Eigen::VectorXd g = jt.transpose() * Eigen::Map<const Eigen::VectorXd>(
                                                 r.data(), static_cast<Eigen::Index>(r.size()));
  const double chi = options.sigma_known ? 1.0 : std::sqrt(fit.reduced_chi2);
  for (std::size_t j = 0; j < p; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    c.gradient_tight.push_back(g(jj));
    // What the tight model would still move, less what the fit's own model would: the part of
    // the remaining step due to the integration error.
    const double du = tight_gn.step(jj) - loose.step(jj);
    c.shift.push_back(eval.scaling()[j].dtheta(u[j]) * du);
    const double s = std::sqrt(fit.covariance_u(jj, jj)) * chi;
    c.shift_sigma.push_back(du / s);
    c.max_shift_sigma = std::max(c.max_shift_sigma, std::abs(du / s));
  }
  c.done = true;
  c.warning = c.max_shift_sigma > threshold_sigma;
  return c;
}

}  // namespace railflex::identification
