// dopri5 on a stiff problem: the step-size collapse is reported at once as unstable (flag
// UNSTABLE) instead of crawling until max_steps (solvers/odeint_integrators.cpp).
#include <catch2/catch.hpp>

#include "dae_problems.hpp"
#include "solvers/integrator_factory.hpp"

using Catch::Matchers::Contains;
namespace solvers = railflex::solvers;

TEST_CASE("dopri5: a stiff oscillator is reported as a step-size collapse within a few steps",
          "[solvers][dopri5]") {
  // omega = 1e5 rad/s over 10 s: an explicit method needs h ~ 3.3/omega (its stability limit),
  // about 3e5 steps, three times max_steps = 1e5.
  railflex::testing::DampedOscillator stiff(1e5, 0.5);
  solvers::IntegratorOptions o;
  o.rtol = o.atol = 1e-3;
  o.max_steps = 100'000;
  auto integrator = solvers::make_integrator("dopri5", o);
  solvers::SolveRequest req;
  req.t_end = 10.0;
  req.output_times = {10.0};
  try {
    integrator->solve(stiff, req);
    FAIL("expected a step-size collapse");
  } catch (const solvers::IntegrationError& e) {
    CHECK(std::string(e.flag()) == solvers::kUnstableFlag);
    CHECK_THAT(e.what(), Contains("step-size collapse"));
    CHECK(e.stats().steps < 1000);  // detected at once, not after max_steps
  }
  // The same oscillator at 2 pi rad/s runs to the end.
  railflex::testing::DampedOscillator soft(2.0 * 3.141592653589793, 0.5);
  CHECK_NOTHROW(integrator->solve(soft, req));
}
