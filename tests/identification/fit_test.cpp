// The least-squares fit and its uncertainties (identification/fit.hpp) against closed-form
// linear regression and a Monte-Carlo experiment.
#include "identification/fit.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "model/common/errors.hpp"
#include "solvers/integrator.hpp"

namespace id = railflex::identification;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

id::FitParameter par(std::string name, double initial, double lower, double upper, bool log) {
  id::FitParameter p;
  p.name = std::move(name);
  p.initial = initial, p.lower = lower, p.upper = upper, p.log_scale = log;
  return p;
}

// y = A exp(-t / tau) at `times` (theta = A, tau).
id::Simulator decay_model(const std::vector<double>& times) {
  return [times](std::span<const double> th, std::vector<std::vector<double>>& out) {
    out.assign(1, {});
    for (double t : times) out[0].push_back(th[0] * std::exp(-t / th[1]));
    return true;
  };
}

std::vector<double> grid(int n, double t1) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = t1 * i / (n - 1);
  return t;
}

}  // namespace

TEST_CASE("a straight-line fit equals closed-form least squares, with its standard errors") {
  // y = a + b t + noise; OLS: b = Sxy / Sxx, a = ybar - b tbar,
  // var(b) = sigma^2 / Sxx, var(a) = sigma^2 (1/n + tbar^2 / Sxx)  (any regression text).
  const int n = 41;
  const double sigma = 0.05;
  id::Observation obs{"y", grid(n, 2.0), {}, sigma};
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, sigma);
  for (double t : obs.times) obs.values.push_back(1.5 - 0.7 * t + noise(rng));
  const auto simulate = [&](std::span<const double> th, std::vector<std::vector<double>>& out) {
    out.assign(1, {});
    for (double t : obs.times) out[0].push_back(th[0] + th[1] * t);
    return true;
  };
  std::vector<id::FitParameter> pars{par("a", 1.0, -10, 10, false), par("b", -1.0, -10, 10, false)};
  const auto r = id::fit(pars, {obs}, simulate);

  double tbar = 0, ybar = 0;
  for (int i = 0; i < n; ++i) tbar += obs.times[i] / n, ybar += obs.values[i] / n;
  double sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    sxx += (obs.times[i] - tbar) * (obs.times[i] - tbar);
    sxy += (obs.times[i] - tbar) * (obs.values[i] - ybar);
  }
  const double b = sxy / sxx, a = ybar - b * tbar;
  INFO(r.termination);
  REQUIRE(r.converged);
  REQUIRE(r.covariance_ok);
  // The model is linear in u, so central differences are exact up to round-off and the
  // Gauss-Newton step is exact: the fit stops once that step is below step_tolerance_sigma = 0.02
  // standard errors, so it lands within 0.02 standard errors of the normal-equation solution
  // (measured 0.0053).
  const double se_a = sigma * std::sqrt(1.0 / n + tbar * tbar / sxx), se_b = sigma / std::sqrt(sxx);
  CHECK_THAT(r.estimate[0], WithinAbs(a, 0.02 * se_a));
  CHECK_THAT(r.estimate[1], WithinAbs(b, 0.02 * se_b));
  CHECK_THAT(r.std_error[0], WithinRel(sigma * std::sqrt(1.0 / n + tbar * tbar / sxx), 1e-6));
  CHECK_THAT(r.std_error[1], WithinRel(sigma / std::sqrt(sxx), 1e-6));
  // corr(a, b) = -tbar / sqrt(tbar^2 + Sxx / n).
  CHECK_THAT(r.correlation(0, 1), WithinRel(-tbar / std::sqrt(tbar * tbar + sxx / n), 1e-6));
}

TEST_CASE("the reported uncertainty of a decay time matches its Monte-Carlo scatter") {
  // y = A exp(-t / tau) with Gaussian noise; 300 noise realisations, log-scaled parameters.
  const double a_true = 2.0, tau_true = 0.3, sigma = 0.02;
  const auto times = grid(60, 1.0);
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, sigma);
  const auto model = decay_model(times);
  std::vector<id::FitParameter> pars{par("A", 1.0, 0.0, 100.0, true),
                                     par("tau", 0.5, 0.0, 10.0, true)};
  const int runs = 300;
  double sum = 0, sum2 = 0, reported = 0, chi2 = 0;
  for (int k = 0; k < runs; ++k) {
    id::Observation obs{"y", times, {}, sigma};
    for (double t : times) obs.values.push_back(a_true * std::exp(-t / tau_true) + noise(rng));
    const auto r = id::fit(pars, {obs}, model);
    REQUIRE(r.converged);
    sum += r.estimate[1], sum2 += r.estimate[1] * r.estimate[1];
    reported += r.std_error[1] / runs;
    chi2 += r.reduced_chi2 / runs;
  }
  const double mean = sum / runs, scatter = std::sqrt(sum2 / runs - mean * mean);
  INFO("tau: mean " << mean << ", scatter " << scatter << ", reported " << reported);
  // The sample standard deviation of 300 draws has a relative standard error of
  // 1 / sqrt(2 * 299) = 4 %: 15 % is ~3.5 of those; the first-order (Gauss–Newton) error is
  // O(sigma / A) = 1 % here.
  CHECK_THAT(reported, WithinRel(scatter, 0.15));
  // Unbiased to within 4 standard errors of the mean (scatter / sqrt(300)).
  CHECK_THAT(mean, WithinAbs(tau_true, 4.0 * scatter / std::sqrt(runs)));
  // Reduced chi-square: mean 1, standard error sqrt(2 / 58) / sqrt(300) = 1.1 %.
  CHECK_THAT(chi2, WithinAbs(1.0, 0.05));
}

TEST_CASE("a simulation that fails makes the optimiser step back, not stop") {
  // y = c^2 t / 2 with data for c = sqrt(4.2) = 2.0494; the "simulation" fails for c > 2.1.
  // From c = 1 the Gauss-Newton step overshoots to ~2.6: it must be rejected (cost
  // function returns false) and retried shorter.
  const auto times = grid(20, 1.0);
  id::Observation obs{"y", times, {}, 0.01};
  for (double t : times) obs.values.push_back(2.1 * t);
  const auto model = [&](std::span<const double> th, std::vector<std::vector<double>>& out) {
    if (th[0] > 2.1) return false;
    out.assign(1, {});
    for (double t : times) out[0].push_back(0.5 * th[0] * th[0] * t);
    return true;
  };
  std::vector<id::FitParameter> pars{par("c", 1.0, 0.0, 10.0, true)};
  const auto r = id::fit(pars, {obs}, model);
  INFO(r.termination << ", simulations " << r.simulations << ", failed " << r.failed_simulations);
  CHECK(r.converged);
  CHECK(r.failed_simulations > 0);
  // Exact data: the optimum is c^2 / 2 = 2.1, to the stopping rule's 0.02 standard errors.
  CHECK_THAT(r.estimate[0], WithinAbs(std::sqrt(4.2), 0.02 * r.std_error[0]));
}

TEST_CASE("failed simulations are counted by kind with the first message of each") {
  // The line y = a t, from a = 1 towards the data's a = 2.1, with a "simulation" that fails in
  // four ways on the way (the first trial steps, after the residuals and the central-difference
  // Jacobian at the start, 3 simulations): the counts by kind must add up to the failed
  // simulations, each with the message of its first failure.
  const auto times = grid(20, 1.0);
  id::Observation obs{"y", times, {}, 0.01};
  for (double t : times) obs.values.push_back(2.1 * t);
  long calls = 0;
  const auto model = [&](std::span<const double> th, std::vector<std::vector<double>>& out) {
    switch (calls++) {  // the four simulations after the first three fail, one of each kind
      case 3:
        throw railflex::solvers::IntegrationError("IDASolve failed", 0.25, "IDA_CONV_FAIL", {});
      case 4:
        throw railflex::ModelError("no contact point found");
      case 5:
        throw railflex::InputError("track.pad.kz: expected a positive number");
      case 6:
        out.assign(1, std::vector<double>(times.size(), std::nan("")));
        return true;
      default:
        break;
    }
    out.assign(1, {});
    for (double t : times) out[0].push_back(th[0] * t);
    return true;
  };
  std::vector<id::FitParameter> pars{par("a", 1.0, -10.0, 10.0, false)};
  const auto r = id::fit(pars, {obs}, model);
  INFO(r.termination);
  REQUIRE(r.failures.size() == 4);
  long total = 0;
  for (const auto& [kind, f] : r.failures) total += f.count;
  CHECK(total == r.failed_simulations);
  CHECK(r.failures.at("integration:IDA_CONV_FAIL").count == 1);
  CHECK(r.failures.at("integration:IDA_CONV_FAIL").message == "IDASolve failed");
  CHECK(r.failures.at("model").message == "no contact point found");
  CHECK(r.failures.at("input").message == "track.pad.kz: expected a positive number");
  CHECK_THAT(r.failures.at("non_finite").message, Catch::Contains("observation y"));
  CHECK(r.converged);  // the failures only made the optimiser step back
  // Exact data: within the stopping rule's 0.02 standard errors of the optimum 2.1.
  CHECK_THAT(r.estimate[0], WithinAbs(2.1, 0.02 * r.std_error[0]));
}

TEST_CASE("inconsistent fit input is rejected with the parameter's name") {
  id::Observation obs{"y", {0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}, 1.0};
  const auto ok = [](std::span<const double>, std::vector<std::vector<double>>&) { return true; };
  CHECK_THROWS_WITH(id::fit({par("k", -1.0, -2.0, 1.0, true)}, {obs}, ok),
                    Catch::Contains("k") && Catch::Contains("positive"));
  CHECK_THROWS_WITH(id::fit({par("k", 5.0, 0.0, 1.0, true)}, {obs}, ok),
                    Catch::Contains("outside its bounds"));
  obs.sigma = 0.0;
  CHECK_THROWS_WITH(id::fit({par("k", 0.5, 0.0, 1.0, true)}, {obs}, ok), Catch::Contains("sigma"));
}

TEST_CASE("a repeated parameter, a bad prior and iteration or job limits below 1 are rejected") {
  id::Observation obs{"y", {0.0, 1.0, 2.0}, {1.0, 2.0, 3.0}, 1.0};
  const auto ok = [](std::span<const double>, std::vector<std::vector<double>>& out) {
    out.assign(1, std::vector<double>(3, 0.0));
    return true;
  };
  const auto k = par("k", 0.5, 0.0, 1.0, true);
  CHECK_THROWS_WITH(id::fit({k, k}, {obs}, ok), Catch::Contains("k is given twice"));
  auto bad = k;
  bad.prior_mean = 0.5;  // prior_sigma stays 0
  CHECK_THROWS_WITH(id::fit({bad}, {obs}, ok), Catch::Contains("prior"));
  id::FitOptions o;
  o.max_iterations = 0;
  CHECK_THROWS_WITH(id::fit({k}, {obs}, ok, o), Catch::Contains("max_iterations"));
  o.max_iterations = 5;
  o.jobs = 0;
  CHECK_THROWS_WITH(id::fit({k}, {obs}, ok, o), Catch::Contains("jobs"));
}

TEST_CASE("a Gaussian prior on a parameter combines with the data as inverse variances") {
  // y = a + noise (n samples of sigma): the data give a_hat = mean, var = sigma^2 / n; a prior
  // N(mu, s^2) on the linear u = (a - a0) / |a0| gives the posterior mode
  // (mean n / sigma^2 + mu / s_a^2) / (n / sigma^2 + 1 / s_a^2), s_a = s |a0|, and its variance.
  const int n = 25;
  const double sigma = 0.2, a0 = 1.0, mu = 1.3, s_u = 0.05;
  id::Observation obs{"y", grid(n, 1.0), {}, sigma};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  double mean = 0.0;
  for (int i = 0; i < n; ++i) obs.values.push_back(1.1 + noise(rng)), mean += obs.values.back() / n;
  const auto model = [&](std::span<const double> th, std::vector<std::vector<double>>& out) {
    out.assign(1, std::vector<double>(static_cast<std::size_t>(n), th[0]));
    return true;
  };
  auto a = par("a", a0, -10.0, 10.0, false);
  a.prior_mean = mu;
  a.prior_sigma = s_u;
  id::FitOptions o;
  o.step_tolerance_sigma = 1e-6;  // the model is linear: one Gauss-Newton step is exact
  const auto r = id::fit({a}, {obs}, model, o);
  const double w_data = n / (sigma * sigma), w_prior = 1.0 / (s_u * a0 * s_u * a0);
  REQUIRE(r.converged);
  CHECK(r.num_prior_residuals == 1);
  // Central differences of a linear model and the stopping rule: exact to ~1e-9 relative.
  CHECK_THAT(r.estimate[0], WithinRel((mean * w_data + mu * w_prior) / (w_data + w_prior), 1e-8));
  CHECK_THAT(r.std_error[0], WithinRel(1.0 / std::sqrt(w_data + w_prior), 1e-6));
}

TEST_CASE("central differences on 1 or 3 threads give the same fit to the bit") {
  const double a_true = 2.0, tau_true = 0.3, sigma = 0.02;
  const auto times = grid(60, 1.0);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  id::Observation obs{"y", times, {}, sigma};
  for (double t : times) obs.values.push_back(a_true * std::exp(-t / tau_true) + noise(rng));
  const auto model = decay_model(times);
  std::vector<id::FitParameter> pars{par("A", 1.0, 0.0, 100.0, true),
                                     par("tau", 0.5, 0.0, 10.0, true)};
  id::FitOptions o1, o3;
  o3.jobs = 3;
  const auto r1 = id::fit(pars, {obs}, model, o1);
  const auto r3 = id::fit(pars, {obs}, model, o3);
  REQUIRE(r1.converged);
  CHECK(r1.estimate == r3.estimate);
  CHECK(r1.std_error == r3.std_error);
  CHECK(r1.simulations == r3.simulations);
  CHECK(r1.cost_history.size() == static_cast<std::size_t>(r1.iterations + 1));
}

TEST_CASE("the identifiability report names a combination the data cannot separate") {
  // y = a b t: only the product is determined; ln a + ln b is fixed, ln a - ln b is not. A weak
  // prior (30 %) on both keeps the problem solvable; the weakest direction is then
  // (1, -1) / sqrt(2) with a standard error near the prior's, 0.3 / sqrt(2) * sqrt(2) = 0.3.
  const auto times = grid(30, 1.0);
  id::Observation obs{"y", times, {}, 0.01};
  for (double t : times) obs.values.push_back(6.0 * t);
  const auto model = [&](std::span<const double> th, std::vector<std::vector<double>>& out) {
    out.assign(1, {});
    for (double t : times) out[0].push_back(th[0] * th[1] * t);
    return true;
  };
  auto a = par("a", 2.0, 0.0, 100.0, true), b = par("b", 2.0, 0.0, 100.0, true);
  a.prior_mean = 2.0, a.prior_sigma = 0.3;
  b.prior_mean = 2.0, b.prior_sigma = 0.3;
  const auto r = id::fit({a, b}, {obs}, model);
  REQUIRE(r.converged);
  const auto& idf = r.identifiability;
  REQUIRE(idf.singular_values.size() == 2);
  CHECK(idf.poorly_determined);
  CHECK_THAT(std::abs(idf.weakest[0]), WithinRel(std::sqrt(0.5), 1e-3));
  CHECK_THAT(idf.weakest[1], WithinRel(-idf.weakest[0], 1e-3));  // a - b
  // 1 / s_min: the prior alone along (1, -1) / sqrt(2): s = sqrt(2) / 0.3 / sqrt(2)... = 1 / 0.3.
  CHECK_THAT(idf.weakest_std_error, WithinRel(0.3, 1e-3));
  CHECK_THAT(idf.message, Catch::Contains("ln(a)") && Catch::Contains("ln(b)"));
}

namespace {

// r_i = (y(t_i; k) + bias eps(t_i) - m_i) / sigma for y = exp(-k t): a "simulation" whose error
// eps grows with the tolerance (eps = tol * 1e3 sin(7 t)), as a solver's would.
class BiasedDecay final : public id::ResidualModel {
 public:
  BiasedDecay(std::vector<double> t, std::vector<double> m, double sigma, double tol)
      : t_(std::move(t)), m_(std::move(m)), sigma_(sigma), tol_(tol) {}
  std::size_t size() const override { return t_.size(); }
  bool thread_safe() const override { return true; }
  void residuals(std::span<const double> th, std::span<double> r) const override {
    for (std::size_t i = 0; i < t_.size(); ++i)
      r[i] = (std::exp(-th[0] * t_[i]) + tol_ * 1e3 * std::sin(7 * t_[i]) - m_[i]) / sigma_;
  }

 private:
  std::vector<double> t_, m_;
  double sigma_, tol_;
};

}  // namespace

TEST_CASE("the solver-error check measures the bias that a tolerance leaves in the estimate") {
  // Exact data m = exp(-k t): a fit with model error eps ~ tol 1e3 is biased; the check at
  // tol / 10 predicts the shift back, which is 0.9 of the bias (the tight model still has 0.1 of
  // it). The bias in standard errors is known from a fit with the exact model.
  const auto t = grid(50, 2.0);
  const double k = 1.7, sigma = 1e-3;
  std::vector<double> m;
  for (double ti : t) m.push_back(std::exp(-k * ti));
  const std::vector<id::FitParameter> pars{par("k", 1.0, 0.0, 10.0, true)};
  id::FitOptions o;
  o.step_tolerance_sigma = 1e-4;
  for (const double tol : {1e-5, 1e-8}) {
    const BiasedDecay loose(t, m, sigma, tol), tight(t, m, sigma, tol / 10);
    const auto r = id::fit(pars, loose, o);
    REQUIRE(r.converged);
    const auto c = id::check_solver_error(pars, r, tight, o);
    REQUIRE(c.done);
    const double bias_sigma = (r.estimate[0] - k) / r.std_error[0];
    INFO("tol " << tol << ": bias " << bias_sigma << " sigma, check " << c.shift_sigma[0]);
    // Linearised: shift = -0.9 bias (first order in eps: 1e-2 relative at tol 1e-5), plus the
    // stopping tolerance (1e-4 standard errors) of the two Gauss-Newton steps compared.
    CHECK_THAT(c.shift_sigma[0], WithinAbs(-0.9 * bias_sigma, 0.02 * std::abs(bias_sigma) + 1e-4));
    CHECK(c.warning == (tol == 1e-5));  // 1e-5: many sigma; 1e-8: ~1e-3 sigma
  }
}
