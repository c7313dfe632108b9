// The integrator conformance suite (tests/problems/conformance.hpp) run with IDA,
// with the dense, the KLU and the reduced KLU linear solver (Auto with no dense range picks
// the reduced one for the problems with the second-order layout).
#include <catch2/catch.hpp>

#include "conformance.hpp"
#include "solvers/ida_integrator.hpp"

using railflex::solvers::IdaIntegrator;
using railflex::solvers::LinearSolverKind;
using railflex::testing::applies;
using railflex::testing::conformance_problems;

namespace {
void run_suite(LinearSolverKind kind) {
  IdaIntegrator ida;
  ida.options().linear_solver = kind;
  ida.options().dense_limit = 0;
  for (const auto& problem : conformance_problems()) {
    if (problem.slow || !applies(problem, ida.traits())) continue;
    SECTION(problem.name) {
      const auto outcome = problem.run(ida);
      INFO(problem.name << ": " << outcome.stats.to_string());
      for (const auto& m : outcome.measures) {
        INFO(m.describe());
        CHECK(m.passed());
      }
    }
  }
}
}  // namespace

TEST_CASE("IDA passes the conformance suite with the dense solver") {
  run_suite(LinearSolverKind::Dense);
}

TEST_CASE("IDA passes the conformance suite with the KLU solver") {
  run_suite(LinearSolverKind::Klu);
}

TEST_CASE("IDA passes the conformance suite with the reduced KLU solver where it applies") {
  run_suite(LinearSolverKind::Auto);
}
