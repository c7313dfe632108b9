#pragma once
// Harmonic irregularity with optional cosine fade-in (docs/excitations.md):
//   r(x) = A w(s) sin(2 pi s / lambda + phase),  s = x - x_start,  r = 0 for s < 0,
//   w(s) = (1 - cos(pi s / L_f)) / 2 for 0 <= s < L_f, else 1        (L_f = 0: no fade-in)
//   r'(x) = A [w'(s) sin(.) + w(s) (2 pi / lambda) cos(.)],  w'(s) = pi/(2 L_f) sin(pi s / L_f)
// The fade-in makes r and r' continuous at x_start (phase 0) and at x_start + L_f.
// r is the value of one track component (vertical, alignment, cross-level, gauge; rule of
// irregularity.hpp), or, with a single rail, the vertical/lateral offset of that rail only.

#include "model/excitation/irregularity.hpp"

namespace railflex::model {

struct HarmonicParams {
  double wavelength = 0;  // m, > 0
  double amplitude = 0;   // m (semi-amplitude of r)
  Component component = Component::kVertical;
  Rails rails = Rails::kBoth;  // kLeft/kRight only for vertical and alignment
  double x_start = 0;          // m
  double fade_in = 0;          // m, >= 0
  double phase = 0;            // rad
};

class HarmonicIrregularity final : public Irregularity {
 public:
  explicit HarmonicIrregularity(const HarmonicParams& p);  // std::invalid_argument on bad input
  void add_to(double x, RailOffsets& out) const noexcept override;
  // r(x) and r'(x) of the formula above.
  void value(double x, double& r, double& dr) const noexcept;
  const HarmonicParams& params() const { return p_; }

 private:
  HarmonicParams p_;
  double k_;  // 2 pi / lambda
};

}  // namespace railflex::model
