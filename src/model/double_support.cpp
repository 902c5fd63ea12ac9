#include "biped/model/double_support.hpp"

#include <Eigen/Dense>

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
  const Vec5 free = H.solve(tau_theta - d.B - d.G);                    // the unconstrained theta_dd
  const Eigen::Matrix<double, 5, 2> HiJt = H.solve(J.transpose());
  const Eigen::Matrix2d S = J * HiJt;                                   // J H^-1 J^T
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

}  // namespace biped
