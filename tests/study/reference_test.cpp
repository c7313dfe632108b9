// The reference-solution ladders (study/reference.hpp) on problems whose solution is known
// independently: the estimated error of the finest run must bound its true error and stay
// within a documented factor of it.
#include "study/reference.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dae_problems.hpp"
#include "model/dae/benchmarks/bari_wheelset.hpp"
#include "pinned_beam.hpp"

using namespace railflex;
using Catch::Matchers::Contains;

namespace {

std::vector<double> uniform_times(double t_end, int n) {
  std::vector<double> t;
  for (int k = 1; k <= n; ++k) t.push_back(t_end * k / n);
  return t;
}

// Tolerance ladder levels rtol = atol = tol_k.
template <typename Make>
std::vector<study::LadderLevel> tolerance_levels(const std::vector<double>& tols, Make make) {
  std::vector<study::LadderLevel> levels;
  for (double tol : tols) {
    study::LadderLevel l;
    l.label = "rtol = " + std::to_string(tol);
    l.h = tol;
    l.make_system = make;
    l.options.rtol = l.options.atol = tol;
    levels.push_back(l);
  }
  return levels;
}

double rms_error(const study::LevelRun& r, const std::function<double(double)>& exact, double t0) {
  double s = 0.0, n = 0.0;
  for (std::size_t k = 0; k < r.samples.t.size(); ++k) {
    if (r.samples.t[k] < t0) continue;
    s += std::pow(r.samples.values[0][k] - exact(r.samples.t[k]), 2), n += 1.0;
  }
  return std::sqrt(s / n);
}

}  // namespace

TEST_CASE("reference ladder: the tolerance error of the exact oscillator is bounded",
          "[study][reference]") {
  testing::DampedOscillator osc;
  const auto levels = tolerance_levels(
      {1e-5, 1e-6, 1e-7, 1e-8, 1e-9}, [] { return std::make_unique<testing::DampedOscillator>(); });
  study::LadderOptions o;
  o.target = 1e-12;        // never reached: all five levels run
  o.max_order_used = 1.0;  // a tolerance ladder
  const auto res = study::run_ladder(levels, {"x"}, uniform_times(3.0, 300), 3.0, o);
  REQUIRE(res.runs.size() == 5);
  const auto& e = res.channels.at(0);
  const double truth = rms_error(
      res.runs.back(), [&](double t) { return osc.exact(t)[0]; }, 0.0);
  std::ostringstream dbg;
  for (double c : e.change_rms) dbg << "change " << c << "\n";
  for (double q : e.orders) dbg << "order " << q << "\n";
  for (const auto& r : res.runs)
    dbg << r.label << " true "
        << rms_error(
               r, [&](double t) { return osc.exact(t)[0]; }, 0.0)
        << " steps " << r.steps << "\n";
  INFO(dbg.str());
  INFO("estimated " << e.error_rms << ", true " << truth << ", order " << e.order);
  // IDA's global error follows the tolerance with an observed order near 1 (tolerance
  // proportionality): the estimator confirms it.
  CHECK(e.order_confirmed);
  // The estimate bounds the true error and is within the documented factor 100 of it
  // (docs/reference-solutions.md: IDA's global error does not follow a clean power of the
  // tolerance; here its true errors at 1e-5 ... 1e-9 are 2.3e-5, 2.7e-6, 1.7e-6, 2.2e-7,
  // 6.7e-9, and the last drop is steeper than the ladder's trend).
  CHECK(e.error_rms >= truth);
  CHECK(e.error_rms <= 100.0 * truth);
}

TEST_CASE("reference ladder: the Bari wheelset's error at t = 10 against the published solution",
          "[study][reference]") {
  const auto& ref = model::benchmarks::BariWheelset::reference_solution();
  const auto levels = tolerance_levels(
      {1e-3, 1e-4, 1e-5, 1e-6}, [] { return std::make_unique<model::benchmarks::BariWheelset>(); });
  study::LadderOptions o;
  o.target = 1e-12;
  o.max_order_used = 1.0;  // a tolerance ladder
  // One output at t = 10: the published reference (test-set DASSL at 1e-9 on the positions).
  const auto res = study::run_ladder(levels, {"x", "theta"}, {10.0}, 10.0, o);
  REQUIRE(res.runs.size() == 4);
  const double truth[2] = {std::abs(res.runs.back().samples.values[0][0] - ref[0]),
                           std::abs(res.runs.back().samples.values[1][0] - ref[3])};
  for (int c = 0; c < 2; ++c) {
    const auto& e = res.channels.at(static_cast<std::size_t>(c));
    INFO(e.channel << ": estimated " << e.error_max << ", true " << truth[c] << ", order "
                   << e.order << (e.order_confirmed ? "" : " (not confirmed)"));
    // The published reference was computed at tolerance 1e-9 (its own global error ~1e-8, as
    // a run at 1e-8 against it shows): the ladder stops at 1e-6, where the finest run's error
    // (~1e-6) is two orders above the reference's. The estimate must bound the true error and
    // stay within the documented factor 100 (tolerance ladders).
    CHECK(e.error_max >= truth[c]);
    CHECK(e.error_max <= 100.0 * truth[c]);
  }
}

TEST_CASE("reference ladder: the mesh error of a vibrating beam is bounded, with its order",
          "[study][reference]") {
  // Hermite-cubic elements: frequencies converge as h^4 (Strang & Fix, An Analysis of the
  // Finite Element Method, 1973, sec. 6.3), so does the phase of the deflection. The time
  // integration at rtol 1e-9 stays far below the mesh error.
  testing::PinnedBeam exact_beam(8);
  std::vector<study::LadderLevel> levels;
  for (int n : {4, 8, 16}) {
    study::LadderLevel l;
    l.label = std::to_string(n) + " elements";
    l.h = 1.0 / n;
    l.make_system = [n] { return std::make_unique<testing::PinnedBeam>(n); };
    l.options.rtol = l.options.atol = 1e-9;
    l.options.initial_condition = solvers::InitialCondition::None;  // consistent guesses
    levels.push_back(l);
  }
  study::LadderOptions o;
  o.target = 1e-12;
  // Two periods of the first mode (w1 = pi^2 rad/s).
  const double t_end = 4.0 * M_PI / (M_PI * M_PI);
  const auto res = study::run_ladder(levels, {"w_quarter"}, uniform_times(t_end, 200), t_end, o);
  std::ostringstream runs;
  for (const auto& r : res.runs)
    runs << r.label << (r.ok ? " ok " : " failed ") << r.message << "\n";
  INFO(res.message << "\n" << runs.str());
  REQUIRE(res.runs.size() == 3);
  const auto& e = res.channels.at(0);
  const double truth = rms_error(
      res.runs.back(), [&](double t) { return exact_beam.exact(t); }, 0.0);
  INFO("estimated " << e.error_rms << ", true " << truth << ", order " << e.order);
  // The observed order is the elements' h^4 (within 0.5).
  CHECK(std::abs(e.order - 4.0) < 0.5);
  CHECK(e.error_rms >= truth);
  CHECK(e.error_rms <= 3.0 * truth);  // confirmed order: Richardson with F_s = 1.25
}

TEST_CASE("reference ladder: an under-resolved ladder is reported as not converged",
          "[study][reference]") {
  // One and two elements are far from the asymptotic range (the third mode is not resolved):
  // the changes do not follow an order, and the report names the channel and the last level.
  std::vector<study::LadderLevel> levels;
  for (int n : {1, 2, 3}) {
    study::LadderLevel l;
    l.label = std::to_string(n) + " elements";
    l.h = 1.0 / n;
    l.make_system = [n] { return std::make_unique<testing::PinnedBeam>(n); };
    l.options.rtol = l.options.atol = 1e-9;
    l.options.initial_condition = solvers::InitialCondition::None;
    levels.push_back(l);
  }
  study::LadderOptions o;
  o.target = 1e-3;
  const auto res = study::run_ladder(levels, {"w_quarter"}, uniform_times(0.6, 100), 0.6, o);
  CHECK_FALSE(res.converged);
  CHECK_FALSE(res.channels.at(0).converged);
  CHECK_THAT(res.message,
             Contains("not converged") && Contains("w_quarter") && Contains("3 elements"));
}

TEST_CASE("reference ladder: a level with the key of an earlier run reuses its result",
          "[study][reference]") {
  // Two ladders sharing a run cache: the second ladder's first level is the first ladder's
  // finest (the same key), so it is not integrated again; its samples are the same.
  int systems_made = 0;
  auto make = [&] {
    ++systems_made;
    return std::make_unique<testing::DampedOscillator>();
  };
  auto keyed = [&](const std::vector<double>& tols) {
    auto levels = tolerance_levels(tols, make);
    for (auto& l : levels) {
      std::ostringstream key;
      key << "rtol " << l.h;
      l.reuse_key = key.str();
    }
    return levels;
  };
  const auto first = keyed({1e-5, 1e-6, 1e-7}), second = keyed({1e-7, 1e-8, 1e-9});
  std::map<std::string, study::LevelRun> cache;
  study::LadderOptions o;
  o.target = 1e-12, o.max_order_used = 1.0, o.runs_by_key = &cache;
  const auto times = uniform_times(3.0, 300);
  const auto a = study::run_ladder(first, {"x"}, times, 3.0, o);
  REQUIRE(systems_made == 3);
  const auto b = study::run_ladder(second, {"x"}, times, 3.0, o);
  CHECK(systems_made == 5);  // 1e-7 came from the cache
  REQUIRE(b.runs.size() == 3);
  CHECK(b.runs[0].reused);
  CHECK(b.runs[0].cpu_s == 0.0);
  CHECK(b.runs[0].samples.values == a.runs[2].samples.values);
  CHECK_FALSE(b.runs[1].reused);
}
