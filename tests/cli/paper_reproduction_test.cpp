// The paper's flexible-wheelset effect that needs an asymmetric excitation
// (docs/paper-reproduction.md): Zhong et al. (2016, §3.3, Fig. 12) find Model IV's lateral
// forces far above Model I's at 200-250 km/h under IRR-I, where the passing frequency
// V / 0.25 m lies near the second bending frequency f_b2. That mode is antisymmetric: an
// irregularity on both rails in phase cannot excite it in a left/right-symmetric model, the same
// wave on one rail can.

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace fs = std::filesystem;
using railflex::testing::cli_scratch_dir;
using railflex::testing::read_csv;
using railflex::testing::run_cli;

namespace {

// Amplitude of the line at f0 [Hz] of a channel of timeseries.csv over t >= t_from: the Hann-
// windowed discrete-time Fourier transform at f0, 2 |sum w x e^(-i 2 pi f0 t)| / sum w (exact
// for a sine at f0 far from other lines; the window's side lobes fall as 1/f^3).
double line_amplitude(const fs::path& run_dir, const std::string& channel, double t_from,
                      double f0) {
  const auto rows = read_csv(run_dir / "timeseries.csv");
  REQUIRE(rows.size() > 2);
  std::size_t col = 0;
  while (col < rows[0].size() && rows[0][col].rfind(channel + " ", 0) != 0 &&
         rows[0][col] != channel)
    ++col;
  REQUIRE(col < rows[0].size());
  std::vector<double> t, x;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double tk = std::stod(rows[k][0]);
    if (tk < t_from) continue;
    t.push_back(tk);
    x.push_back(std::stod(rows[k][col]));
  }
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double re = 0.0, im = 0.0, wsum = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double w =
        0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / (n - 1)));
    const double a = 2.0 * std::numbers::pi * f0 * t[k];
    re += w * (x[k] - mean) * std::cos(a);
    im -= w * (x[k] - mean) * std::sin(a);
    wsum += w;
  }
  return 2.0 * std::hypot(re, im) / wsum;
}

fs::path run_irr1(int model, const std::string& rails) {
  const fs::path out =
      cli_scratch_dir() / ("paper-irr1-200-" + rails + "-m" + std::to_string(model));
  const std::string args =
      std::string("run ") + RAILFLEX_SOURCE_DIR + "/cases/paper/irr1-300-model" +
      std::to_string(model) + ".toml --quiet --out " + out.string() +
      " --set run.speed=55.55555555555556 --set irregularity.irr1.rails=\"" + rails + "\"";
  const auto r = run_cli(args);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return out;
}

}  // namespace

TEST_CASE("paper: IRR-I on one rail excites the second bending mode at 200 km/h",
          "[.][slow][cli][paper]") {
  const double speed = 200.0 / 3.6, f_irr = speed / 0.25;  // 222.2 Hz, near f_b2 = 208.6 Hz
  const double t_from = 0.2;                               // the cases' run.transient
  const std::string ch = "w1r_lateral_force";              // the wheel on the smooth rail
  const double left1 = line_amplitude(run_irr1(1, "left"), ch, t_from, f_irr);
  const double left4 = line_amplitude(run_irr1(4, "left"), ch, t_from, f_irr);
  const double both1 = line_amplitude(run_irr1(1, "both"), ch, t_from, f_irr);
  const double both4 = line_amplitude(run_irr1(4, "both"), ch, t_from, f_irr);
  INFO("line at V/lambda: left " << left1 << " -> " << left4 << " N, both " << both1 << " -> "
                                 << both4 << " N");
  // One rail: the antisymmetric mode near resonance multiplies the far wheel's lateral force
  // (measured 12x: 3.6 N -> 41 N). Symmetric excitation: no antisymmetric response, and Model
  // IV's symmetric modes (f_b1 = 115 Hz, f_b3 = 342 Hz) are far from 222 Hz (measured 1.5x). The
  // thresholds (5x, 2x) separate the two by a wide margin, so they hold whatever the mesh or
  // contact refinements do to the amplitudes.
  CHECK(left4 > 5.0 * left1);
  CHECK(both4 < 2.0 * both1);
}
