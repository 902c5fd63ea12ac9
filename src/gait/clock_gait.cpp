#include "biped/gait/clock_gait.hpp"

#include <cmath>
#include <numbers>
#include <fmt/format.h>

#include "biped/gait/leg_ik.hpp"
#include "biped/model/relative.hpp"

namespace biped {
using detail::knee_cos;
using detail::two_link_ik;

std::vector<std::string> GaitParams::problems(const std::string& prefix) const {
  std::vector<std::string> out;
  auto positive = [&](const char* name, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) out.push_back(fmt::format("{}{}: must be > 0, got {}", prefix, name, v));
  };
  positive("step_length_m", step_length_m);
  positive("period_s", period_s);
  positive("hip_height_m", hip_height_m);
  positive("pendulum_length_m", pendulum_length_m);
  if (!std::isfinite(clearance_m) || clearance_m < 0.0)
    out.push_back(fmt::format("{}clearance_m: must be >= 0, got {}", prefix, clearance_m));
  if (!std::isfinite(torso_angle_rad) || std::abs(torso_angle_rad) >= std::numbers::pi / 2)
    out.push_back(fmt::format("{}torso_angle_rad: must lie in (-pi/2, pi/2), got {}", prefix, torso_angle_rad));
  return out;
}

ClockGait::ClockGait(const GaitParams& params, const ModelParams& model) : p_(params) {
  auto problems = p_.problems("gait.");
  if (!problems.empty()) {
    std::string msg = "invalid gait:";
    for (const auto& pr : problems) msg += "\n  " + pr;
    throw InvalidGait(msg);
  }
  omega_ = std::sqrt(model.gravity_mps2 / p_.pendulum_length_m);
  if (!(omega_ > 0.0)) throw InvalidGait("invalid gait: the hip profile needs gravity > 0");
  shank_stance_ = model.link[0].length_m;
  thigh_stance_ = model.link[1].length_m;
  thigh_swing_ = model.link[3].length_m;
  shank_swing_ = model.link[4].length_m;
  if (p_.clearance_m >= p_.hip_height_m)
    throw InvalidGait(fmt::format("invalid gait:\n  gait.clearance_m: must be below the hip height {} m, got {}",
                                  p_.hip_height_m, p_.clearance_m));

  // Reachability: both legs must span foot-to-hip with a bent knee (a straight
  // knee is a kinematic singularity; its velocity would be unbounded).
  constexpr double kMargin = 1e-6;
  const int n = std::max(2, static_cast<int>(std::ceil(p_.period_s / 1e-3)));
  for (int k = 0; k <= n; ++k) {
    const double t = p_.period_s * k / n;
    const GaitPoints pts = points(t);
    struct Leg {
      const char* name;
      Vec2 d;
      double shank, thigh;
    } legs[2] = {{"stance", pts.hip, shank_stance_, thigh_stance_},
                 {"swing", pts.hip - pts.swing_foot, shank_swing_, thigh_swing_}};
    for (const auto& leg : legs) {
      const double r = leg.d.norm();
      const double c = knee_cos(r, leg.shank, leg.thigh);
      if (!(c < 1.0 - kMargin))
        throw InvalidGait(fmt::format(
            "invalid gait: the {} leg cannot reach: foot-to-hip distance {:.4f} m at t = {:.4f} s but the leg "
            "(shank {} m + thigh {} m) reaches at most {:.4f} m with a bent knee; lower gait.hip_height_m (= {}) "
            "or gait.step_length_m (= {})",
            leg.name, r, t, leg.shank, leg.thigh, leg.shank + leg.thigh, p_.hip_height_m, p_.step_length_m));
      if (!(c > -1.0 + kMargin))
        throw InvalidGait(fmt::format(
            "invalid gait: the {} leg cannot fold short enough: foot-to-hip distance {:.4f} m at t = {:.4f} s is "
            "below |shank - thigh| = {:.4f} m",
            leg.name, r, t, std::abs(leg.shank - leg.thigh)));
    }
  }
}

ClockGait::JetPoints ClockGait::jet_points(double t) const {
  const double S = p_.step_length_m, T = p_.period_s, h = p_.clearance_m;
  const Jet tj = Jet::variable(t);
  const Jet xh = (S / 2.0) * sinh(omega_ * (tj - T / 2.0)) / std::sinh(omega_ * T / 2.0);
  const Jet yh = Jet(p_.hip_height_m);
  const Jet phi = (2.0 * std::numbers::pi / T) * tj;
  const Jet xe = -S + (S / std::numbers::pi) * (phi - sin(phi));
  const Jet ye = (h / 2.0) * (1.0 - cos(phi));
  return {xh, yh, xe, ye};
}

GaitPoints ClockGait::points(double t) const {
  const JetPoints j = jet_points(t);
  return {Vec2(j.xh.v, j.yh.v), Vec2(j.xe.v, j.ye.v)};
}

GaitSample ClockGait::at(double t) const {
  const JetPoints j = jet_points(t);
  const auto stance = two_link_ik(j.xh, j.yh, shank_stance_, thigh_stance_);
  const auto swing = two_link_ik(j.xh - j.xe, j.yh - j.ye, shank_swing_, thigh_swing_);
  const Jet th[5] = {stance.shank, stance.thigh, Jet(p_.torso_angle_rad), -swing.thigh, -swing.shank};
  GaitSample g;
  for (int i = 0; i < 5; ++i) {
    g.theta[i] = th[i].v;
    g.dtheta[i] = th[i].d;
    g.ddtheta[i] = th[i].dd;
  }
  g.q = to_relative(g.theta);
  g.dq = to_relative(g.dtheta);
  g.ddq = to_relative(g.ddtheta);
  g.phase = t / p_.period_s;
  return g;
}

}  // namespace biped
