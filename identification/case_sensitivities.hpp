#pragma once
// The coupled system of a case as a model::ParametricDae (docs/identification.md, "Forward
// sensitivities"): a parameter is a case key, so it changes the model's configuration (case key
// -> model::SystemConfig -> M, C, K, contact, static start state). Its residual derivative comes
// from a second system built at theta + h_j e_j, evaluated at the same (t, y, y'):
//
//   F_theta_j(t, y, y') = (F(t, y, y'; theta + h_j e_j) - F(t, y, y'; theta)) / h_j,
//
// with h_j = 1e-6 |theta_j| (a forward difference: the residual is linear in a stiffness or a
// damping, quadratic in a modal frequency: 1e-6 relative truncation at worst, round-off ~1e-10).
// The start state's sensitivity comes from the static equilibria at theta -+ h0_j e_j,
// dy0/dtheta_j = (y0(theta + h0_j e_j) - y0(theta - h0_j e_j)) / 2 h0_j, h0_j = 1e-4 |theta_j|:
// a forward difference leaves an O(h) error that the stiff contact turns into a spurious start
// acceleration (measured: 1.7 % of the Jacobian of a primary stiffness with h = 1e-6, 155 % with
// 1e-4; central: below 1e-3).
// The perturbed systems follow the base system's discrete state: every step_completed(),
// prepare_jacobian() and initial_guess() reaches them too.

#include <memory>
#include <vector>

#include "model/dae/parametric_dae.hpp"
#include "model/system/vehicle_track_system.hpp"

namespace railflex::identification {

class CaseParametricDae final : public model::ParametricDae {
 public:
  // perturbed[j]: the system at theta + h[j] e_j; s0[j]: dy0/dtheta_j; scale[j]: |theta_j|.
  CaseParametricDae(std::unique_ptr<model::VehicleTrackSystem> base,
                    std::vector<std::unique_ptr<model::VehicleTrackSystem>> perturbed,
                    std::vector<double> h, std::vector<std::vector<double>> s0,
                    std::vector<double> scale);
  ~CaseParametricDae() override;

  model::DaeSystem& system() override;
  std::size_t num_parameters() const override { return perturbed_.size(); }
  double parameter_scale(std::size_t j) const override { return scale_[j]; }
  bool parameter_residual(std::size_t j, double t, std::span<const double> y,
                          std::span<const double> yp, std::span<const double> res,
                          std::span<double> out) override;
  void initial_sensitivity(std::size_t j, std::span<double> s, std::span<double> sp) override;
  // F = [q' - v; M v' + ...; g]: dF/dy' = diag(I, M, 0) with the constant assembled M
  // (model/system/vehicle_track_system.hpp).
  bool constant_derivative_jacobian() const override { return true; }

  // d out / d theta_j at (t, y, y') with the state's sensitivities (s, s'): a central
  // difference of the outputs along (s, s') plus the perturbed system's outputs at the same
  // state. out0: the outputs at (t, y, y'). `floor`: magnitude floors of the unknowns (the
  // perturbation moves each by at most 1e-6 of |y_i| + floor_i).
  void output_sensitivity(std::size_t j, double t, std::span<const double> y,
                          std::span<const double> yp, std::span<const double> s,
                          std::span<const double> sp, std::span<const double> out0,
                          std::span<const double> floor, std::span<double> dout);

  const model::VehicleTrackSystem& base() const { return *base_; }

 private:
  class Mirror;  // the DaeSystem the integrator drives
  std::unique_ptr<model::VehicleTrackSystem> base_;
  std::vector<std::unique_ptr<model::VehicleTrackSystem>> perturbed_;
  std::vector<double> h_, scale_;
  std::vector<std::vector<double>> s0_;
  std::unique_ptr<Mirror> mirror_;
  std::vector<double> ya_, ypa_, oa_, ob_;  // scratch
};

}  // namespace railflex::identification
