#include "biped/walk/double_support.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "biped/gait/closed_chain.hpp"

namespace biped {

namespace {

// The least hip speed the phase is planned with: a touchdown that stops the hip
// still gets a double support of finite length.
constexpr double kMinHipSpeed = 0.1;  // m/s
// The largest horizontal acceleration of the hip the phase plans (m/s^2).
constexpr double kMaxHipAccel = 1.0;

// Quintic from (p0, v0, 0) at s = 0 to (p1, 0, 0) at s = 1 over T seconds, s = t / T.
Jet quintic_to_rest(double p0, double v0, double p1, double T, double t) {
  const Jet u(t / T, 1.0 / T, 0.0);  // u = t / T, time the variable
  const Jet u2 = u * u, u3 = u2 * u;
  // H0 = 1 - 10u^3 + 15u^4 - 6u^5 (value 1 -> 0), H1 = u - 6u^3 + 8u^4 - 3u^5 (slope 1 -> 0).
  const Jet h0 = 1.0 - u3 * (10.0 - 15.0 * u + 6.0 * u2);
  const Jet h1 = u - u3 * (6.0 - 8.0 * u + 3.0 * u2);
  return p1 + (p0 - p1) * h0 + (v0 * T) * h1;
}

}  // namespace

bool DoubleSupportReference::start(const Model& nominal, const PhaseGaitParams& g, const Vec5& q, const Vec5& dq,
                                   std::string& why) {
  model_ = nominal.params();
  const Vec5 th = to_absolute(q), dth = to_absolute(dq);
  front_ = nominal.position(Point::SwingFoot, th);
  const Vec2 hip = nominal.position(Point::Hip, th);
  const Vec2 vhip = nominal.jacobian(Point::Hip, th) * dth;
  const double S = g.step_length_m, f = g.double_support_fraction;
  x0_ = hip[0];
  x1_ = front_[0] + (0.5 * f - 0.5) * S;
  vx_ = std::max(vhip[0], kMinHipSpeed);
  vx1_ = vx_;
  if (g.double_support_hip_speed_mps > 0.0) {
    // Braking shifts the weight to the front foot (and speeding up to the rear):
    // |a| <= kMaxHipAccel keeps both feet loaded, so a large speed error is
    // corrected over several steps.
    const double D = x1_ - x0_, v2 = g.double_support_hip_speed_mps * g.double_support_hip_speed_mps;
    const double lo = vx_ * vx_ - 2.0 * kMaxHipAccel * D, hi = vx_ * vx_ + 2.0 * kMaxHipAccel * D;
    vx1_ = std::sqrt(std::clamp(v2, std::max(lo, kMinHipSpeed * kMinHipSpeed), hi));
  }
  if (!(x1_ > x0_)) {
    why = fmt::format("the hip (x = {:.4f} m) is already past its double-support end x = {:.4f} m at the touchdown",
                      x0_, x1_);
    return false;
  }
  T_ = 2.0 * (x1_ - x0_) / (vx_ + vx1_);
  y_[0] = hip[1];
  y_[1] = vhip[1];
  y_[2] = g.hip_height_m + g.hip_bob_m * std::sin(std::numbers::pi * 0.5 * f);
  th_[0] = th[2];
  th_[1] = dth[2];
  th_[2] = g.torso_angle_rad;
  // Reachable along the whole path (the IK is checked at 1 ms and at both ends).
  GaitSample probe;
  const int n = std::max(2, static_cast<int>(std::ceil(T_ / 1e-3)));
  for (int k = 0; k <= n; ++k) {
    const double t = T_ * k / n;
    at(t, probe);
    if (!probe.q.allFinite()) {
      why = fmt::format("the double-support path leaves the legs' reach at t = {:.4f} s of {:.4f} s", t, T_);
      return false;
    }
  }
  return true;
}

void DoubleSupportReference::at(double t_in, GaitSample& out) const {
  const double t = std::clamp(t_in, 0.0, T_);
  // x0 + v0 t + a t^2 / 2 with a = (v1 - v0) / T: it ends at x1 with rate v1 since T = 2 (x1 - x0) / (v0 + v1).
  const double u = t / T_, a = (vx1_ - vx_) / T_;
  const Jet xh(x0_ + vx_ * t + 0.5 * a * t * t, vx_ + a * t, a);
  const Jet yh = quintic_to_rest(y_[0], y_[1], y_[2], T_, t);
  const Jet torso = quintic_to_rest(th_[0], th_[1], th_[2], T_, t);
  const ClosedChainPosture p = closed_chain_posture(model_, xh, yh, torso, front_);
  out.phase_indexed = false;
  out.phase = u;
  out.dphase = 1.0 / T_;
  out.grad_phase.setZero();
  out.dq_dphase.setZero();
  if (!p.reachable) {
    out.q.setConstant(std::numeric_limits<double>::quiet_NaN());
    out.dq = out.ddq = out.theta = out.dtheta = out.ddtheta = out.q;
    return;
  }
  out.theta = p.theta;
  out.dtheta = p.dtheta;
  out.ddtheta = p.ddtheta;
  out.q = to_relative(p.theta);
  out.dq = to_relative(p.dtheta);
  out.ddq = to_relative(p.ddtheta);
}

DoubleSupportTorque double_support_torque(const Model& m, const Vec5& q, const Vec5& dq, const RelativeDynamics& dyn,
                                          const Vec5& U) {
  using Mat7 = Eigen::Matrix<double, 7, 7>;
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  const Vec5 th = to_absolute(q), dth = to_absolute(dq);
  const Mat25 Jq = m.jacobian(Point::SwingFoot, th) * S_matrix();
  const Vec2 jdv = m.jacobian_dot_times_velocity(Point::SwingFoot, th, dth);
  // 1. min 1/2 |W (q_dd - U)|^2, W = diag(0, 1, 1, 1, 1), s.t. J_q q_dd = -Jdot dq:
  //    [W J^T; J 0] [q_dd; nu] = [W U; -Jdot dq] (regular: J_q[:,0] = (-y_f, x_f) != 0).
  Mat7 K = Mat7::Zero();
  K.diagonal().segment<4>(1).setOnes();
  K.topRightCorner<5, 2>() = Jq.transpose();
  K.bottomLeftCorner<2, 5>() = Jq;
  Vec7 b = Vec7::Zero();
  b.segment<4>(1) = U.tail<4>();
  b.tail<2>() = -jdv;
  DoubleSupportTorque out;
  out.ddq = K.partialPivLu().solve(b).head<5>();
  // 2. lambda: the ankle row and the equal friction ratios.
  const Vec5 r = dyn.H * out.ddq + dyn.B + dyn.G;
  const Vec2 acom =
      m.jacobian(Point::Com, th) * to_absolute(out.ddq) + m.jacobian_dot_times_velocity(Point::Com, th, dth);
  const Vec2 F = m.total_mass() * (acom + Vec2(0.0, m.params().gravity_mps2));
  //    [J00 J10; F_y -F_x] lambda = [r0; 0]; with no weight to share (F_y <= 0) the
  //    internal force is set to zero instead (lambda_x = F_x lambda_y / F_y has no meaning).
  Mat2 A;
  Vec2 rhs(r[0], 0.0);
  if (F[1] > 0.0)
    A << Jq(0, 0), Jq(1, 0), F[1], -F[0];
  else
    A << Jq(0, 0), Jq(1, 0), 1.0, 0.0;
  out.front_force = A.partialPivLu().solve(rhs);
  out.rear_force = F - out.front_force;
  // 3. the joint torques; row 0 is zero up to rounding, set exactly.
  out.tau_q = r - Jq.transpose() * out.front_force;
  out.tau_q[0] = 0.0;
  return out;
}

}  // namespace biped
