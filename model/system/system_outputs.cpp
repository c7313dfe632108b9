#include "model/system/system_outputs.hpp"

#include <cmath>

#include "model/vehicle/vehicle.hpp"

namespace railflex::model {

namespace {
// The contact angle above which a point counts as a flange contact [rad] (docs/channels.md).
constexpr double kFlangeAngle = 1.0;
const double kNan = std::nan("");
}  // namespace

SystemOutputs::SystemOutputs(const StateLayout& layout, const WheelRailCoupling& coupling,
                             const ContactActiveSet& active, const LinearParts& linear,
                             const Vehicle& vehicle)
    : layout_(layout),
      coupling_(coupling),
      active_(active),
      linear_(linear),
      eval_(static_cast<int>(layout.force_rows[0].size())),
      acc_(layout.nq) {
  auto add = [&](std::string name, std::string unit, std::function<double(const Frame&)> f) {
    channels_.push_back({std::move(name), std::move(unit), std::move(f)});
  };
  // Per wheel, forces of the wheel ON THE RAIL in the track frame.
  for (int w = 0; w < kWheels; ++w) {
    const std::string p = wheel_name(w) + "_";
    const auto W = static_cast<std::size_t>(w);
    auto wheel = [W](double WheelTotals::*m) {
      return [W, m](const Frame& f) { return f.wheel[W].ok ? f.wheel[W].*m : kNan; };
    };
    auto main = [W](double WheelContactState::*m) {
      return [W, m](const Frame& f) { return f.wheel[W].ok ? f.wheel[W].main.*m : kNan; };
    };
    const double field = wheel_side(w) ? 1.0 : -1.0;  // field side: +y right wheel, -y left
    add(p + "normal_force", "N", wheel(&WheelTotals::normal));
    add(p + "lateral_force", "N", wheel(&WheelTotals::lateral));
    add(p + "vertical_force", "N", wheel(&WheelTotals::vertical));
    add(p + "creep_force_x", "N", wheel(&WheelTotals::creep_x));
    add(p + "creep_force_y", "N", wheel(&WheelTotals::creep_y));
    add(p + "creepage_x", "-", main(&WheelContactState::xi));
    add(p + "creepage_y", "-", main(&WheelContactState::eta));
    add(p + "creepage_spin", "1/m", main(&WheelContactState::phi));
    add(p + "y_wheel", "m", main(&WheelContactState::y_wheel));
    add(p + "y_rail", "m", main(&WheelContactState::y_rail));
    add(p + "q_over_p", "-", [W, field](const Frame& f) {
      const WheelTotals& t = f.wheel[W];
      return t.ok ? (t.vertical > 0 ? field * t.lateral / t.vertical : 0.0) : kNan;
    });
  }
  // Axle-box accelerations (the primary springs' wheelset ends, with the modal bearing motion).
  for (std::size_t k = 0; k < linear.axle_box_maps.size(); ++k) {
    const std::string ab = "ab" + std::to_string(k / 2 + 1) + (k % 2 ? "r" : "l");
    const PointMap* map = &linear.axle_box_maps[k];
    Eigen::VectorXd* acc = &acc_;
    add(ab + "_acc_z", "m/s^2", [map, acc](const Frame&) { return map->apply(*acc)(2); });
    add(ab + "_acc_y", "m/s^2", [map, acc](const Frame&) { return map->apply(*acc)(1); });
  }
  for (int k = 1; k <= kWheelsets; ++k)
    for (int j = 0; j < layout.nm; ++j) {
      const auto i = static_cast<std::size_t>(layout.modal(k, j));
      add("ws" + std::to_string(k) + "_mode" + std::to_string(j + 1), "-",
          [i](const Frame& f) { return f.y[i]; });
    }
  const char* bodies[] = {"carbody", "bogie1", "bogie2"};
  for (int b = 0; b < 3; ++b) {
    const auto& d = vehicle.body(b);
    const std::pair<const char*, int> dofs[] = {{"_acc_y", BodyDofs::kY},
                                                {"_acc_z", BodyDofs::kZ},
                                                {"_acc_roll", BodyDofs::kRoll},
                                                {"_acc_pitch", BodyDofs::kPitch},
                                                {"_acc_yaw", BodyDofs::kYaw}};
    for (const auto& [suffix, m] : dofs) {
      const int i = d.index[static_cast<std::size_t>(m)];
      const Eigen::VectorXd* acc = &acc_;
      add(std::string(bodies[b]) + suffix,
          m == BodyDofs::kY || m == BodyDofs::kZ ? "m/s^2" : "rad/s^2",
          [i, acc](const Frame&) { return i >= 0 ? (*acc)(i) : 0.0; });
    }
  }
  // Rail crown under the first wheelset, at the wheel's (most loaded) contact point: FE
  // deflection (if any) plus irregularity. The pose carries the section's displacement
  // rotated about the track origin (vertical = w - y_c phi, lateral = v + z_c phi,
  // wheel_rail_coupling.cpp); the material point p = (y_p, z_p) of the rail surface moves by
  // (v - phi (z_p - z_c), w + phi (y_p - y_c)) = (lateral - phi z_p, vertical + phi y_p).
  for (int w = 0; w < 2; ++w) {
    const std::string p = wheel_name(w) + "_rail_";
    const auto W = static_cast<std::size_t>(w);
    const WheelRailPair* pr = &coupling.pair(w);
    const double sg = wheel_side(w) ? 1.0 : -1.0;
    auto surface = [W, pr, sg](const Frame& f, double& yp, double& zp) {
      if (!f.rail_ok[W] || !f.wheel[W].ok) return false;
      const double sr = f.wheel[W].main.y_rail;
      yp = sg * (pr->rail_y + sr), zp = -pr->rail->height.value(sr);
      return true;
    };
    add(p + "z", "m", [W, surface](const Frame& f) {
      double yp = 0, zp = 0;
      if (!surface(f, yp, zp)) return kNan;
      const RailPose& r = f.rail_first_wheelset[W].pose;
      return r.vertical + r.torsion * yp;
    });
    add(p + "y", "m", [W, surface](const Frame& f) {
      double yp = 0, zp = 0;
      if (!surface(f, yp, zp)) return kNan;
      const RailPose& r = f.rail_first_wheelset[W].pose;
      return r.lateral - r.torsion * zp;
    });
  }
  // Per point: contact angle of point 0, normal force of the extra points, number of active
  // points, normal force of the points with contact angle > 1 rad.
  for (int w = 0; w < kWheels; ++w) {
    const std::string p = wheel_name(w) + "_";
    const auto W = static_cast<std::size_t>(w);
    auto wheel = [W](double WheelTotals::*m) {
      return [W, m](const Frame& f) { return f.wheel[W].ok ? f.wheel[W].*m : kNan; };
    };
    add(p + "contact_angle", "rad", wheel(&WheelTotals::angle_first));
    add(p + "normal_force_2", "N", wheel(&WheelTotals::n_extra));
    add(p + "n_points", "-",
        [this, w](const Frame&) { return static_cast<double>(active_.active_points(w)); });
    add(p + "flange_normal_force", "N", wheel(&WheelTotals::n_flange));
  }
}

std::vector<std::string> SystemOutputs::names() const {
  std::vector<std::string> n;
  for (const auto& c : channels_) n.push_back(c.name);
  return n;
}

std::vector<std::string> SystemOutputs::units() const {
  std::vector<std::string> u;
  for (const auto& c : channels_) u.push_back(c.unit);
  return u;
}

void SystemOutputs::fill_frame(double t, std::span<const double> y,
                               std::span<const double> yp) const {
  Frame& f = frame_;
  f.t = t, f.y = y, f.yp = yp;
  for (int w = 0; w < kWheels; ++w) {
    WheelTotals& T = f.wheel[static_cast<std::size_t>(w)];
    T = WheelTotals{};
    double n_main = -1;
    for (int k = 0; k < kPointsPerWheel; ++k) {
      const int c = contact_slot(w, k);
      if (!active_.active(c)) continue;
      const bool ok = coupling_.evaluate(t, y, c, eval_);
      T.ok = T.ok && ok;
      const WheelContactState& st = eval_.state;
      // Forces of the wheel ON THE RAIL in the track frame: minus the force on the wheel.
      T.normal += st.normal_force, T.lateral -= st.force_track[1], T.vertical -= st.force_track[2];
      T.creep_x += st.creep_fx, T.creep_y += st.creep_fy;
      if (st.normal_force > n_main) n_main = st.normal_force, T.main = st;
      if (k == 0) T.n_first = st.normal_force, T.angle_first = st.contact_angle;
      if (k > 0) T.n_extra += st.normal_force;
      if (st.contact_angle > kFlangeAngle) T.n_flange += st.normal_force;
    }
  }
  for (int w = 0; w < 2; ++w)
    f.rail_ok[static_cast<std::size_t>(w)] =
        coupling_.rail_under_wheel(t, y, w, f.rail_first_wheelset[static_cast<std::size_t>(w)]);
  acc_ = Eigen::Map<const Eigen::VectorXd>(yp.data() + layout_.nq, layout_.nq);
}

void SystemOutputs::evaluate(double t, std::span<const double> y, std::span<const double> yp,
                             std::span<double> out) const {
  fill_frame(t, y, yp);
  for (std::size_t i = 0; i < channels_.size(); ++i) out[i] = channels_[i].value(frame_);
}

double SystemOutputs::energy(double t, std::span<const double> y) const {
  const int nq = layout_.nq;
  Eigen::Map<const Eigen::VectorXd> q(y.data(), nq), v(y.data() + nq, nq);
  double e =
      0.5 * v.dot(linear_.mass * v) + 0.5 * q.dot(linear_.stiffness * q) - linear_.gravity.dot(q);
  // Contact potential: int N d(delta) = 2/5 C_H delta^(5/2).
  for (int c = 0; c < kContactSlots; ++c) {
    if (!active_.active(c)) continue;
    if (coupling_.evaluate(t, y, c, eval_) && eval_.state.gap < 0)
      e += 0.4 * eval_.state.c_hertz * std::pow(-eval_.state.gap, 2.5);
  }
  // FE track: the loaded elements' own strain energy 1/2 W^T C W under each wheel's rail load.
  if (layout_.nr > 0)
    for (int w = 0; w < kWheels; ++w) {
      RailUnderWheel ru;
      if (coupling_.rail_under_wheel(t, y, w, ru))
        e += 0.5 * ru.load.dot(ru.compliance.c * ru.load);
    }
  return e;
}

}  // namespace railflex::model
