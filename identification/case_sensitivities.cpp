#include "identification/case_sensitivities.hpp"

#include <algorithm>
#include <cmath>

namespace railflex::identification {

// The base system as the integrator sees it; whatever advances the base's discrete state
// (step_completed, prepare_jacobian, initial_guess) advances the perturbed systems too.
class CaseParametricDae::Mirror final : public model::DaeSystem {
 public:
  explicit Mirror(CaseParametricDae& owner) : o_(owner), base_(*owner.base_) {}

  std::size_t size() const override { return base_.size(); }
  const model::SparsityPattern& jacobian_pattern() const override {
    return base_.jacobian_pattern();
  }
  std::uint64_t pattern_revision() const override { return base_.pattern_revision(); }
  bool has_jacobian() const override { return base_.has_jacobian(); }
  std::size_t num_roots() const override { return base_.num_roots(); }
  std::size_t second_order_positions() const override { return base_.second_order_positions(); }
  bool second_order_methods_apply() const override { return base_.second_order_methods_apply(); }
  std::vector<std::string> output_names() const override { return base_.output_names(); }
  std::vector<std::string> output_units() const override { return base_.output_units(); }
  std::string variable_name(std::size_t i) const override { return base_.variable_name(i); }
  double initial_time() const override { return base_.initial_time(); }

 protected:
  bool do_residual(double t, std::span<const double> y, std::span<const double> yp,
                   std::span<double> res) override {
    return base_.residual(t, y, yp, res);
  }
  bool do_jacobian(double t, std::span<const double> y, std::span<const double> yp, double cj,
                   std::span<double> values) override {
    return base_.jacobian(t, y, yp, cj, values);
  }
  void do_prepare_jacobian(double t, std::span<const double> y) override {
    base_.prepare_jacobian(t, y);
    for (auto& p : o_.perturbed_) p->prepare_jacobian(t, y);
  }
  void do_variable_kinds(std::span<model::VariableKind> kinds) const override {
    base_.variable_kinds(kinds);
  }
  void do_initial_guess(std::span<double> y0, std::span<double> yp0) override {
    base_.initial_guess(y0, yp0);
    // The perturbed systems restore their initial discrete state as well (values discarded).
    std::vector<double> a(y0.size()), b(y0.size());
    for (auto& p : o_.perturbed_) p->initial_guess(a, b);
  }
  bool do_roots(double t, std::span<const double> y, std::span<const double> yp,
                std::span<double> g) const override {
    return base_.roots(t, y, yp, g);
  }
  model::EventAction do_handle_event(double t, std::span<double> y, std::span<double> yp,
                                     std::span<const int> direction) override {
    return base_.handle_event(t, y, yp, direction);
  }
  void do_outputs(double t, std::span<const double> y, std::span<const double> yp,
                  std::span<double> out) const override {
    base_.outputs(t, y, yp, out);
  }
  void do_step_completed(double t, std::span<const double> y, std::span<const double> yp) override {
    base_.step_completed(t, y, yp);
    for (auto& p : o_.perturbed_) p->step_completed(t, y, yp);
  }

 private:
  CaseParametricDae& o_;
  model::VehicleTrackSystem& base_;
};

CaseParametricDae::CaseParametricDae(
    std::unique_ptr<model::VehicleTrackSystem> base,
    std::vector<std::unique_ptr<model::VehicleTrackSystem>> perturbed, std::vector<double> h,
    std::vector<std::vector<double>> s0, std::vector<double> scale)
    : base_(std::move(base)),
      perturbed_(std::move(perturbed)),
      h_(std::move(h)),
      scale_(std::move(scale)),
      s0_(std::move(s0)) {
  mirror_ = std::make_unique<Mirror>(*this);
  const std::size_t n = base_->size();
  ya_.resize(n), ypa_.resize(n);
  const std::size_t m = base_->output_names().size();
  oa_.resize(m), ob_.resize(m);
}

CaseParametricDae::~CaseParametricDae() = default;

model::DaeSystem& CaseParametricDae::system() { return *mirror_; }

bool CaseParametricDae::parameter_residual(std::size_t j, double t, std::span<const double> y,
                                           std::span<const double> yp, std::span<const double> res,
                                           std::span<double> out) {
  if (!perturbed_[j]->residual(t, y, yp, out)) return false;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (out[i] - res[i]) / h_[j];
  return true;
}

void CaseParametricDae::initial_sensitivity(std::size_t j, std::span<double> s,
                                            std::span<double> sp) {
  std::copy(s0_[j].begin(), s0_[j].end(), s.begin());
  std::fill(sp.begin(), sp.end(), 0.0);
}

void CaseParametricDae::output_sensitivity(std::size_t j, double t, std::span<const double> y,
                                           std::span<const double> yp, std::span<const double> s,
                                           std::span<const double> sp, std::span<const double> out0,
                                           std::span<const double> floor, std::span<double> dout) {
  // d: each unknown moves by at most 1e-6 of its magnitude (central: truncation ~1e-12).
  double big = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i)
    big = std::max(big, std::abs(s[i]) / (std::abs(y[i]) + floor[i]));
  const double d = 1e-6 / std::max(big, 1e-300);
  for (std::size_t i = 0; i < y.size(); ++i) ya_[i] = y[i] + d * s[i], ypa_[i] = yp[i] + d * sp[i];
  base_->outputs(t, ya_, ypa_, oa_);
  for (std::size_t i = 0; i < y.size(); ++i) ya_[i] = y[i] - d * s[i], ypa_[i] = yp[i] - d * sp[i];
  base_->outputs(t, ya_, ypa_, ob_);
  for (std::size_t k = 0; k < dout.size(); ++k) dout[k] = (oa_[k] - ob_[k]) / (2 * d);
  perturbed_[j]->outputs(t, y, yp, oa_);
  for (std::size_t k = 0; k < dout.size(); ++k) dout[k] += (oa_[k] - out0[k]) / h_[j];
}

}  // namespace railflex::identification
