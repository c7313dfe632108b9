#pragma once
// Weighted RMS norms for SUNDIALS serial vectors with four independent partial sums.
// The serial N_Vector sums sum_i (x_i w_i)^2 in one chain, so every element waits for the
// floating-point add before it (~4 cycles): on the coupled model's 22 700 unknowns IDA's
// error-test norms alone cost 15 % of a step (measured with perf). Four partial sums remove
// the chain; the result differs from the serial op only by summation order (round-off,
// deterministic). Only solvers/*.cpp include this header.

#include <sundials/sundials_nvector.h>

namespace railflex::solvers {

// Installs the faster wrms / wrms-mask / wsqrsum ops in v's ops table; clones of v (IDA's
// internal vectors) inherit them. v must be a serial N_Vector.
void use_fast_reductions(N_Vector v);

// The ops themselves (same semantics as N_VWSqrSumLocal_Serial and N_VWSqrSumMaskLocal_Serial:
// the mask counts entries with id > 0; the masked RMS divides by the full length).
realtype fast_wsqrsum(N_Vector x, N_Vector w);
realtype fast_wsqrsum_mask(N_Vector x, N_Vector w, N_Vector id);
realtype fast_wrmsnorm(N_Vector x, N_Vector w);
realtype fast_wrmsnorm_mask(N_Vector x, N_Vector w, N_Vector id);

}  // namespace railflex::solvers
