#include "io/wheelset_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "io/case_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {
namespace {

namespace mw = model::wheelset;

// Keys, units, defaults and ranges: io/case_keys.cpp.

// One copy of `body` at each `y` of the table: one position or an array of them.
template <typename Body>
void append_at_positions(const CaseTable& t, Body body, std::vector<Body>& out) {
  for (double y : t.get<std::vector<double>>("y")) {
    body.y = y;
    out.push_back(body);
  }
}

std::vector<CaseTable> array_of_tables(const CaseTable& t, const char* key) {
  return t.has(key) ? t.tables(key) : std::vector<CaseTable>{};
}

// [[attachments.ring]], [[attachments.point_mass]], [[attachments.web_mass]]
// (docs/flexible-wheelset.md §3).
mw::Attachments read_attachments(const CaseTable& a) {
  mw::Attachments out;
  for (const auto& t : array_of_tables(a, "ring")) {
    mw::RingAttachment r;
    r.name = t.get<std::string>("name");
    r.seat_length = t.get<double>("seat_length");
    const auto ri = t.find<double>("inner_radius");
    const auto ro = t.find<double>("outer_radius");
    const auto width = t.find<double>("width");
    const bool annulus = ri || ro || width;
    if (annulus) {
      if (!ri || !ro || !width)
        throw InputError(
            fmt::format("{}: the equivalent annulus needs inner_radius, outer_radius and width (m)",
                        t.where()));
      if (!(*ro > *ri))
        throw InputError(
            fmt::format("{}: need 0 ≤ inner_radius < outer_radius and width > 0 (m)", t.where()));
    }
    const auto mass = t.find<double>("mass");
    const auto density = t.find<double>("density");
    if (mass.has_value() == density.has_value())
      throw InputError(fmt::format(
          "{}: give the ring's mass (kg) or its density (kg/m³, with inner_radius, outer_radius "
          "and width), one of them",
          t.where()));
    if (mass) {
      r.mass = *mass;
    } else {
      if (!annulus)
        throw InputError(fmt::format(
            "{}: density needs the annulus: inner_radius, outer_radius and width", t.where()));
      r.mass = *density * std::numbers::pi * (*ro * *ro - *ri * *ri) * *width;
    }
    const auto polar = t.find<double>("polar_inertia");
    const auto diametral = t.find<double>("diametral_inertia");
    for (const auto& [key, given] : {std::pair{"polar_inertia", polar.has_value()},
                                     {"diametral_inertia", diametral.has_value()}})
      if (!given && !annulus)
        throw InputError(fmt::format(
            "{}: give {} (kg·m²) or the equivalent annulus (inner_radius, outer_radius, width)",
            t.where(), key));
    r.polar_inertia = polar ? *polar : mw::annulus_polar_inertia(r.mass, *ri, *ro);
    r.diametral_inertia =
        diametral ? *diametral : mw::annulus_diametral_inertia(r.mass, *ri, *ro, *width);
    append_at_positions(t, r, out.rings);
  }
  for (const auto& t : array_of_tables(a, "point_mass")) {
    mw::PointAttachment p;
    p.name = t.get<std::string>("name");
    p.mass = t.get<double>("mass");
    append_at_positions(t, p, out.points);
  }
  for (const auto& t : array_of_tables(a, "web_mass")) {
    mw::WebAttachment w;
    w.name = t.get<std::string>("name");
    w.mass = t.get<double>("mass");
    w.inner_radius = t.get<double>("inner_radius");
    w.outer_radius = t.get<double>("outer_radius");
    const std::string wheels = t.get<std::string>("wheels");
    for (int k = 0; k < 2; ++k)
      if (wheels == "both" || (k == 0) == (wheels == "left")) {
        w.wheel = k;
        out.webs.push_back(w);
      }
  }
  return out;
}

}  // namespace

WheelsetCase read_wheelset_tables(const CaseTable& root, std::string_view default_name) {
  WheelsetCase c;
  c.path = root.file();
  c.name = root.get<std::string>("name", std::string(default_name));

  if (auto m = root.optional_table("material")) {
    c.material.youngs_modulus = m->get<double>("youngs_modulus");
    c.material.poisson_ratio = m->get<double>("poisson_ratio");
    c.material.density = m->get<double>("density");
  }

  CaseTable axle = root.table("axle");
  auto& g = c.geometry;
  g.bore_radius = axle.get<double>("bore_radius");
  const bool symmetric = axle.get<bool>("symmetric");
  std::vector<mw::AxleSegment> segs;
  for (const auto& t : axle.tables("segments")) {
    segs.push_back({t.get<std::string>("name"), t.get<double>("length"), t.get<double>("radius")});
    // Checked here, where the index is the file's (a symmetric axle is mirrored below, so the
    // geometry's own check would count the segments of the whole axle, left to right).
    if (!(segs.back().radius > g.bore_radius))
      throw InputError(
          fmt::format("{}: axle.segments[{}].radius = {} m must exceed "
                      "axle.bore_radius = {} m",
                      t.where("radius"), segs.size() - 1, segs.back().radius, g.bore_radius));
  }
  if (symmetric) {  // listed from the centre outward; mirror into left → right order
    std::vector<mw::AxleSegment> full(segs.rbegin(), segs.rend());
    if (!segs.empty()) {
      full.back().length *= 2.0;  // the centre segment spans both halves
      full.insert(full.end(), segs.begin() + 1, segs.end());
    }
    g.axle = std::move(full);
  } else {
    g.axle = std::move(segs);
  }
  g.bearing_y = root.table("bearings").get<double>("y");

  if (auto a = root.optional_table("attachments")) g.attachments = read_attachments(*a);

  CaseTable wheel = root.table("wheel");
  CaseTable rim = wheel.table("rim"), web = wheel.table("web"), hub = wheel.table("hub");
  auto& w = g.wheel;
  w.rim_back_face_y = rim.get<double>("back_face_y");
  w.rim_width = rim.get<double>("width");
  w.rim_thickness = rim.get<double>("thickness");
  w.rim_outer_radius = rim.get<double>("outer_radius");
  w.tape_circle_y = rim.get<double>("tape_circle_y");
  w.rolling_radius = rim.get<double>("rolling_radius", w.rim_outer_radius);
  w.web_thickness = web.get<double>("thickness");
  w.web_thickness_at_rim = web.get<double>("thickness_at_rim", w.web_thickness);
  w.web_offset = web.get<double>("offset");
  w.web_curve = web.get<double>("curve");
  w.hub_length = hub.get<double>("length");
  w.hub_outer_radius = hub.get<double>("outer_radius");
  w.hub_offset = hub.get<double>("offset");

  auto& o = c.options;
  if (auto m = root.optional_table("mesh")) {
    o.mesh.element_size = m->get<double>("element_size");
    o.mesh.min_web_layers = m->get<int>("min_web_layers");
    o.mesh.refine = m->get<int>("refine");
  }
  if (auto m = root.optional_table("modes")) {
    o.damping_ratio = m->get<double>("damping_ratio");
    o.fmax_hz = m->get<double>("fmax_hz");
    if (auto h = m->find<std::vector<int>>("harmonics")) o.harmonics = std::move(*h);
  }
  try {
    g.validate();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", root.where(), e.what()));
  }
  return c;
}

namespace {

WheelsetCase read(CaseFile& file) {
  file.set_key_prefix("wheelset.fe");
  WheelsetCase c = read_wheelset_tables(file.root(), file.path().stem().string());
  file.check_all_used();
  c.path = file.path();
  return c;
}

}  // namespace

WheelsetCase load_wheelset_case(const std::filesystem::path& path,
                                const std::vector<std::string>& overrides) {
  CaseFile f = CaseFile::load(path);
  f.apply_overrides(overrides);
  return read(f);
}

WheelsetCase parse_wheelset_case(std::string_view text, const std::filesystem::path& name) {
  CaseFile f = CaseFile::parse(text, name);
  return read(f);
}

}  // namespace railflex::io
