// The assembled ballasted track against beam-on-foundation theory, conservation
// laws and the periodic-support (pinned-pinned) estimate.

#include "model/track/track_model.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <set>

#include "io/track_file.hpp"
#include "model/track/receptance.hpp"

using namespace railflex::model;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

const char* kPreset = RAILFLEX_SOURCE_DIR "/cases/tracks/zhai-ballasted-0.6.toml";

// The preset without its (chosen) rail material damping: the tests below check Zhai's model
// as published, whose rail is undamped; the damping has its own test.
TrackParams preset(const std::vector<std::string>& overrides = {}) {
  std::vector<std::string> o{"rail.loss_factor=0.0"};
  o.insert(o.end(), overrides.begin(), overrides.end());
  return railflex::io::read_track_file(kPreset, o);
}

// First-branch simply supported Timoshenko frequency of a span L (Hz), from
// (kGA k^2 - rhoA w^2)(EI k^2 + kGA - rhoI w^2) = (kGA k)^2, k = pi / L.
double timoshenko_pinned_pinned_hz(double ei, double kga, double rho_a, double rho_i, double len) {
  const double k = std::numbers::pi / len;
  const double a = rho_a * rho_i;
  const double b = -(rho_a * (ei * k * k + kga) + rho_i * kga * k * k);
  const double c = kga * k * k * (ei * k * k + kga) - kga * kga * k * k;
  return std::sqrt((-b - std::sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * std::numbers::pi);
}

// Frequency of the largest |alpha| in [lo, hi] by a grid search then golden section.
double peak_frequency(const TrackModel& t, double x, ReceptanceDirection dir, double lo,
                      double hi) {
  std::vector<double> f;
  for (double v = lo; v <= hi; v += 10.0) f.push_back(v);
  const auto a = point_receptance(t, Rail::left, x, dir, f);
  std::size_t best = 0;
  for (std::size_t i = 1; i < a.size(); ++i)
    if (std::abs(a[i]) > std::abs(a[best])) best = i;
  double l = f[best] - 10.0, r = f[best] + 10.0;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  auto mag = [&](double v) { return std::abs(point_receptance(t, Rail::left, x, dir, {v})[0]); };
  while (r - l > 0.2) {
    const double m1 = r - g * (r - l), m2 = l + g * (r - l);
    if (mag(m1) > mag(m2))
      r = m2;
    else
      l = m1;
  }
  return 0.5 * (l + r);
}

}  // namespace

TEST_CASE("track: rail on dense supports matches a beam on a Winkler foundation") {
  // Supports every 5 cm with the Zhai preset's series stiffness per metre kept
  // (pad, ballast, subgrade scaled by s / 0.6), no ballast shear coupling, load P
  // on both rails above the central sleeper. beta s = 0.07, so the supports are
  // effectively continuous.
  const double s = 0.05, scale = s / 0.6, load = 1.0e5;
  auto ov = [&](const char* key, double v) { return std::string(key) + "=" + std::to_string(v); };
  const TrackParams base = preset();
  for (bool shear : {false, true}) {
    std::vector<std::string> o{ov("sleeper.spacing", s),
                               "rail.elements_per_bay=1",
                               "sleeper.count=399",
                               ov("pad.kz", base.pad_vertical.k * scale),
                               ov("ballast.kz", base.ballast_vertical.k * scale),
                               ov("subgrade.kz", base.subgrade.k * scale),
                               "ballast.shear_k=0.0",
                               "ends.damping_zone_length=1.0"};
    // The Euler-Bernoulli rail option (Phi = 0, no rotary inertia).
    if (!shear) o.push_back("rail.beam=euler-bernoulli");
    const TrackModel t(preset(o));
    Eigen::VectorXd f = Eigen::VectorXd::Zero(t.size());
    const double xc = central_sleeper_x(t);
    RailPoint p;
    for (Rail r : {Rail::left, Rail::right}) {
      REQUIRE(t.rail_point(r, xc, p));
      Vector6d w = Vector6d::Zero();
      w(2) = load;
      TrackModel::add_load(p, w, f);
    }
    Eigen::SimplicialLDLT<SparseMatrixD> ldlt(t.stiffness());
    REQUIRE(ldlt.info() == Eigen::Success);
    const Eigen::VectorXd q = ldlt.solve(f);
    REQUIRE(t.rail_point(Rail::left, xc, p));
    const double w0 = TrackModel::section(p, q)(2);

    // Winkler modulus: the series stiffness of one seat per support spacing.
    const double kseat =
        1.0 / (1.0 / (base.pad_vertical.k * scale) + 1.0 / (base.ballast_vertical.k * scale) +
               1.0 / (base.subgrade.k * scale));
    const double kw = kseat / s;
    const RailSection& rs = base.rail;
    const double ei = rs.youngs_modulus * rs.i_vertical;
    double expected;
    if (!shear) {
      // Hetenyi (1946): w(0) = P beta / (2 k), beta = (k / 4EI)^(1/4).
      const double beta = std::pow(kw / (4.0 * ei), 0.25);
      expected = load * beta / (2.0 * kw);
    } else {
      // Timoshenko beam on a Winkler foundation: w, psi ~ e^{lambda x} with
      // EI lambda^4 - (k EI / kGA) lambda^2 + k = 0; psi = kGA lambda w / (kGA - EI lambda^2);
      // at x = 0+: psi = 0 (symmetry), kGA (w' - psi) = -P/2.
      using C = std::complex<double>;
      const double kga = rs.shear_coefficient_vertical * rs.youngs_modulus /
                         (2 * (1 + rs.poisson_ratio)) * rs.area;
      const C bq = -kw * ei / kga, disc = std::sqrt(C(bq * bq - 4.0 * ei * kw));
      C lam[2];
      const C l2a = (-bq + disc) / (2.0 * ei);
      lam[0] = -std::sqrt(l2a);
      lam[1] = std::conj(lam[0]);
      if (lam[0].real() > 0) lam[0] = -lam[0], lam[1] = -lam[1];
      C psi[2];
      for (int i = 0; i < 2; ++i) psi[i] = kga * lam[i] / (kga - ei * lam[i] * lam[i]);
      // [psi0 psi1; lam0-psi0 lam1-psi1] a = [0; -P/(2 kGA)]
      const C det = psi[0] * (lam[1] - psi[1]) - psi[1] * (lam[0] - psi[0]);
      const C rhs = -load / (2.0 * kga);
      const C a0 = (-psi[1] * rhs) / det, a1 = (psi[0] * rhs) / det;
      expected = (a0 + a1).real();
    }
    INFO((shear ? "Timoshenko" : "Euler-Bernoulli")
         << ": FE " << w0 << " m, Winkler " << expected << " m");
    // 2 %: the acceptance tolerance for dense supports (discreteness beta s = 0.07 and
    // the sleeper/ballast masses play no role statically).
    CHECK_THAT(w0, WithinRel(expected, 0.02));
  }
}

TEST_CASE("track: total mass, rigid-body energies and symmetric matrices") {
  const TrackParams prm = preset({"sleeper.count=40", "ends.damping_zone_length=3.0"});
  const TrackModel t(prm);
  const TrackLayout& lay = t.layout();
  const SparseMatrixD& m = t.mass();
  // Exact symmetry (assembled from symmetric blocks and g g^T springs).
  for (const SparseMatrixD* a : {&t.mass(), &t.damping(), &t.stiffness()}) {
    const SparseMatrixD d = SparseMatrixD(a->transpose()) - *a;
    CHECK(d.norm() <= 1e-14 * a->norm());  // round-off only
  }
  const int ns = prm.sleeper_count;
  const double rail_len = prm.sleeper_spacing * (ns + 1);
  const double mr = prm.rail.mass_per_length;
  const double b = prm.rail_half_spacing;

  Eigen::VectorXd uz = Eigen::VectorXd::Zero(t.size()), uy = uz, ur = uz;
  for (int i : lay.slice("rail.l.z")) uz(i) = 1.0;
  for (int i : lay.slice("rail.r.z")) uz(i) = 1.0;
  for (int i : lay.slice("sleeper.z")) uz(i) = 1.0;
  for (int i : lay.slice("ballast")) uz(i) = 1.0;
  for (int i : lay.slice("rail.l.y")) uy(i) = 1.0;
  for (int i : lay.slice("rail.r.y")) uy(i) = 1.0;
  for (int i : lay.slice("sleeper.y")) uy(i) = 1.0;
  // Rigid roll theta = 1 about the track axis (small rotation: dz = y theta).
  for (int n = 0; n < lay.rail_node_count(); ++n) {
    ur(lay.rail_dof(Rail::left, n, RailDof::z)) = -b;
    ur(lay.rail_dof(Rail::right, n, RailDof::z)) = b;
    ur(lay.rail_dof(Rail::left, n, RailDof::roll)) = 1.0;
    ur(lay.rail_dof(Rail::right, n, RailDof::roll)) = 1.0;
  }
  for (int j = 0; j < ns; ++j) {
    ur(lay.sleeper_dof(j, SleeperDof::roll)) = 1.0;
    ur(lay.ballast_dof(j, Rail::left)) = -b;
    ur(lay.ballast_dof(j, Rail::right)) = b;
  }
  // Conservation of mass: translations carry the total mass (rail + sleepers +
  // ballast; ballast blocks move only vertically). 1e-12: round-off.
  CHECK_THAT(uz.dot(m * uz),
             WithinRel(2 * mr * rail_len + ns * (prm.sleeper_mass + 2 * prm.ballast_mass), 1e-12));
  CHECK_THAT(uy.dot(m * uy), WithinRel(2 * mr * rail_len + ns * prm.sleeper_mass, 1e-12));
  const double rho_ip = mr / prm.rail.area * prm.rail.polar_moment;
  CHECK_THAT(ur.dot(m * ur),
             WithinRel(2 * (mr * b * b + rho_ip) * rail_len +
                           ns * (prm.sleeper_roll_inertia + 2 * prm.ballast_mass * b * b),
                       1e-12));
  // A rigid vertical translation stretches only the subgrade springs:
  // u^T K u = 2 N k_f; the lateral one only the lateral ballast: N k_by.
  CHECK_THAT(uz.dot(t.stiffness() * uz), WithinRel(2.0 * ns * prm.subgrade.k, 1e-9));
  CHECK_THAT(uy.dot(t.stiffness() * uy), WithinRel(ns * prm.ballast_lateral.k, 1e-9));
  CHECK_THAT(t.rigid_mass_z(), WithinRel(uz.dot(m * uz), 1e-12));
  CHECK_THAT(t.rigid_mass_y(), WithinRel(uy.dot(m * uy), 1e-12));
}

TEST_CASE("track: DOF layout is named, complete and banded") {
  const TrackModel t(preset({"sleeper.count=20", "ends.damping_zone_length=2.0"}));
  const TrackLayout& lay = t.layout();
  std::set<int> all;
  std::size_t total = 0;
  for (const char* s : {"rail.l", "rail.r", "sleeper", "ballast"}) {
    const auto v = lay.slice(s);
    total += v.size();
    all.insert(v.begin(), v.end());
  }
  CHECK(total == static_cast<std::size_t>(t.size()));       // disjoint
  CHECK(all.size() == static_cast<std::size_t>(t.size()));  // and complete
  CHECK(lay.slice("rail").size() == 2u * 6u * lay.rail_node_count());
  CHECK(lay.dof_name(lay.rail_dof(Rail::right, 7, RailDof::dz_dx)) == "rail.r.7.dz_dx");
  CHECK(lay.dof_name(lay.sleeper_dof(3, SleeperDof::roll)) == "sleeper.3.roll");
  CHECK(lay.dof_name(lay.ballast_dof(4, Rail::left)) == "ballast.4.l");
  CHECK_THROWS_AS(lay.slice("rails.x"), std::invalid_argument);
  // Bandwidth: stations are numbered along x; the widest coupling is the ballast
  // shear spring between adjacent sleepers, one bay = 17 + 12 (n_e - 1) DOFs.
  const SparseMatrixD& k = t.stiffness();
  int band = 0;
  for (int c = 0; c < k.outerSize(); ++c)
    for (SparseMatrixD::InnerIterator it(k, c); it; ++it)
      band = std::max(band, static_cast<int>(std::abs(it.row() - it.col())));
  CHECK(band <= 17 + 12 * (lay.elements_per_bay() - 1));
}

TEST_CASE("track: load and interpolation operators are exact transposes") {
  const TrackModel t(preset({"sleeper.count=10", "ends.damping_zone_length=1.0"}));
  const int n = t.size();
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double len = t.layout().rail_length(), le = t.layout().element_length();
  std::vector<double> xs{0.0, le, 3 * le, 0.37 * len, 0.5 * len + 1e-13, len};
  for (int i = 0; i < 10; ++i) xs.push_back(0.5 * (u(gen) + 1.0) * len);
  for (Rail r : {Rail::left, Rail::right}) {
    for (double x : xs) {
      RailPoint p;
      REQUIRE(t.rail_point(r, x, p));
      // Interpolation matrix column by column (unit DOF vectors) vs the load
      // vectors of unit wrenches: H_interp(i, j) == f_j(i) exactly.
      for (int row = 0; row < 6; ++row) {
        Vector6d w = Vector6d::Zero();
        w(row) = 1.0;
        Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
        TrackModel::add_load(p, w, f);
        for (int k = 0; k < kRailPointDofs; ++k) {
          Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
          e(p.dofs[k]) = 1.0;
          CHECK(TrackModel::section(p, e)(row) == f(p.dofs[k]));
        }
        Eigen::VectorXd outside = f;  // the load touches only the point's 10 DOFs
        for (int k = 0; k < kRailPointDofs; ++k) outside(p.dofs[k]) = 0.0;
        CHECK(outside.cwiseAbs().maxCoeff() == 0.0);
      }
      // Random states and wrenches: W . (H q) = (H^T W) . q (virtual work), 1e-12 round-off.
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q(i) = u(gen);
      Vector6d w;
      for (int i = 0; i < 6; ++i) w(i) = u(gen);
      Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
      TrackModel::add_load(p, w, f);
      CHECK_THAT(w.dot(TrackModel::section(p, q)), WithinAbs(f.dot(q), 1e-12));
    }
  }
}

TEST_CASE("track: interpolation reproduces nodal values and rigid motions of the rail") {
  const TrackModel t(preset({"sleeper.count=10", "ends.damping_zone_length=1.0"}));
  const TrackLayout& lay = t.layout();
  // Rigid rail motion: w = a + b x, dz_dx = b; v = c + d x, dy_dx = d; roll = e.
  // The beam shape functions contain these exactly (independent of Phi), and
  // pitch = -dw/dx, yaw = dv/dx in the right-handed z-down frame.
  const double a = 1e-3, b = 2e-4, c = -5e-4, d = 3e-4, e = 1e-3;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(t.size());
  for (int n = 0; n < lay.rail_node_count(); ++n) {
    const double x = lay.node_x(n);
    q(lay.rail_dof(Rail::right, n, RailDof::z)) = a + b * x;
    q(lay.rail_dof(Rail::right, n, RailDof::dz_dx)) = b;
    q(lay.rail_dof(Rail::right, n, RailDof::y)) = c + d * x;
    q(lay.rail_dof(Rail::right, n, RailDof::dy_dx)) = d;
    q(lay.rail_dof(Rail::right, n, RailDof::roll)) = e;
  }
  for (double x : {0.0, 0.1234, 2.0, 3.33, lay.rail_length()}) {
    RailPoint p;
    REQUIRE(t.rail_point(Rail::right, x, p));
    const Vector6d s = TrackModel::section(p, q);
    // 1e-15 absolute on values ~1e-3: round-off.
    CHECK_THAT(s(0), WithinAbs(0.0, 1e-15));
    CHECK_THAT(s(1), WithinAbs(c + d * x, 1e-15));
    CHECK_THAT(s(2), WithinAbs(a + b * x, 1e-15));
    CHECK_THAT(s(3), WithinAbs(e, 1e-15));
    CHECK_THAT(s(4), WithinAbs(-b, 1e-15));
    CHECK_THAT(s(5), WithinAbs(d, 1e-15));
  }
  RailPoint p;
  CHECK_FALSE(t.rail_point(Rail::left, -0.01, p));
  CHECK_FALSE(t.rail_point(Rail::left, lay.rail_length() + 0.01, p));
}

TEST_CASE("track: the node window holds the contact element and its neighbours") {
  const TrackModel t(preset({"sleeper.count=10", "ends.damping_zone_length=1.0"}));
  const double le = t.layout().element_length();
  const double x = 10.5 * le;  // inside element 10
  const NodeWindow w = t.node_window(Rail::right, x, 3);
  CHECK(w.first_node == 7);
  CHECK(w.last_node == 14);
  CHECK(w.contains(x));
  CHECK(w.contains(7 * le));
  CHECK_FALSE(w.contains(14.01 * le));
  std::vector<int> dofs;
  t.window_dofs(w, dofs);
  CHECK(dofs.size() == static_cast<std::size_t>(w.dof_count()));
  // Every DOF the operator at any x inside the window touches is in the window (a point
  // load and a patch of 5 mm, which reaches over a node into the next element).
  for (double patch : {0.0, 0.005})
    for (double xx = w.x_min + 1.01 * patch; xx <= w.x_max - 1.01 * patch; xx += 0.05 * le) {
      RailPoint p;
      REQUIRE(t.rail_point(Rail::right, xx, p, 0, patch));
      INFO("x / le = " << xx / le << ", patch " << patch << ", first node " << p.first_node
                       << ", dofs " << p.dof_count);
      for (int k = 0; k < p.dof_count; ++k)
        CHECK(std::find(dofs.begin(), dofs.end(), p.dofs[static_cast<std::size_t>(k)]) !=
              dofs.end());
      for (int k = p.dof_count; k < kRailPointDofs; ++k)  // the rest carry no weight
        CHECK(p.h.col(k).norm() == 0.0);
    }
  const NodeWindow w0 = t.node_window(Rail::left, 0.0, 3);  // clipped at the rail end
  CHECK(w0.first_node == 0);
  CHECK(w0.last_node == 4);
}

TEST_CASE("track: pinned-pinned resonance of a 0.6 m bay matches the Timoshenko estimate") {
  // At the pinned-pinned frequency the rail bends with nodes at the sleepers, so
  // a simply supported 0.6 m Timoshenko span predicts it (docs/references.md §R7.2:
  // Euler-Bernoulli 1442 Hz is far too high). The peak of the midspan receptance
  // must lie within 5 % (acceptance tolerance) of that estimate.
  const TrackModel t(preset({"sleeper.count=60", "ends.damping_zone_length=10.0"}));
  const RailSection& r = t.params().rail;
  const double g = r.youngs_modulus / (2 * (1 + r.poisson_ratio)), rho = r.mass_per_length / r.area;
  const double f_tim = timoshenko_pinned_pinned_hz(r.youngs_modulus * r.i_vertical,
                                                   r.shear_coefficient_vertical * g * r.area,
                                                   r.mass_per_length, rho * r.i_vertical, 0.6);
  const double f_eb = std::numbers::pi / (2 * 0.36) *
                      std::sqrt(r.youngs_modulus * r.i_vertical / r.mass_per_length);
  CHECK_THAT(f_eb, WithinRel(1442.0, 0.001));  // docs/references.md §R7.2 (rounded to 1 Hz)
  const double f_fe =
      peak_frequency(t, central_midspan_x(t), ReceptanceDirection::vertical, 700, 1600);
  INFO("pinned-pinned: FE midspan peak " << f_fe << " Hz, Timoshenko " << f_tim << " Hz, EB "
                                         << f_eb);
  CHECK_THAT(f_fe, WithinRel(f_tim, 0.05));
  // Above the sleeper the receptance has its minimum near the same frequency
  // (the rail is nearly pinned there).
  std::vector<double> f;
  for (double v = 700; v <= 1600; v += 5) f.push_back(v);
  const auto a =
      point_receptance(t, Rail::left, central_sleeper_x(t), ReceptanceDirection::vertical, f);
  std::size_t imin = 0;
  for (std::size_t i = 1; i < a.size(); ++i)
    if (std::abs(a[i]) < std::abs(a[imin])) imin = i;
  CHECK_THAT(f[imin], WithinRel(f_tim, 0.05));  // same 5 % band

  // Refinement: with 12 elements per bay the FE discretisation error (h^2, ~1.9 %
  // at the default 3 per bay) drops 16x, so the peak must come within 0.5 % (the
  // remainder: the pads are not ideal pins, and the 0.2 Hz search tolerance).
  const TrackModel fine(
      preset({"sleeper.count=40", "ends.damping_zone_length=6.0", "rail.element_length=0.05"}));
  const double f_fine =
      peak_frequency(fine, central_midspan_x(fine), ReceptanceDirection::vertical, 1000, 1150);
  INFO("refined: FE " << f_fine << " Hz");
  CHECK_THAT(f_fine, WithinRel(f_tim, 0.005));

  // Lateral: the same estimate with the lateral bending properties (the pad
  // acts at the foot, but at pinned-pinned the rail barely moves at the seats).
  const double f_tim_lat = timoshenko_pinned_pinned_hz(r.youngs_modulus * r.i_lateral,
                                                       r.shear_coefficient_lateral * g * r.area,
                                                       r.mass_per_length, rho * r.i_lateral, 0.6);
  const double f_fe_lat =
      peak_frequency(t, central_midspan_x(t), ReceptanceDirection::lateral, 400, 600);
  INFO("lateral pinned-pinned: FE " << f_fe_lat << " Hz, Timoshenko " << f_tim_lat << " Hz");
  CHECK_THAT(f_fe_lat, WithinRel(f_tim_lat, 0.05));  // 5 %, as vertically
}

TEST_CASE("track: graded damping zones suppress end reflections") {
  // Reference: a 3x longer track with zones. The central midspan receptance of a
  // 60 m track must match it with graded end zones, and must not with free ends:
  // that is the demonstration that the zones absorb the outgoing waves. The pad
  // damping is lowered 10x so that waves reach the ends at all (with the preset
  // damping even free ends reflect < 1e-7 back to the centre). The pinned-pinned
  // band 950-1250 Hz is excluded: there the group velocity vanishes, the
  // response is a standing wave over many bays and its peak height depends on
  // the length of undamped rail, not on reflections (docs/track.md).
  std::vector<double> f;
  for (double v = 150; v <= 3000; v += 30)
    if (v < 950 || v > 1250) f.push_back(v);
  const std::vector<std::string> light{"pad.cz=7.5e3", "pad.cy=1.1e4"};
  auto with = [&](const char* count, const char* zone, const char* cmax) {
    std::vector<std::string> o = light;
    o.insert(o.end(), {count, zone, cmax});
    return o;
  };
  const TrackModel ref(
      preset(with("sleeper.count=300", "ends.damping_zone_length=20.0", "ends.max_damping=2.0e5")));
  const auto b =
      point_receptance(ref, Rail::left, central_midspan_x(ref), ReceptanceDirection::vertical, f);
  auto max_error = [&](const char* zone, const char* cmax) {
    const TrackModel t(preset(with("sleeper.count=100", zone, cmax)));
    const auto a =
        point_receptance(t, Rail::left, central_midspan_x(t), ReceptanceDirection::vertical, f);
    double e = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      e = std::max(e, std::abs(a[i] - b[i]) / std::abs(b[i]));
    return e;
  };
  const double e_zone = max_error("ends.damping_zone_length=20.0", "ends.max_damping=2.0e5");
  const double e_free = max_error("ends.damping_zone_length=0.0", "ends.max_damping=0.0");
  INFO("max relative deviation from the long track: zones " << e_zone << ", free ends " << e_free);
  CHECK(e_zone < 2e-3);         // 0.2 %: invisible on a log receptance plot
  CHECK(e_free > 10 * e_zone);  // the zones are what removes the reflections
  CHECK(e_free > 0.02);         // and without them the reflections are plainly visible
}

TEST_CASE("track: support springs store the energy of Zhai's spring layout") {
  // Move one sleeper (z, roll, y) and its two ballast blocks, everything else at
  // rest, and compare u^T K u with the energies of the individual springs written
  // out by hand from the model description (docs/track.md): this checks every
  // lever arm and sign of the support coupling independently of the assembly.
  const TrackParams p = preset(
      {"sleeper.count=9", "ends.damping_zone_length=1.0", "ballast.transverse_shear_k=3.0e7"});
  const TrackModel t(p);
  const TrackLayout& lay = t.layout();
  const int j = 4;
  const double zs = 1.0e-3, roll = 2.0e-3, ys = -0.7e-3, zl = 0.4e-3, zr = -0.3e-3;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(t.size());
  u(lay.sleeper_dof(j, SleeperDof::z)) = zs;
  u(lay.sleeper_dof(j, SleeperDof::roll)) = roll;
  u(lay.sleeper_dof(j, SleeperDof::y)) = ys;
  u(lay.ballast_dof(j, Rail::left)) = zl;
  u(lay.ballast_dof(j, Rail::right)) = zr;
  const double b = p.rail_half_spacing;
  double e2 = 0.0;  // twice the stored energy
  for (auto [yr, zb] : {std::pair{-b, zl}, std::pair{b, zr}}) {
    const double seat = zs + yr * roll;    // seat moves dz = y * roll
    e2 += p.pad_vertical.k * seat * seat;  // rail at rest above
    e2 += p.pad_lateral.k * ys * ys;       // foot at rest, sleeper moved
    e2 += p.pad_roll.k * roll * roll;      // rail roll 0, sleeper roll
    e2 += p.ballast_vertical.k * (seat - zb) * (seat - zb);
    e2 += p.subgrade.k * zb * zb;
    e2 += 2.0 * p.ballast_shear.k * zb * zb;  // two neighbours at rest
  }
  e2 += p.ballast_shear_transverse.k * (zl - zr) * (zl - zr);
  e2 += p.ballast_lateral.k * ys * ys;
  CHECK_THAT(u.dot(t.stiffness() * u), WithinRel(e2, 1e-12));  // round-off

  // The rail foot: lateral v and roll at the sleeper node stretch the lateral pad
  // by v - h roll (foot h below the axis); the bending and torsion elements add
  // their own energy, so compare the pad part through the cross term with y_s.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(t.size()), c = a;
  const int node = lay.sleeper_node(j);
  a(lay.rail_dof(Rail::right, node, RailDof::y)) = 1.0;
  a(lay.rail_dof(Rail::right, node, RailDof::roll)) = 1.0;
  c(lay.sleeper_dof(j, SleeperDof::y)) = 1.0;
  // a^T K c = -k_py (1 - h): the only spring linking the two is the lateral pad.
  CHECK_THAT(a.dot(t.stiffness() * c),
             WithinRel(-p.pad_lateral.k * (1.0 - p.rail.centroid_height), 1e-12));
}

TEST_CASE("track: the two rails respond alike (mirror symmetry)") {
  const TrackModel t(preset({"sleeper.count=30", "ends.damping_zone_length=5.0"}));
  const std::vector<double> f{20.0, 150.0, 700.0, 1500.0};
  for (auto dir : {ReceptanceDirection::vertical, ReceptanceDirection::lateral}) {
    const auto l = point_receptance(t, Rail::left, central_midspan_x(t), dir, f);
    const auto r = point_receptance(t, Rail::right, central_midspan_x(t), dir, f);
    for (std::size_t i = 0; i < f.size(); ++i)
      CHECK_THAT(std::abs(l[i] - r[i]),
                 WithinAbs(0.0, 1e-9 * std::abs(l[i])));  // round-off of the LU
  }
}

TEST_CASE("track: operators work on a track block embedded at an offset") {
  const TrackModel t(preset({"sleeper.count=10", "ends.damping_zone_length=1.0"}));
  const int offset = 17, n = t.size();
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(n), big = Eigen::VectorXd::Zero(n + offset + 5);
  for (int i = 0; i < n; ++i) big(offset + i) = q(i) = u(gen);
  RailPoint p0, p1;
  REQUIRE(t.rail_point(Rail::right, 2.345, p0));
  REQUIRE(t.rail_point(Rail::right, 2.345, p1, offset));
  // Same numbers, shifted indices: exact.
  CHECK((TrackModel::section(p0, q) - TrackModel::section(p1, big)).cwiseAbs().maxCoeff() == 0.0);
  std::vector<int> d0, d1;
  const NodeWindow w = t.node_window(Rail::right, 2.345, 2);
  t.window_dofs(w, d0);
  t.window_dofs(w, d1, offset);
  for (std::size_t i = 0; i < d0.size(); ++i) CHECK(d1[i] == d0[i] + offset);
}

TEST_CASE("track: dh/dx is the x-derivative of the interpolation") {
  const TrackModel t(preset({"sleeper.count=10", "ends.damping_zone_length=1.0"}));
  const double le = t.layout().element_length(), step = 1e-6 * le;
  for (double x : {0.3 * le, 2.5 * le, 7.77 * le}) {
    RailPoint p, pm, pp;
    REQUIRE(t.rail_point(Rail::left, x, p));
    REQUIRE(t.rail_point(Rail::left, x - step, pm));
    REQUIRE(t.rail_point(Rail::left, x + step, pp));
    REQUIRE(pm.element == pp.element);
    const Eigen::Matrix<double, 6, kRailPointDofs> fd = (pp.h - pm.h) / (2.0 * step);
    // 1e-6 relative: central-difference truncation ~ step^2 and round-off ~ eps / step.
    CHECK((fd - p.dh_dx).cwiseAbs().maxCoeff() < 1e-6 * p.dh_dx.cwiseAbs().maxCoeff());
  }
  // Shear strain w' - theta is constant along an element of the IIE (the shape
  // functions solve the static equations with no distributed load).
  Eigen::VectorXd q = Eigen::VectorXd::Random(t.size());
  RailPoint a, b;
  REQUIRE(t.rail_point(Rail::left, 4.1 * le, a));
  REQUIRE(t.rail_point(Rail::left, 4.9 * le, b));
  auto gamma = [&](const RailPoint& p) {
    Eigen::Matrix<double, kRailPointDofs, 1> ql;
    for (int i = 0; i < kRailPointDofs; ++i) ql(i) = q(p.dofs[i]);
    return (p.dh_dx.row(2) * ql)(0) + (p.h.row(4) * ql)(0);  // dw/dx - theta_z (pitch = -theta)
  };
  CHECK_THAT(gamma(a), WithinAbs(gamma(b), 1e-12));  // round-off
}

TEST_CASE("rail material damping is beta times the rail stiffness", "[track][damping]") {
  // C(eta) - C(0) = eta / (2 pi f_ref) K_rail, and K_rail = K(2E) - K(E) because the
  // Timoshenko and torsion element matrices are linear in E at fixed nu (supports do not
  // depend on E): an independent route to the rail-only stiffness.
  TrackParams p = preset({"sleeper.count=12", "ends.damping_zone_length=1.0"});
  const TrackModel undamped(p);
  p.rail_loss_factor = 0.02;  // Thompson (2009), Railway Noise and Vibration, ch. 3: ~0.02
  p.rail_loss_frequency = 1000.0;
  const TrackModel damped(p);
  TrackParams stiff = preset({"sleeper.count=12", "ends.damping_zone_length=1.0"});
  stiff.rail.youngs_modulus *= 2.0;
  const TrackModel doubled(stiff);
  const double beta = 0.02 / (2.0 * std::numbers::pi * 1000.0);
  const Eigen::MatrixXd dc =
      Eigen::MatrixXd(damped.damping()) - Eigen::MatrixXd(undamped.damping());
  const Eigen::MatrixXd krail =
      Eigen::MatrixXd(doubled.stiffness()) - Eigen::MatrixXd(undamped.stiffness());
  REQUIRE(krail.norm() > 0.0);
  // Round-off of sums of ~1e8..1e10 entries: 1e-9 of the norm.
  CHECK((dc - beta * krail).norm() < 1e-9 * (beta * krail).norm());
  // Rigid vertical translation of the whole track: no rail strain, no rail damping force.
  Eigen::VectorXd u = Eigen::VectorXd::Zero(damped.size());
  for (int i = 0; i < damped.layout().rail_node_count(); ++i)
    for (Rail r : {Rail::left, Rail::right}) u(damped.layout().rail_dof(r, i, RailDof::z)) = 1.0;
  CHECK((dc * u).norm() < 1e-9 * (beta * krail).norm());
}

TEST_CASE(
    "track: a load inside an element deflects the rail as the exact beam on discrete supports",
    "[track][moving-load]") {
  // With exact element stiffness and supports only at the nodes (sleepers), the nodal values of
  // a static FE solution are the exact beam-on-discrete-supports solution; between the nodes
  // the 2-node interpolation misses the loaded element's own deflection. Reference: the same
  // track meshed with a node at the load point (6 elements per bay for a load at the middle of
  // a 0.2 m element, 9 for a third of it), read at that node. The coarse mesh (3 per bay) adds
  // the element compliance: h q + C w must equal it to round-off.
  for (const char* beam : {"timoshenko", "euler-bernoulli"}) {
    for (const auto& [xi, fine] : {std::pair{0.5, 6}, std::pair{1.0 / 3.0, 9}}) {
      const std::string b = std::string("rail.beam=\"") + beam + "\"";
      auto solve = [&](int per_bay, double x, const Vector6d& w, bool with_compliance) {
        const TrackModel t(preset({"sleeper.count=30", "ends.damping_zone_length=2", b,
                                   "rail.elements_per_bay=" + std::to_string(per_bay)}));
        RailPoint p;
        REQUIRE(t.rail_point(Rail::right, x, p));
        Eigen::VectorXd f = Eigen::VectorXd::Zero(t.size());
        TrackModel::add_load(p, w, f);
        Eigen::SimplicialLDLT<SparseMatrixD> ldlt(t.stiffness());
        REQUIRE(ldlt.info() == Eigen::Success);
        const Eigen::VectorXd q = ldlt.solve(f);
        Vector6d pose = TrackModel::section(p, q);
        if (with_compliance) {
          LoadCompliance lc;
          t.load_compliance(p, lc);
          pose += lc.c * w;
        }
        return pose;
      };
      // A wheel's load on the rail axis: 70 kN down, 5 kN lateral, 300 N m roll, and the
      // moments of a 1 kN longitudinal force and of the lateral force acting 5 mm ahead.
      Vector6d w;
      w << 0.0, 5e3, 7e4, 300.0, 95.0, 25.0;
      // Sleeper 14 at x = 15 * 0.6 = 9.0 m; the element after it, at xi.
      const double x = 9.0 + 0.2 * xi;
      const Vector6d exact = solve(fine, x, w, false);
      const Vector6d coarse = solve(3, x, w, true);
      const Vector6d plain = solve(3, x, w, false);
      INFO(beam << ", xi = " << xi << ": exact " << exact.transpose() << "\n coarse+C "
                << coarse.transpose() << "\n coarse " << plain.transpose());
      for (int i = 1; i < 6; ++i)  // 1e-8: the round-off of the two sparse solves
        CHECK_THAT(coarse(i), WithinAbs(exact(i), 1e-8 * exact.cwiseAbs().maxCoeff()));
      // Without it the roll under the torque is 0.15 % (a third in) to 0.21 % (midway) short
      // (the warping element's twist is smooth; the linear St Venant element missed 5 %), the
      // deflection under the wheel load 1.6-1.7 % (15 um, Timoshenko shear) or 0.04 %
      // (Euler-Bernoulli) short (measured).
      CHECK(std::abs(plain(3) - exact(3)) > 0.001 * std::abs(exact(3)));
      if (std::string(beam) == "timoshenko")
        CHECK(std::abs(plain(2) - exact(2)) > 0.01 * std::abs(exact(2)));
    }
  }
}

TEST_CASE("track: a torque spread over a patch twists the rail as the finely meshed track",
          "[track][moving-load]") {
  // A torque T spread as k(r) = 3/(4 eps) (1 - r^2/eps^2) over eps = 20 mm, its twist read with
  // the same weight. Reference: the same track meshed at 5 mm and at 2.5 mm (120 and 240
  // elements per bay), the torque put on the fine nodes with composite-Simpson weights and the
  // nodal twists averaged with them (the elements are exact for nodal loads); the two meshes
  // bound the reference's own quadrature error. The coarse track (3 elements per bay) with
  // set_torque_patch(eps) reads h q + c T with the double-averaged c.
  const double eps = 0.02, torque = 300.0;
  auto fine_roll = [&](int per_bay, double x) {
    const TrackModel t(preset({"sleeper.count=30", "ends.damping_zone_length=2",
                               "rail.elements_per_bay=" + std::to_string(per_bay)}));
    const double h = t.layout().element_length();
    const int n = static_cast<int>(std::lround(2 * eps / h));
    Eigen::VectorXd f = Eigen::VectorXd::Zero(t.size()), w = Eigen::VectorXd::Zero(t.size());
    for (int i = 0; i <= n; ++i) {
      const double xi = x - eps + i * h, r = (xi - x) / eps;
      const double simpson = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      const int node = static_cast<int>(std::lround(xi / h));
      const int dof = t.layout().rail_dof(Rail::right, node, RailDof::roll);
      w(dof) += h / 3.0 * simpson * 0.75 / eps * (1.0 - r * r);
    }
    f = torque * w;
    Eigen::SimplicialLDLT<SparseMatrixD> ldlt(t.stiffness());
    REQUIRE(ldlt.info() == Eigen::Success);
    return w.dot(ldlt.solve(f));
  };
  auto coarse_roll = [&](double x, double torque_patch, double load_patch) {
    TrackModel t(preset({"sleeper.count=30", "ends.damping_zone_length=2"}));
    t.set_torque_patch(torque_patch);
    RailPoint p;
    REQUIRE(t.rail_point(Rail::right, x, p, 0, load_patch));
    Vector6d wrench = Vector6d::Zero();
    wrench(3) = torque;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(t.size());
    TrackModel::add_load(p, wrench, f);
    Eigen::SimplicialLDLT<SparseMatrixD> ldlt(t.stiffness());
    REQUIRE(ldlt.info() == Eigen::Success);
    LoadCompliance lc;
    t.load_compliance(p, lc);
    return TrackModel::section(p, ldlt.solve(f))(3) + lc.c(3, 3) * torque;
  };
  // Mid-element, straddling a node off-centre, centred on a node (sleeper 14 at 9.0 m; rail
  // nodes every 0.2 m; all on the fine nodes).
  for (double x : {9.1, 9.185, 9.2}) {
    const double ref = fine_roll(240, x), ref_coarse = fine_roll(120, x);
    const double spread = coarse_roll(x, eps, 0.005);
    const double single = coarse_roll(x, 0.0, eps);  // the point compliance averaged once
    INFO("x " << x << ": relative to the reference " << ref << ": 5 mm mesh "
              << ref_coarse / ref - 1 << ", torque patch " << spread / ref - 1
              << ", single average " << single / ref - 1);
    // The reference's quadrature error: the 5 mm and 2.5 mm meshes differ by 2e-6 (measured;
    // Simpson across the Green's function's third-derivative jump, O(h^3)), so the 2.5 mm one is
    // good to a few 1e-7.
    CHECK(std::abs(ref - ref_coarse) < 5e-6 * std::abs(ref));
    // 2e-6: measured 1.5e-7 .. 2.3e-7 (the element's own twist is 0.45 % of this roll, the double
    // average's table is good to 1e-6 of the bubble), against a reference good to a few 1e-7.
    CHECK_THAT(spread, WithinRel(ref, 2e-6));
    // Averaging the point compliance once is off by 2.2e-5 (mid-element) to 8.9e-5 (over a
    // node): more than 5x the tolerance, so the test tells the two apart.
    CHECK(std::abs(single - ref) > 1e-5 * std::abs(ref));
  }
}

TEST_CASE("track: the torsion rate is continuous through a node", "[track][moving-load]") {
  // The warping element's bubble is held with its slope at both nodes, so the material rate of
  // a moving torque's own twist, g'(a) / 2, is zero at every node from both sides (the linear
  // St Venant element's rate jumped by 1/GJ there, which IDA paid for at every crossing).
  const TrackModel t(preset({"sleeper.count=30", "ends.damping_zone_length=2"}));
  const double le = t.layout().element_length();
  const double node = 45 * le;  // an interior rail node
  auto rate = [&](double x, double patch) {
    RailPoint p;
    REQUIRE(t.rail_point(Rail::left, x, p, 0, patch));
    LoadCompliance lc;
    t.load_compliance(p, lc);
    return lc.rate(3, 3);
  };
  double scale = 0.0;
  for (double a = 0.0; a <= le; a += le / 50) scale = std::max(scale, std::abs(rate(node + a, 0)));
  REQUIRE(scale > 0.0);
  // 1e-6 of the largest rate: the bubble table's slope at a held node is exactly 0.
  CHECK_THAT(rate(node - 1e-9, 0.0), WithinAbs(0.0, 1e-6 * scale));
  CHECK_THAT(rate(node + 1e-9, 0.0), WithinAbs(0.0, 1e-6 * scale));
  // With the 5 mm patch over the node, the rate passes smoothly: its steps over 0.1 mm stay
  // below 1 % of the largest rate (the linear element stepped by 100 %).
  for (double x = -0.006; x < 0.006; x += 1e-4)
    CHECK(std::abs(rate(node + x + 1e-4, 0.005) - rate(node + x, 0.005)) < 0.01 * scale);
}

TEST_CASE("track: the end-zone DOFs are the stations under the zones' dashpots") {
  // Independent of end_zone_dofs(): the zones' dashpots are the difference of the damping
  // matrices with and without zones; every DOF they act on must be listed, and every listed
  // DOF must belong to a station within the zone length of a rail end.
  const TrackParams with = preset({"sleeper.count=30", "ends.damping_zone_length=3.0"});
  const TrackParams without = preset({"sleeper.count=30", "ends.damping_zone_length=0.0"});
  const TrackModel t(with), free(without);
  const auto zone = t.end_zone_dofs();
  CHECK(free.end_zone_dofs().empty());
  REQUIRE(std::is_sorted(zone.begin(), zone.end()));
  const std::set<int> listed(zone.begin(), zone.end());
  const Eigen::SparseMatrix<double> dashpots = t.damping() - free.damping();
  int acted_on = 0;
  for (int j = 0; j < dashpots.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(dashpots, j); it; ++it)
      if (std::abs(it.value()) > 0.0) {
        ++acted_on;
        CHECK(listed.count(static_cast<int>(it.row())) == 1);
      }
  CHECK(acted_on > 0);
  const auto& lay = t.layout();
  const double length = lay.rail_length();
  for (int node = 0; node < lay.rail_node_count(); ++node) {
    const double x = lay.node_x(node);
    const bool in_zone = std::min(x, length - x) < 3.0;
    for (int d = lay.station_begin(node); d < lay.station_end(node); ++d)
      CHECK(listed.count(d) == (in_zone ? 1u : 0u));
  }
}
