#include "biped/model/double_support.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <fmt/format.h>

namespace biped {

namespace {

using Mat7 = Eigen::Matrix<double, 7, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

// F_rear = M (a_com + g e_y) - lambda, with a_com = J_com theta_dd + Jdot_com theta_d.
Vec2 rear_force(const Model& m, const Vec5& theta, const Vec5& dtheta, const Vec5& ddtheta, const Vec2& front) {
  const Vec2 a_com = m.jacobian(Point::Com, theta) * ddtheta + m.jacobian_dot_times_velocity(Point::Com, theta, dtheta);
  return m.total_mass() * (a_com + Vec2(0.0, m.params().gravity_mps2)) - front;
}

}  // namespace

DoubleSupportDynamics double_support_dynamics(const Model& m, const Vec5& theta, const Vec5& dtheta,
                                              const Vec5& tau_theta) {
  const Dynamics d = m.dynamics(theta, dtheta);
  const Mat25 J = m.jacobian(Point::SwingFoot, theta);
  Mat7 A = Mat7::Zero();
  A.topLeftCorner<5, 5>() = d.H;
  A.topRightCorner<5, 2>() = -J.transpose();
  A.bottomLeftCorner<2, 5>() = J;
  Vec7 b;
  b.head<5>() = tau_theta - d.B - d.G;
  b.tail<2>() = -m.jacobian_dot_times_velocity(Point::SwingFoot, theta, dtheta);
  const Vec7 x = A.partialPivLu().solve(b);
  DoubleSupportDynamics out;
  out.ddtheta = x.head<5>();
  out.front_force = x.tail<2>();
  out.rear_force = rear_force(m, theta, dtheta, out.ddtheta, out.front_force);
  return out;
}

DoubleSupportDynamics double_support_dynamics_projected(const Model& m, const Vec5& theta, const Vec5& dtheta,
                                                        const Vec5& tau_theta) {
  const Dynamics d = m.dynamics(theta, dtheta);
  const Mat25 J = m.jacobian(Point::SwingFoot, theta);
  const Eigen::LLT<Mat5> H(d.H);
  const Vec5 free = H.solve(tau_theta - d.B - d.G);  // the unconstrained theta_dd
  const Eigen::Matrix<double, 5, 2> HiJt = H.solve(J.transpose());
  const Eigen::Matrix2d S = J * HiJt;  // J H^-1 J^T
  DoubleSupportDynamics out;
  out.front_force = S.ldlt().solve(-m.jacobian_dot_times_velocity(Point::SwingFoot, theta, dtheta) - J * free);
  out.ddtheta = free + HiJt * out.front_force;
  out.rear_force = rear_force(m, theta, dtheta, out.ddtheta, out.front_force);
  return out;
}

Vec5 double_support_velocity(const Model& m, const Vec5& theta, const Vec5& dtheta) {
  const Eigen::LLT<Mat5> H(m.mass_matrix(theta));
  const Mat25 J = m.jacobian(Point::SwingFoot, theta);
  const Eigen::Matrix<double, 5, 2> HiJt = H.solve(J.transpose());
  return dtheta - HiJt * (J * HiJt).ldlt().solve(J * dtheta);
}

std::string DoubleSupportImpact::problem() const {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
  if (!front_normal_ok) add(fmt::format("front-foot impulse F_y = {:.4g} N s <= 0", front_impulse[1]));
  if (!front_friction_ok && front_normal_ok)
    add(fmt::format("front-foot impulse |F_x|/F_y = {:.3f} > mu = {}", std::abs(front_impulse[0]) / front_impulse[1],
                    mu));
  if (!rear_normal_ok)
    add(fmt::format("rear-foot impulse F_y = {:.4g} N s < 0 (the ground would pull)", rear_impulse[1]));
  if (!rear_friction_ok && rear_normal_ok)
    add(fmt::format("rear-foot impulse |F_x| = {:.4g} N s > mu F_y = {:.4g} N s", std::abs(rear_impulse[0]),
                    mu * rear_impulse[1]));
  return out;
}

DoubleSupportImpact double_support_impact(const Model& m, const Vec5& theta, const Vec5& dtheta_minus, double mu,
                                          double pull_tol_Ns) {
  const Mat5 H = m.mass_matrix(theta);
  const Eigen::LLT<Mat5> Hf(H);
  const Mat25 J = m.jacobian(Point::SwingFoot, theta);
  const Mat25 Jc = m.jacobian(Point::Com, theta);
  const Eigen::Matrix<double, 5, 2> HiJt = Hf.solve(J.transpose());
  DoubleSupportImpact r;
  r.mu = mu;
  r.front_impulse = -(J * HiJt).ldlt().solve(J * dtheta_minus);
  r.dtheta_plus = dtheta_minus + HiJt * r.front_impulse;
  r.rear_impulse = m.total_mass() * (Jc * (r.dtheta_plus - dtheta_minus)) - r.front_impulse;
  r.ke_before_J = 0.5 * dtheta_minus.dot(H * dtheta_minus);
  r.ke_after_J = 0.5 * r.dtheta_plus.dot(H * r.dtheta_plus);
  const Vec2 f = r.front_impulse, b = r.rear_impulse;
  r.front_normal_ok = f[1] > 0.0;
  r.front_friction_ok = std::abs(f[0]) <= mu * f[1];
  r.rear_within_tol = b.norm() <= pull_tol_Ns;
  r.rear_normal_ok = b[1] >= 0.0 || r.rear_within_tol;
  r.rear_friction_ok = std::abs(b[0]) <= mu * b[1] || r.rear_within_tol;
  return r;
}

}  // namespace biped
