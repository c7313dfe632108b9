#pragma once
// Small configurations of the coupled model for the tests.
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "io/track_file.hpp"
#include "io/vehicle_file.hpp"
#include "model/dae/dae_system.hpp"
#include "model/profiles/standard_profiles.hpp"
#include "model/system/system_config.hpp"
#include "model/system/vehicle_track_system.hpp"
#include "solvers/integrator.hpp"

namespace railflex::test {

inline model::SystemConfig rigid_track_config(double speed = 83.333) {
  model::SystemConfig c;
  c.vehicle = io::load_vehicle_file(std::string(RAILFLEX_SOURCE_DIR) +
                                    "/cases/vehicles/manchester-benchmark.toml");
  c.geometry = model::TrackGeometry{};
  c.geometry.r0 = c.vehicle.wheel_radius;
  c.wheel_profile = model::s1002_wheel();
  c.rail_profile = model::rail_60e1(c.geometry.inclination);
  c.speed = speed;
  c.name = "test";
  return c;
}

// Largest relative error of the model's J = dF/dy + cj dF/dy' (on its pattern) against a
// central difference with step h (entry error over the largest FD entry of its column).
// check_jacobian's own step (~6e-6 m) is too coarse where a contact point sits on a profile
// section joint (curvature changes over ~0.1 mm), so the contact tests use a small h here.
inline double jacobian_error(model::DaeSystem& sys, double t, std::vector<double> y,
                             std::vector<double> yp, double cj, double h) {
  const std::size_t n = sys.size();
  const auto& pat = sys.jacobian_pattern();
  std::vector<double> vals(static_cast<std::size_t>(pat.nnz())), rp(n), rm(n);
  sys.jacobian(t, y, yp, cj, vals);
  double worst = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double hj = h * std::max(1.0, std::abs(y[j])), y0 = y[j], yp0 = yp[j];
    y[j] = y0 + hj, yp[j] = yp0 + cj * hj;
    sys.residual(t, y, yp, rp);
    y[j] = y0 - hj, yp[j] = yp0 - cj * hj;
    sys.residual(t, y, yp, rm);
    y[j] = y0, yp[j] = yp0;
    double scale = 0;
    for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(rp[i] - rm[i]) / (2 * hj));
    if (scale == 0) continue;
    for (auto p = pat.col_ptr()[j]; p < pat.col_ptr()[j + 1]; ++p) {
      const auto i = static_cast<std::size_t>(pat.row_idx()[static_cast<std::size_t>(p)]);
      const double fd = (rp[i] - rm[i]) / (2 * hj);
      worst = std::max(worst, std::abs(vals[static_cast<std::size_t>(p)] - fd) / scale);
    }
  }
  return worst;
}

// The Manchester vehicle on the FE ballasted track of cases/tracks/zhai-ballasted-0.6.toml,
// shortened to `sleepers` bays (end zones of 20 m keep the ends non-reflecting; shorter ones
// suit tests that do not look at waves); the vehicle
// centre starts in the middle of the track.
inline model::SystemConfig fe_track_config(int sleepers = 110, double speed = 83.333,
                                           double end_zone = 20.0) {
  model::SystemConfig c = rigid_track_config(speed);
  c.track.kind = model::TrackKind::kFlexible;
  c.track.params = io::read_track_file(std::string(RAILFLEX_SOURCE_DIR) +
                                       "/cases/tracks/zhai-ballasted-0.6.toml");
  c.track.params.sleeper_count = sleepers;
  c.track.params.ends.length = end_zone;
  c.start_position = 0.5 * (sleepers + 1) * c.track.params.sleeper_spacing;
  return c;
}

// IDA options with the tolerance rule of `railflex run` (run/system_factory.cpp): atol on
// the positions q and s, atol * 2 pi * 1 kHz on the velocities v (the velocity of a
// displacement atol at 1 kHz), algebraic unknowns out of the error test. A uniform atol
// on v (e.g. 1e-10 m/s, rad/s) makes IDA resolve nm/s vibrations of the FE rail's
// highest mesh modes (rotational rail DOFs dominate the error): 10x the steps
// (docs/coupled-model.md, "Contact events").
inline solvers::IntegratorOptions coupled_ida_options(const model::VehicleTrackSystem& sys,
                                                      double rtol, double atol) {
  solvers::IntegratorOptions o;
  o.rtol = rtol, o.atol = atol;
  o.error_control = solvers::ErrorControl::ExcludeAlgebraic;
  o.atol_vector.assign(sys.size(), atol);
  for (int i = sys.num_q(); i < 2 * sys.num_q(); ++i)
    o.atol_vector[static_cast<std::size_t>(i)] = atol * 2 * M_PI * 1000;
  return o;
}

}  // namespace railflex::test
