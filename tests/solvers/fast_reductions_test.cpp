// The four-accumulator weighted norms (solvers/fast_reductions.hpp) against SUNDIALS' serial
// ones: the same sums in another order.
#include "solvers/fast_reductions.hpp"

#include <nvector/nvector_serial.h>

#include <catch2/catch.hpp>
#include <random>

#include "solvers/sundials_handles.hpp"

namespace solvers = railflex::solvers;
namespace sun = railflex::solvers::sun;
using Catch::Matchers::WithinRel;

TEST_CASE("fast weighted norms equal SUNDIALS' serial norms to round-off") {
  auto ctx = sun::make_context();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (sunindextype n : {1, 3, 4, 7, 1001, 22702}) {
    auto x = sun::make_vector(n, ctx), w = sun::make_vector(n, ctx), id = sun::make_vector(n, ctx);
    for (sunindextype i = 0; i < n; ++i) {
      sun::view(x)[i] = u(rng) * std::pow(10.0, 3 * u(rng));  // magnitudes 1e-3 .. 1e3
      sun::view(w)[i] = 1.0 / (1e-5 * std::abs(u(rng)) + 1e-8);
      sun::view(id)[i] = i % 5 == 0 ? 0.0 : 1.0;  // algebraic unknowns masked out
    }
    INFO("n = " << n);
    // Sums of n positive terms in another order: relative difference <= n eps (2.2e-16 n),
    // far less in practice; 1e-12 covers n = 22 702 (5e-12 worst case is not reached by
    // random data: the error grows like sqrt(n) eps).
    CHECK_THAT(solvers::fast_wsqrsum(x, w), WithinRel(N_VWSqrSumLocal_Serial(x, w), 1e-12));
    CHECK_THAT(solvers::fast_wsqrsum_mask(x, w, id),
               WithinRel(N_VWSqrSumMaskLocal_Serial(x, w, id), 1e-12));
    CHECK_THAT(solvers::fast_wrmsnorm(x, w), WithinRel(N_VWrmsNorm_Serial(x, w), 1e-12));
    CHECK_THAT(solvers::fast_wrmsnorm_mask(x, w, id),
               WithinRel(N_VWrmsNormMask_Serial(x, w, id), 1e-12));
  }
  // Installed ops are inherited by clones (IDA's work vectors).
  auto v = sun::make_vector(10, ctx);
  solvers::use_fast_reductions(v);
  N_Vector c = N_VClone(v);
  CHECK(c->ops->nvwrmsnormmask == &solvers::fast_wrmsnorm_mask);
  N_VDestroy(c);
}
