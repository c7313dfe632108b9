#include "model/system/wheel_rail_coupling.hpp"

#include <cmath>

#include "model/contact/creep_laws.hpp"
#include "model/contact/creepage.hpp"
#include "model/contact/hertz.hpp"
#include "model/contact/second_point.hpp"
#include "model/excitation/irregularity.hpp"

namespace railflex::model {

namespace {
using Vec3 = Eigen::Vector3d;
Vec3 to_vec(const wheelset::Vec3& a) { return {a[0], a[1], a[2]}; }
}  // namespace

RailAxis coupled_rail_axis(const SystemConfig& c) {
  const WheelsetGeometry g = make_wheelset_geometry(c.wheel_profile, c.rail_profile, c.geometry);
  const RailSection& r = c.track.params.rail;
  return rail_section_axis(g.right, r.height - r.centroid_height);
}

WheelRailCoupling::WheelRailCoupling(const SystemConfig& config, const StateLayout& layout,
                                     const SelectedModes& modes, const TrackModel* track,
                                     const TrackWindowState& window,
                                     const std::array<double, kWheelsets>& wheelset_x_offsets)
    : cfg_(config),
      layout_(layout),
      modes_(modes),
      track_(track),
      window_(window),
      geometry_(make_wheelset_geometry(config.wheel_profile, config.rail_profile, config.geometry)),
      x_offset_(wheelset_x_offsets),
      start_position_(config.start_position),
      speed_(config.speed),
      estar_(effective_modulus(config.contact.youngs_modulus, config.contact.poisson_ratio)) {
  if (track_) {
    const RailSection& r = config.track.params.rail;
    axis_ = rail_section_axis(geometry_.right, r.height - r.centroid_height);
    load_scale_ = track_->load_compliance_scale();
  }
}

bool WheelRailCoupling::rail_under_wheel(double t, std::span<const double> y, int wheel,
                                         RailUnderWheel& out,
                                         const RailSectionOffset* offset) const {
  const int side = wheel_side(wheel);
  const double x = wheelset_x(wheel_wheelset(wheel), t);
  PlaceCache& place = place_cache_[static_cast<std::size_t>(wheel)];
  if (!(place.x == x && place.origin == window_.origin())) {
    place.x = x;
    place.origin = window_.origin();
    place.irregularity = RailPose{};
    if (cfg_.irregularity) {
      const RailOffsets o = cfg_.irregularity->at(x);
      place.irregularity.lateral = o.y[static_cast<std::size_t>(side)];
      place.irregularity.vertical = o.z[static_cast<std::size_t>(side)];
      place.irregularity.lateral_slope = o.dy_dx[static_cast<std::size_t>(side)];
      place.irregularity.vertical_slope = o.dz_dx[static_cast<std::size_t>(side)];
    }
    place.on_rail =
        !track_ || track_->rail_point(side ? Rail::right : Rail::left, x - window_.origin(),
                                      place.point, layout_.t0, cfg_.contact.rail_load_patch);
    if (track_ && place.on_rail) track_->load_compliance(place.point, place.compliance);
  }
  RailPose& rail = out.pose;
  rail = place.irregularity;
  const double sg = side ? 1.0 : -1.0;
  if (!track_) {
    out.velocity.setZero();
    out.axis = Vec3(0.0, sg * pair(wheel).rail_y + rail.lateral, rail.vertical);
    return true;
  }
  if (!place.on_rail) return false;
  RailPoint& p = out.point;
  p = place.point;
  // Section pose (v, w, roll, pitch, yaw) = h q and its velocity h q' at x
  // (model/track/track_model.hpp), plus the loaded element's own deflection C W under the
  // wheel's rail load W (the rail-load unknowns) and its material rate V rate W (a load
  // moving through the element; docs/coupled-model.md, "A wheel inside a rail element").
  // The surface slopes are the section rotations (yaw = dy/dx, -pitch = dz/dx of the bending
  // rotation): they are nodal DOFs, hence continuous as the wheel crosses a node, whereas the
  // interpolated dw/dx of a Timoshenko element jumps by the shear-strain difference (~1e-4
  // under a wheel load), which would make s jump. The twist rate d(roll)/dx (a nodal DOF of
  // the warping torsion element) is neglected over the patch (|x_r| ~ mm).
  double pose[6] = {0, 0, 0, 0, 0, 0}, rate[6] = {0, 0, 0, 0, 0, 0};
  const double* q = y.data();
  const double* v = y.data() + layout_.nq;
  for (int i = 0; i < kRailPointDofs; ++i) {
    const double qi = q[p.dofs[static_cast<std::size_t>(i)]];
    const double vi = v[p.dofs[static_cast<std::size_t>(i)]];
    for (int r = 1; r < 6; ++r) pose[r] += p.h(r, i) * qi, rate[r] += p.h(r, i) * vi;
  }
  out.load.setZero();
  const double* rl = y.data() + layout_.rail_load(wheel);
  for (int i = 0; i < kRailLoadSize; ++i) out.load(i + 1) = rl[i] / load_scale_(i + 1);
  out.compliance = place.compliance;
  for (int r = 1; r < 6; ++r)
    for (int c = 1; c < 6; ++c) {
      pose[r] += out.compliance.c(r, c) * out.load(c);
      rate[r] += speed_ * out.compliance.rate(r, c) * out.load(c);
    }
  if (offset)
    for (int r = 1; r < 6; ++r)
      pose[r] += offset->pose[static_cast<std::size_t>(r)],
          rate[r] += offset->rate[static_cast<std::size_t>(r)];
  // The contact geometry rotates the rail profile by the torsion tau about the track's x axis
  // (y = z = 0, model/contact/contact_point.cpp); the FE section turns about its own axis at
  // c = (y_c, z_c) = (+-axis.y, axis.z) (z down, rail top at z = 0; docs/track.md, "Rail
  // axis"). Rotation about c = rotation about the origin + the translation (tau z_c,
  // -tau y_c) (docs/coupled-model.md).
  const double yc = sg * axis_.y, zc = axis_.z;
  rail.lateral += pose[1] + zc * pose[3];
  rail.vertical += pose[2] - yc * pose[3];
  rail.torsion += pose[3];
  rail.lateral_slope += pose[5];
  rail.vertical_slope -= pose[4];
  for (int r = 0; r < 6; ++r) out.velocity(r) = rate[r];
  out.axis =
      Vec3(0.0, yc + rail.lateral - zc * rail.torsion, zc + rail.vertical + yc * rail.torsion);
  return true;
}

bool WheelRailCoupling::evaluate(double t, std::span<const double> y, int slot,
                                 ContactEvaluation& out, Detail detail,
                                 const RailSectionOffset* offset) const {
  const int wheel = slot_wheel(slot), side = wheel_side(wheel), ws = wheel_wheelset(wheel);
  const WheelRailPair& pr = pair(wheel);
  const auto& d = layout_.rigid[static_cast<std::size_t>(ws - 1)];
  const double* q = y.data();
  const double* v = y.data() + layout_.nq;
  const double V = speed_;
  auto val = [](const double* a, int i) { return i >= 0 ? a[i] : 0.0; };
  // Rigid wheelset pose and rates.
  double py = q[d[0]], pz = q[d[1]], proll = q[d[2]], pyaw = q[d[3]];
  double vy = v[d[0]], vz = v[d[1]], vroll = v[d[2]], vyaw = v[d[3]], vspin = val(v, d[4]);
  double vx = 0.0;  // longitudinal rim velocity of the modes (rigid: constant speed only)
  // Dummy of this wheel (Zhong et al. 2016, sec. 2.2): rim motion u = sum eta_j Phi_j^rim at
  // the contact-section point r_c; the dummy rotates by theta and translates by
  // u - theta x r_c so that its rim point moves by u.
  Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Zero(), ud = u;
  Vec3 rc = Vec3::Zero();
  const int nm = modes_.count();
  if (nm > 0) {
    rc = to_vec(side ? modes_.data->contact_right : modes_.data->contact_left);
    for (int j = 0; j < nm; ++j) {
      const auto& phi = side ? modes_.mode(j).rim_right : modes_.mode(j).rim_left;
      const double eta = q[layout_.modal(ws, j)], etad = v[layout_.modal(ws, j)];
      for (int r = 0; r < 6; ++r)
        u(r) += eta * phi[static_cast<std::size_t>(r)],
            ud(r) += etad * phi[static_cast<std::size_t>(r)];
    }
    const Vec3 th = u.tail<3>(), thd = ud.tail<3>();
    const Vec3 tr = u.head<3>() - th.cross(rc), trd = ud.head<3>() - thd.cross(rc);
    py += tr.y(), pz += tr.z(), proll += th.x(), pyaw += th.z();
    vx += trd.x(), vy += trd.y(), vz += trd.z(), vroll += thd.x(), vyaw += thd.z(),
        vspin += thd.y();
  }
  // Rail surface: FE rail section (or rigid rail) + irregularity at the wheelset's position.
  RailUnderWheel& ru = out.rail;
  if (!rail_under_wheel(t, y, wheel, ru, offset)) return false;
  const RailPose& rail = ru.pose;
  out.pose = pose_vector(WheelsetPose{py, pz, proll, pyaw}, rail);
  const std::size_t sb = static_cast<std::size_t>(layout_.s(slot));
  const ContactParams s(y[sb], y[sb + 1], y[sb + 2], y[sb + 3]);
  // g(q, s) = (t1.d, t2.d, t1.n_w, t2.n_w) = 0 (Shabana et al. 2008, sec. 4).
  const Eigen::Vector4d gc = contact_residual(pr, out.pose, rail, s);
  if (!gc.allFinite()) return false;
  for (int i = 0; i < 4; ++i) out.g[static_cast<std::size_t>(i)] = gc(i);
  const ContactPoint cp = evaluate_contact(pr, out.pose, rail, s);
  if (!std::isfinite(cp.gap)) return false;
  if (detail == Detail::kGeometry) {
    WheelContactState& st = out.state;
    st = WheelContactState{};
    st.gap = cp.gap;
    st.y_wheel = cp.y_wheel, st.y_rail = cp.y_rail;
    st.contact_angle = cp.contact_angle;
    st.relative_curvature = cp.wheel_curvature_transverse + cp.rail_curvature_transverse;
    st.conformity = conformity(cp);
    return true;
  }
  const double pen = cp.penetration();
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  CreepForces cf;
  double nn = 0, ch = 0;
  // Contact frame: n into the rail (= -normal), e1 rolling direction, e2 = n x e1.
  const Vec3 nrm = -cp.normal;
  Vec3 e1 = Vec3::UnitX() - nrm.x() * nrm;
  e1.normalize();
  const Vec3 e2 = nrm.cross(e1);
  // Creepages (Kalker 1990 sec. 1.4): wheel and rail material point velocities. The rail
  // section rotates about its axis (the section centroid, rail_axis());
  // the irregularity is fixed geometry (no material velocity). Rigid rails are at rest.
  const Vec3 centre(0.0, py, pz - pr.r0);
  const Vec3 arm = cp.wheel_point - centre;
  const Vec3 axis(-std::sin(pyaw) * std::cos(proll), std::cos(pyaw) * std::cos(proll),
                  std::sin(proll));
  const Vec3 omega = Vec3(vroll, 0, vyaw) + (-V / spin_radius_ + vspin) * axis;
  // The rim's longitudinal modal velocity (bending in the x-y plane) enters the creepage as the
  // longitudinal creep force's virtual work enters the modal forces (phi_x F_x below).
  const MaterialPointMotion wheel_motion = material_point_motion(Vec3(V + vx, vy, vz), omega, arm);
  MaterialPointMotion rail_motion;
  if (track_)
    rail_motion = material_point_motion(Vec3(0.0, ru.velocity(1), ru.velocity(2)),
                                        Vec3(ru.velocity(3), ru.velocity(4), ru.velocity(5)),
                                        cp.rail_point - ru.axis);
  const Creepages cr = creepages(ContactFrame{e1, e2, nrm}, wheel_motion, rail_motion, V);
  if (pen > 0) {
    // Hertz: N = C_H delta^(3/2) (Johnson 1985 sec. 4.2), curvatures at the contact point. The
    // Hertz model needs a convex gap (relative curvatures A > 0, B > 0): a conformal point is
    // outside the model's domain.
    if (!(cp.rolling_radius > 0.0)) return false;
    const RelativeCurvatures rcv = relative_curvatures(
        cp.rolling_radius, cp.wheel_contact_angle, cp.wheel_curvature_transverse,
        cp.rail_curvature_transverse, cp.rail_curvature_longitudinal);
    if (!(rcv.a > 0.0) || !(rcv.b > 0.0) || !std::isfinite(rcv.a) || !std::isfinite(rcv.b))
      return false;
    const HertzConstants h = hertz_constants(rcv.a, rcv.b, estar_);
    ch = normal_stiffness(cfg_.contact.normal, h, cp.rolling_radius);
    nn = normal_force(ch, pen).n;
    if (nn > 0 && cfg_.contact.tangential) {
      const HertzPatch hp = hertz_patch(h, nn);
      const CreepPatch patch = make_creep_patch(hp.a, hp.b, nn, cfg_.contact.youngs_modulus,
                                                cfg_.contact.poisson_ratio, cfg_.contact.friction);
      cf = creep_forces(cfg_.contact.creep_law, cr, patch, false, cfg_.contact.fastsim,
                        cfg_.contact.polach);
    }
    force = nn * cp.normal + cf.fx * e1 + cf.fy * e2;
    moment = cf.mz * nrm;
  }
  WheelContactState& st = out.state;
  st.gap = cp.gap;
  st.normal_force = nn;
  st.c_hertz = ch;
  for (int i = 0; i < 3; ++i) st.force_track[i] = force(i);
  st.creep_fx = cf.fx, st.creep_fy = cf.fy, st.creep_mz = cf.mz;
  st.xi = cr.xi, st.eta = cr.eta, st.phi = cr.phi;
  st.y_wheel = cp.y_wheel, st.y_rail = cp.y_rail;
  st.contact_angle = cp.contact_angle;
  st.relative_curvature = cp.wheel_curvature_transverse + cp.rail_curvature_transverse;
  st.conformity = conformity(cp);
  if (track_) {
    // Rail: the reaction (-F, -M) at the rail contact point as a wrench on the rail axis,
    // distributed by the transpose of the section interpolation, Q = h^T w (consistent nodal
    // loads, model/track/track_model.hpp add_load), less the inertia V^2 P''(a) w of the rail
    // mass the loaded element's bubble moves (docs/track.md, "Bubble inertia").
    const Vec3 fr = -force;
    const Vec3 mr = (cp.rail_point - ru.axis).cross(fr) - moment;
    Vector6d& wrench = out.rail_wrench;
    wrench << fr, mr;
    const double v2 = V * V;
    for (int i = 0; i < kRailPointDofs; ++i) {
      out.rail_forces[static_cast<std::size_t>(i)] =
          ru.point.h.col(i).dot(wrench) - v2 * ru.compliance.inertia.row(i).dot(wrench);
      out.rail_dofs[static_cast<std::size_t>(i)] = ru.point.dofs[static_cast<std::size_t>(i)];
    }
  }
  // Generalised forces by virtual work: rigid DOFs Q = [F; (p - c_rigid) x F + M]
  // (u = t + theta x r, docs/vehicle.md); modes Q_j = Phi_j^rim . [F; (p - r_rim) x F + M].
  double* f = out.wheelset_forces.data();
  const Vec3 c_rigid(0.0, q[d[0]], q[d[1]] - pr.r0);
  const Vec3 mom = (cp.wheel_point - c_rigid).cross(force) + moment;
  f[0] = force.y(), f[1] = force.z(), f[2] = mom.x(), f[3] = mom.z();
  const int nr = d[4] >= 0 ? 5 : 4;
  if (d[4] >= 0) f[4] = mom.y();
  if (nm > 0) {
    const Vec3 mrim = (cp.wheel_point - (c_rigid + rc)).cross(force) + moment;
    for (int j = 0; j < nm; ++j) {
      const auto& phi = side ? modes_.mode(j).rim_right : modes_.mode(j).rim_left;
      f[nr + j] = phi[0] * force.x() + phi[1] * force.y() + phi[2] * force.z() + phi[3] * mrim.x() +
                  phi[4] * mrim.y() + phi[5] * mrim.z();
    }
  }
  return true;
}

}  // namespace railflex::model
