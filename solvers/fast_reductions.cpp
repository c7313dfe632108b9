#include "solvers/fast_reductions.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>

namespace railflex::solvers {

realtype fast_wsqrsum(N_Vector x, N_Vector w) {
  const sunindextype n = NV_LENGTH_S(x);
  const double* xd = NV_DATA_S(x);
  const double* wd = NV_DATA_S(w);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) {
    const double a0 = xd[i] * wd[i], a1 = xd[i + 1] * wd[i + 1];
    const double a2 = xd[i + 2] * wd[i + 2], a3 = xd[i + 3] * wd[i + 3];
    s0 += a0 * a0, s1 += a1 * a1, s2 += a2 * a2, s3 += a3 * a3;
  }
  for (; i < n; ++i) {
    const double a = xd[i] * wd[i];
    s0 += a * a;
  }
  return (s0 + s1) + (s2 + s3);
}

realtype fast_wsqrsum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const sunindextype n = NV_LENGTH_S(x);
  const double* xd = NV_DATA_S(x);
  const double* wd = NV_DATA_S(w);
  const double* md = NV_DATA_S(id);
  // Branch-free: the mask multiplies (1 for id > 0, else 0).
  auto term = [&](sunindextype k) {
    const double a = xd[k] * wd[k] * (md[k] > 0.0 ? 1.0 : 0.0);
    return a * a;
  };
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  sunindextype i = 0;
  for (; i + 4 <= n; i += 4) s0 += term(i), s1 += term(i + 1), s2 += term(i + 2), s3 += term(i + 3);
  for (; i < n; ++i) s0 += term(i);
  return (s0 + s1) + (s2 + s3);
}

realtype fast_wrmsnorm(N_Vector x, N_Vector w) {
  return std::sqrt(fast_wsqrsum(x, w) / static_cast<double>(NV_LENGTH_S(x)));
}

realtype fast_wrmsnorm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(fast_wsqrsum_mask(x, w, id) / static_cast<double>(NV_LENGTH_S(x)));
}

void use_fast_reductions(N_Vector v) {
  v->ops->nvwrmsnorm = fast_wrmsnorm;
  v->ops->nvwrmsnormmask = fast_wrmsnorm_mask;
  v->ops->nvwsqrsumlocal = fast_wsqrsum;
  v->ops->nvwsqrsummasklocal = fast_wsqrsum_mask;
}

}  // namespace railflex::solvers
