#include "biped/model/sliding_foot.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <fmt/format.h>

namespace biped {

namespace {
bool pushes_inside(const Vec2& f, double mu) { return f[1] >= 0.0 && std::abs(f[0]) <= mu * f[1]; }
}  // namespace

SlidingFootDynamics sliding_foot_dynamics(const Model& m, const Vec5& theta, const Vec5& dtheta, const Vec5& tau_theta,
                                          double mu, int s) {
  SlidingFootDynamics d;
  const Dynamics dyn = m.dynamics(theta, dtheta);
  const Eigen::LDLT<Mat5> H(dyn.H);
  const Mat25 J = m.jacobian(Point::SwingFoot, theta);
  const Vec5 w = (J.row(1) - mu * s * J.row(0)).transpose();
  const Vec5 a0 = H.solve(tau_theta - dyn.B - dyn.G);
  const Vec5 hw = H.solve(w);
  const double den = J.row(1).dot(hw);
  if (!(den > 0.0)) return d;
  const double c_y = m.jacobian_dot_times_velocity(Point::SwingFoot, theta, dtheta)[1];
  d.solvable = true;
  d.normal_force_N = -(c_y + J.row(1).dot(a0)) / den;
  d.ddtheta = a0 + d.normal_force_N * hw;
  d.sliding_force = Vec2(-mu * s * d.normal_force_N, d.normal_force_N);
  const Vec2 a_com =
      m.jacobian(Point::Com, theta) * d.ddtheta + m.jacobian_dot_times_velocity(Point::Com, theta, dtheta);
  d.pinned_force = m.total_mass() * (a_com + Vec2(0.0, m.params().gravity_mps2)) - d.sliding_force;
  return d;
}

SlidingLanding sliding_landing(const Model& m, const Vec5& theta, const Vec5& dtheta_minus, double mu) {
  SlidingLanding r;
  const Mat5 Hm = m.mass_matrix(theta);
  const Eigen::LDLT<Mat5> H(Hm);
  const Mat25 J = m.jacobian(Point::SwingFoot, theta);
  const double vx = J.row(0).dot(dtheta_minus);
  r.s = vx > 0.0 ? 1 : vx < 0.0 ? -1 : 0;
  r.ke_before_J = 0.5 * dtheta_minus.dot(Hm * dtheta_minus);
  if (r.s == 0) return r;
  const Vec5 w = (J.row(1) - mu * r.s * J.row(0)).transpose();
  const Vec5 hw = H.solve(w);
  const double den = J.row(1).dot(hw);
  if (!(den > 0.0)) return r;
  r.solvable = true;
  const double pn = -J.row(1).dot(dtheta_minus) / den;
  r.normal_ok = pn >= 0.0;
  r.dtheta_plus = dtheta_minus + pn * hw;
  r.landing_impulse = Vec2(-mu * r.s * pn, pn);
  r.tangential_velocity_plus = J.row(0).dot(r.dtheta_plus);
  r.direction_ok = r.s * r.tangential_velocity_plus >= 0.0;
  const Mat25 Jc = m.jacobian(Point::Com, theta);
  r.pinned_impulse = m.total_mass() * (Jc * (r.dtheta_plus - dtheta_minus)) - r.landing_impulse;
  r.pinned_ok = pushes_inside(r.pinned_impulse, mu);
  r.ke_after_J = 0.5 * r.dtheta_plus.dot(Hm * r.dtheta_plus);
  return r;
}

std::string SlidingLanding::problem() const {
  if (valid()) return "";
  if (s == 0) return "the landing foot has no tangential velocity (it cannot slide)";
  if (!solvable) return "no consistent sliding impulse (Painleve's case)";
  if (!normal_ok)
    return fmt::format("sliding {} the landing foot's normal impulse would pull ({:.4g} N s)",
                       s > 0 ? "forward" : "back", landing_impulse[1]);
  if (!direction_ok)
    return fmt::format("friction would reverse the slide (tangential velocity {:.4g} m/s after it)",
                       tangential_velocity_plus);
  return fmt::format("the pinned foot's impulse ({:.4g}, {:.4g}) N s would pull or slip", pinned_impulse[0],
                     pinned_impulse[1]);
}

}  // namespace biped
