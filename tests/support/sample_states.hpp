#pragma once
// Full-state sampling of one integrator run at n equally spaced times in (0, t_end].
#include <span>
#include <vector>

#include "model/dae/dae_system.hpp"
#include "solvers/integrator.hpp"

namespace railflex::testing {

inline std::vector<std::vector<double>> sample_states(solvers::Integrator& integrator,
                                                      model::DaeSystem& sys, double t_end, int n) {
  std::vector<std::vector<double>> out;
  solvers::SolveRequest req;
  req.t_end = t_end;
  for (int k = 1; k <= n; ++k) req.output_times.push_back(t_end * k / n);
  req.observer = [&](double, std::span<const double> y, std::span<const double>) {
    out.emplace_back(y.begin(), y.end());
    return true;
  };
  integrator.solve(sys, req);
  return out;
}

}  // namespace railflex::testing
