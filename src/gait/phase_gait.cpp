#include "biped/gait/phase_gait.hpp"

#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <stdexcept>

#include "biped/gait/leg_ik.hpp"
#include "biped/model/relative.hpp"

namespace biped {
namespace {

struct Pts {
  Jet xh, yh, xe, ye;
};
Pts points(const PhaseGaitParams& p, double tau) {
  const double S = p.step_length_m, h = p.clearance_m;
  const Jet t = Jet::variable(tau);
  const double w = 2.0 * std::numbers::pi, f = p.double_support_fraction;
  if (f > 0.0) {
    // The swing foot leaves the ground at rest at tau = f/2 (s = 0), accelerating up, and
    // lands at s = 1 (tau = 1 - f/2) at rest and without acceleration:
    // y_e = c h s^2 (1 - s)^3, c = 3125/108 (peak h at s = 2/5). The single support is then
    // symmetric about the stance foot, the hip from -(1 - f) S/2 to (1 - f) S/2, so gravity
    // gives back over its second half what it took over the first (docs/WALKING.md,
    // "Double support"). A two-foot touchdown that keeps the rear foot down needs a landing
    // at (nearly) zero velocity; the triple root keeps the commanded acceleration
    // continuous there (a double root's continuation below the ground flips it: a jump in
    // the torques just before the touchdown), and past s = 1 the same polynomial goes
    // below the ground, so a foot running late still lands.
    const Jet s = (t - 0.5 * f) / (1.0 - f);
    const Jet u = 1.0 - s;
    const Jet y = (3125.0 / 108.0 * h) * s * s * u * u * u;
    return {-S / 2.0 + S * t, p.hip_height_m + p.hip_bob_m * sin(std::numbers::pi * t),
            -S + 2.0 * S * (s - sin(w * s) / w), y};
  }
  return {-S / 2.0 + S * t, p.hip_height_m + p.hip_bob_m * sin(std::numbers::pi * t),
          -S + 2.0 * S * (t - sin(w * t) / w), 4.0 * h * t * (1.0 - t)};
}

}  // namespace

std::vector<std::string> PhaseGaitParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto pos = [&](const char* n, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) out.push_back(fmt::format("{}{}: must be > 0, got {}", prefix, n, v));
  };
  pos("step_length_m", step_length_m);
  pos("hip_height_m", hip_height_m);
  if (!std::isfinite(clearance_m) || clearance_m < 0.0)
    out.push_back(fmt::format("{}clearance_m: must be >= 0, got {}", prefix, clearance_m));
  if (!std::isfinite(hip_bob_m) || std::abs(hip_bob_m) >= 0.5 * hip_height_m)
    out.push_back(
        fmt::format("{}hip_bob_m: must be finite with |hip_bob_m| < hip_height_m / 2, got {}", prefix, hip_bob_m));
  if (!std::isfinite(double_support_fraction) || double_support_fraction < 0.0 || !(double_support_fraction < 0.5))
    out.push_back(
        fmt::format("{}double_support_fraction: must lie in [0, 0.5), got {}", prefix, double_support_fraction));
  if (!std::isfinite(double_support_hip_speed_mps) || double_support_hip_speed_mps < 0.0 ||
      double_support_hip_speed_mps > 10.0)
    out.push_back(fmt::format("{}double_support_hip_speed_mps: must lie in [0, 10], got {}", prefix,
                              double_support_hip_speed_mps));
  if (!std::isfinite(torso_angle_rad) || std::abs(torso_angle_rad) >= 1.2)
    out.push_back(fmt::format("{}torso_angle_rad: must lie in (-1.2, 1.2), got {}", prefix, torso_angle_rad));
  return out;
}

PhaseGait::PhaseGait(const PhaseGaitParams& p, const ModelParams& model) : p_(p) {
  const auto pr = p_.problems("gait.");
  if (!pr.empty()) {
    std::string msg = "invalid phase gait:";
    for (const auto& s : pr) msg += "\n  " + s;
    throw std::invalid_argument(msg);
  }
  for (int i = 0; i < 5; ++i) l_[i] = model.link[i].length_m;
  const std::string why = unreachable(p_);
  if (why.empty()) return;
  // With double support the swing foot starts behind: name the fraction when the gait is reachable without it.
  PhaseGaitParams single = p_;
  single.double_support_fraction = 0.0;
  if (p_.double_support_fraction > 0.0 && unreachable(single).empty())
    throw std::invalid_argument(fmt::format(
        "invalid phase gait: {} with gait.double_support_fraction = {} (the gait is reachable without double support): "
        "lower gait.double_support_fraction",
        why, p_.double_support_fraction));
  throw std::invalid_argument(
      fmt::format("invalid phase gait: {}; change gait.hip_height_m (= {}) or gait.step_length_m (= {})", why,
                  p_.hip_height_m, p_.step_length_m));
}

std::string PhaseGait::unreachable(const PhaseGaitParams& p) const {
  // A late foot's margin past the touchdown: 0.1 of the phase (the touchdown at tau = 1 - f/2).
  const double tau_hi = 1.1 - 0.5 * p.double_support_fraction;
  for (int k = 0; k <= 240; ++k) {
    const double tau = -0.1 + (tau_hi + 0.1) * k / 240.0;
    const Pts j = points(p, tau);
    const Vec2 legs[2] = {{j.xh.v, j.yh.v}, {j.xh.v - j.xe.v, j.yh.v - j.ye.v}};
    const double sh[2] = {l_[0], l_[4]}, th[2] = {l_[1], l_[3]};
    for (int g = 0; g < 2; ++g) {
      const double r = legs[g].norm();
      const double c = detail::knee_cos(r, sh[g], th[g]);
      if (!(c < 1.0 - 1e-6) || !(c > -1.0 + 1e-6))
        return fmt::format("the {} leg cannot span {:.4f} m at tau = {:.3f} (legs {} + {} m)",
                           g == 0 ? "stance" : "swing", r, tau, sh[g], th[g]);
    }
  }
  return "";
}

Vec2 PhaseGait::hip(double tau) const {
  const Pts j = points(p_, tau);
  return {j.xh.v, j.yh.v};
}
Vec2 PhaseGait::swing_foot(double tau) const {
  const Pts j = points(p_, tau);
  return {j.xe.v, j.ye.v};
}

PhaseSample PhaseGait::at(double tau) const {
  const Pts j = points(p_, tau);
  const auto st = detail::two_link_ik(j.xh, j.yh, l_[0], l_[1]);
  const auto sw = detail::two_link_ik(j.xh - j.xe, j.yh - j.ye, l_[4], l_[3]);
  const Jet th[5] = {st.shank, st.thigh, Jet(p_.torso_angle_rad), -sw.thigh, -sw.shank};
  Vec5 v, d, dd;
  for (int i = 0; i < 5; ++i) {
    v[i] = th[i].v;
    d[i] = th[i].d;
    dd[i] = th[i].dd;
  }
  PhaseSample s;
  s.tau = tau;
  s.theta = v;
  s.q = to_relative(v);
  s.dq_dtau = to_relative(d);
  s.ddq_dtau2 = to_relative(dd);
  return s;
}

PhaseState phase_of(const Model& model, double S, const Vec5& q, const Vec5& dq) {
  const Vec5 theta = to_absolute(q), dtheta = to_absolute(dq);
  const Trig trig = Trig::of(theta);
  const Vec5 coef = model.point_coefficients(Point::Hip);
  const Vec2 hip = Model::position_from(coef, trig);
  const Mat25 J = Model::jacobian_from(coef, trig);
  const Vec2 jdv = Model::jdot_v_from(coef, trig, dtheta);
  PhaseState ps;
  ps.tau = (hip[0] + S / 2.0) / S;
  const Vec5 grad_theta = J.row(0).transpose() / S;
  ps.grad_q = S_matrix().transpose() * grad_theta;
  ps.dtau = grad_theta.dot(dtheta);
  ps.kappa = jdv[0] / S;
  return ps;
}

}  // namespace biped
