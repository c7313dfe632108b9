// Hertz on the Manchester contact benchmark at y = 0 against CONTACT (docs/contact-
// mechanics.md, "Manchester A-2.2"): where the single-ellipse Hertz figures differ from
// CONTACT's and why.
#include <catch2/catch.hpp>
#include <cmath>

#include "io/profile_files.hpp"
#include "model/contact/geometry_track.hpp"
#include "model/contact/hertz.hpp"
#include "model/contact/search.hpp"

using namespace railflex;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("Manchester A-2.2, y = 0: two tread minima share the load as in CONTACT",
          "[contact][hertz]") {
  // The benchmark (Shackleton & Iwnicki 2008, Veh. Syst. Dyn. 46:91, case; CONTACT
  // example mbench_a22_right, case 1): S1002 on the pre-inclined UIC60
  // (MBench profiles), gauge 1435 mm at 14 mm, flange back 1360 mm, r0 460 mm, F_z = 10 kN,
  // G = 82 GPa, nu = 0.28. CONTACT's reference output (mbench_a22_right.ref_out, Vollebregt,
  // Apache-2.0): approach 0.01596 mm, p_max 338.3 N/mm^2, one non-elliptic patch 16 mm wide.
  const double ref_approach = 0.01596e-3, ref_pmax = 338.3e6;
  const std::string dir = std::string(RAILFLEX_SOURCE_DIR) + "/cases/profiles/";
  const model::WheelProfile wheel = io::load_wheel_profile(dir + "MBench_S1002_v3.prw");
  const model::RailProfile rail = io::load_rail_profile(dir + "MBench_UIC60_v3.prr", 0.025, 0.025);
  model::TrackGeometry g;
  g.r0 = 0.46;
  const auto ws = model::make_wheelset_geometry(wheel, rail, g);
  const auto set = model::find_contacts(ws.right, model::pose_vector({}, {}), {});
  REQUIRE(set.count >= 2);
  const double e = 2 * 82e9 * 1.28, es = model::effective_modulus(e, 0.28);
  model::HertzConstants h[2];
  for (int i = 0; i < 2; ++i) {
    const auto& p = set.points[static_cast<std::size_t>(i)];
    const auto rc =
        model::relative_curvatures(p.rolling_radius, p.wheel_contact_angle,
                                   p.wheel_curvature_transverse, p.rail_curvature_transverse);
    h[i] = model::hertz_constants(rc.a, rc.b, es);
    INFO("point " << i << ": s_w " << p.y_wheel * 1e3 << " mm, s_r " << p.y_rail * 1e3 << " mm, r "
                  << p.rolling_radius << " m, angle " << p.wheel_contact_angle * 180 / M_PI
                  << " deg, wheel k_t " << p.wheel_curvature_transverse << " 1/m, rail k_t "
                  << p.rail_curvature_transverse << " 1/m, A " << rc.a << ", B " << rc.b
                  << " 1/m, gap " << p.gap * 1e6 << " um");
    CHECK(rc.b > 0);
  }
  // The two minima of the gap: 10.6 mm apart on the wheel (s_w 3.2 and -7.4 mm), the second
  // only ~8 um further away, less than the ~17 um approach under 10 kN.
  const double dgap = set.points[1].gap - set.points[0].gap;
  CHECK(dgap > 0);
  CHECK(dgap < 10e-6);
  const double n = 1e4;
  // One ellipse at the first minimum carrying the whole load (what `railflex patch --load`
  // gives, per contact): 9 % more approach and 5 % more p_max than CONTACT.
  const double single = std::pow(n / h[0].c_hertz, 2.0 / 3.0);
  CHECK(single > 1.08 * ref_approach);
  CHECK(model::hertz_patch(h[0], n).p_max > 1.04 * ref_pmax);
  // Both minima loaded at a common approach (the wheelset moves down by delta; the second
  // point penetrates delta - dgap; contact angles 1.4 and 3.5 deg, cos ~ 1), N1 + N2 = 10 kN,
  // as the coupled model loads a wheel's active points: the approach within 5 % of
  // CONTACT's (measured -3.3 %: two independent Hertz patches leave out how each depresses
  // the half-space under the other, which CONTACT's one patch includes), the main patch's
  // p_max within 2 % (measured -1.1 %; the second patch's Hertz p_max is higher: CONTACT's
  // patch carries low pressure in its narrow part).
  double lo = 0, hi = single;
  for (int it = 0; it < 100; ++it) {
    const double d = 0.5 * (lo + hi), p2 = std::max(d - dgap, 0.0);
    (h[0].c_hertz * std::pow(d, 1.5) + h[1].c_hertz * std::pow(p2, 1.5) > n ? hi : lo) = d;
  }
  const double shared = 0.5 * (lo + hi), n1 = h[0].c_hertz * std::pow(shared, 1.5);
  INFO("single " << single * 1e3 << " mm, shared " << shared * 1e3 << " mm (N1 " << n1
                 << " N), p_max " << model::hertz_patch(h[0], n1).p_max / 1e6 << " MPa");
  CHECK_THAT(shared, WithinRel(ref_approach, 0.05));
  CHECK(shared < ref_approach);
  CHECK_THAT(model::hertz_patch(h[0], n1).p_max, WithinRel(ref_pmax, 0.02));
}
