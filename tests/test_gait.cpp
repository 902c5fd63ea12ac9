// Verification of the clock-driven reference gait (docs/MODEL.md §5).
//
// Tolerances are about 10x the largest error observed; the observed values
// are printed ("[ residual ]") and recorded as test properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>

#include "biped/gait/clock_gait.hpp"
#include "biped/gait/leg_ik.hpp"
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"

#include "support.hpp"

namespace biped {
namespace {

using namespace test_support;

struct Fixture {
  GaitParams gp{};
  ModelParams mp = ModelParams::paper();
  ClockGait gait{gp, mp};
  Model model{mp};
};

const Fixture& fx() {
  static const Fixture f;
  return f;
}

// ---------------------------------------------------------------------------
TEST(Gait, DefaultsAreMODELmd) {
  const GaitParams g{};
  EXPECT_EQ(g.step_length_m, 0.30);
  EXPECT_EQ(g.period_s, 0.60);
  EXPECT_EQ(g.hip_height_m, 0.60);
  EXPECT_EQ(g.clearance_m, 0.04);
  EXPECT_EQ(g.torso_angle_rad, 0.0);
  EXPECT_EQ(g.pendulum_length_m, 0.655);
}

TEST(Gait, DerivativesMatchFiniteDifferences) {
  const auto& f = fx();
  const double T = f.gp.period_s;
  // 1e-6 balances truncation (ddq reaches 69 rad/s^2 and varies fast near the
  // ends of the step) against round-off.
  const double eps = 1e-6;
  double e_dq = 0.0, e_ddq = 0.0, e_theta = 0.0;
  for (int k = 0; k <= 600; ++k) {
    const double t = T * k / 600.0;
    const GaitSample g = f.gait.at(t);
    const GaitSample gp = f.gait.at(t + eps), gm = f.gait.at(t - eps);
    const Vec5 dq_fd = (gp.q - gm.q) / (2.0 * eps);
    const Vec5 ddq_fd = (gp.dq - gm.dq) / (2.0 * eps);
    e_dq = std::max(e_dq, (g.dq - dq_fd).cwiseAbs().maxCoeff());
    e_ddq = std::max(e_ddq, (g.ddq - ddq_fd).cwiseAbs().maxCoeff());
    e_theta = std::max(e_theta, (T_matrix() * g.theta - g.q).cwiseAbs().maxCoeff());
    e_theta = std::max(e_theta, (T_matrix() * g.dtheta - g.dq).cwiseAbs().maxCoeff());
    e_theta = std::max(e_theta, (T_matrix() * g.ddtheta - g.ddq).cwiseAbs().maxCoeff());
    EXPECT_EQ(g.theta[2], f.gp.torso_angle_rad);
    EXPECT_EQ(g.dtheta[2], 0.0);
    EXPECT_EQ(g.ddtheta[2], 0.0);
  }
  report("max |dq - FD(q)| (rad/s)", e_dq);
  report("max |ddq - FD(dq)| (rad/s^2)", e_ddq);
  report("max |T theta - q| (incl. derivatives)", e_theta);
  EXPECT_LT(e_dq, 2e-8);
  EXPECT_LT(e_ddq, 1e-7);
  EXPECT_LT(e_theta, 1e-13);
}

// The IK reproduces the hip and swing-foot paths of docs/MODEL.md §5 through the
// model's own forward kinematics, at position, velocity and acceleration level.
TEST(Gait, ForwardKinematicsReproducesHipAndSwingFoot) {
  const auto& f = fx();
  const double S = f.gp.step_length_m, T = f.gp.period_s, h = f.gp.clearance_m, yh = f.gp.hip_height_m;
  const double w = std::sqrt(f.mp.gravity_mps2 / f.gp.pendulum_length_m);
  double e_pos = 0.0, e_vel = 0.0, e_acc = 0.0;
  double prev_x = -1e9;
  for (int k = 0; k <= 600; ++k) {
    const double t = T * k / 600.0;
    const GaitSample g = f.gait.at(t);
    // docs/MODEL.md §5, written out
    const double sh = std::sinh(w * T / 2.0);
    const Vec2 hip(S / 2.0 * std::sinh(w * (t - T / 2.0)) / sh, yh);
    const Vec2 hip_v(S / 2.0 * w * std::cosh(w * (t - T / 2.0)) / sh, 0.0);
    const Vec2 hip_a(S / 2.0 * w * w * std::sinh(w * (t - T / 2.0)) / sh, 0.0);
    const double phi = 2.0 * kPi * t / T, dphi = 2.0 * kPi / T;
    const Vec2 foot(-S + S * (phi - std::sin(phi)) / kPi, h * (1.0 - std::cos(phi)) / 2.0);
    const Vec2 foot_v(S * (1.0 - std::cos(phi)) / kPi * dphi, h * std::sin(phi) / 2.0 * dphi);
    const Vec2 foot_a(S * std::sin(phi) / kPi * dphi * dphi, h * std::cos(phi) / 2.0 * dphi * dphi);

    const Vec2 p_hip = f.model.position(Point::Hip, g.theta);
    const Vec2 p_foot = f.model.position(Point::SwingFoot, g.theta);
    e_pos = std::max({e_pos, (p_hip - hip).cwiseAbs().maxCoeff(), (p_foot - foot).cwiseAbs().maxCoeff()});
    const Vec2 v_hip = f.model.jacobian(Point::Hip, g.theta) * g.dtheta;
    const Vec2 v_foot = f.model.jacobian(Point::SwingFoot, g.theta) * g.dtheta;
    e_vel = std::max({e_vel, (v_hip - hip_v).cwiseAbs().maxCoeff(), (v_foot - foot_v).cwiseAbs().maxCoeff()});
    const Vec2 a_hip = f.model.jacobian(Point::Hip, g.theta) * g.ddtheta +
                       f.model.jacobian_dot_times_velocity(Point::Hip, g.theta, g.dtheta);
    const Vec2 a_foot = f.model.jacobian(Point::SwingFoot, g.theta) * g.ddtheta +
                        f.model.jacobian_dot_times_velocity(Point::SwingFoot, g.theta, g.dtheta);
    e_acc = std::max({e_acc, (a_hip - hip_a).cwiseAbs().maxCoeff(), (a_foot - foot_a).cwiseAbs().maxCoeff()});

    // gait.points() agrees with the formulas
    const GaitPoints pts = f.gait.points(t);
    EXPECT_LT((pts.hip - hip).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((pts.swing_foot - foot).cwiseAbs().maxCoeff(), 1e-15);
    // hip height constant, hip moves forward within [-S/2, S/2], foot above ground
    EXPECT_NEAR(p_hip[1], yh, 1e-12);
    EXPECT_GE(p_hip[0], -S / 2.0 - 1e-12);
    EXPECT_LE(p_hip[0], S / 2.0 + 1e-12);
    EXPECT_GT(p_hip[0], prev_x);
    prev_x = p_hip[0];
    EXPECT_GE(p_foot[1], -1e-12);
    // knees flexed forward
    EXPECT_GT(g.q[1], 0.0) << "t = " << t;
    EXPECT_GT(g.q[4], 0.0) << "t = " << t;
  }
  report("max |FK position - docs/MODEL.md 5| (m)", e_pos);
  report("max |J dtheta - analytic velocity| (m/s)", e_vel);
  report("max |J ddtheta + Jdot dtheta - analytic acceleration| (m/s^2)", e_acc);
  EXPECT_LT(e_pos, 3e-15);
  EXPECT_LT(e_vel, 2e-14);
  EXPECT_LT(e_acc, 2e-13);
}

TEST(Gait, StepStartsAndEndsOnTheGround) {
  const auto& f = fx();
  const double S = f.gp.step_length_m, T = f.gp.period_s;
  const GaitSample g0 = f.gait.at(0.0), g1 = f.gait.at(T), gm = f.gait.at(T / 2.0);
  const Vec2 foot0 = f.model.position(Point::SwingFoot, g0.theta);
  const Vec2 foot1 = f.model.position(Point::SwingFoot, g1.theta);
  const Vec2 hip0 = f.model.position(Point::Hip, g0.theta);
  const Vec2 hip1 = f.model.position(Point::Hip, g1.theta);
  const double err =
      std::max({(foot0 - Vec2(-S, 0.0)).cwiseAbs().maxCoeff(), (foot1 - Vec2(S, 0.0)).cwiseAbs().maxCoeff(),
                (hip0 - Vec2(-S / 2.0, f.gp.hip_height_m)).cwiseAbs().maxCoeff(),
                (hip1 - Vec2(S / 2.0, f.gp.hip_height_m)).cwiseAbs().maxCoeff()});
  report("max |foot/hip at t = 0, T - expected| (m)", err);
  EXPECT_LT(err, 1e-12);
  // swing foot at rest at both ends, peak clearance at mid-step
  const double v_end = std::max((f.model.jacobian(Point::SwingFoot, g0.theta) * g0.dtheta).cwiseAbs().maxCoeff(),
                                (f.model.jacobian(Point::SwingFoot, g1.theta) * g1.dtheta).cwiseAbs().maxCoeff());
  report("max |swing-foot velocity at t = 0, T| (m/s)", v_end);
  EXPECT_LT(v_end, 1e-12);
  EXPECT_NEAR(f.model.position(Point::SwingFoot, gm.theta)[1], f.gp.clearance_m, 1e-12);
}

// Under leg exchange the end of the step is its start (positions and velocities).
TEST(Gait, PeriodicUnderLegExchange) {
  for (double torso : {0.0, -0.07, 0.1}) {
    GaitParams gp{};
    gp.torso_angle_rad = torso;
    const ClockGait gait(gp, ModelParams::paper());
    const GaitSample g0 = gait.at(0.0), g1 = gait.at(gp.period_s);
    const Mat5& Rq = relabel_matrix_relative();
    const double eq = (Rq * g1.q - g0.q).cwiseAbs().maxCoeff();
    const double edq = (Rq * g1.dq - g0.dq).cwiseAbs().maxCoeff();
    const double eth = (relabel_matrix_absolute() * g1.theta - g0.theta).cwiseAbs().maxCoeff();
    report("max |Rq q(T) - q(0)| (torso " + std::to_string(torso) + ")", eq);
    report("max |Rq dq(T) - dq(0)| (torso " + std::to_string(torso) + ")", edq);
    EXPECT_LT(eq, 1e-12);
    EXPECT_LT(edq, 1e-12);
    EXPECT_LT(eth, 1e-12);
    // the motion is not trivially constant
    EXPECT_GT((g1.q - g0.q).cwiseAbs().maxCoeff(), 0.1);
  }
}

// ---------------------------------------------------------------------------
TEST(Gait, UnreachableOrInvalidParametersThrow) {
  const ModelParams mp = ModelParams::paper();
  {
    GaitParams gp{};
    gp.hip_height_m = 0.7;  // legs are 0.634 m long
    expect_throw_with<InvalidGait>([&] { (void)ClockGait(gp, mp); }, {"hip_height_m", "0.7"});
  }
  {
    GaitParams gp{};
    gp.step_length_m = 0.8;  // hip 0.4 m ahead of the foot at 0.6 m height: 0.72 m
    expect_throw_with<InvalidGait>([&] { (void)ClockGait(gp, mp); }, {"step_length_m", "0.8"});
  }
  for (double T : {0.0, -0.6}) {
    GaitParams gp{};
    gp.period_s = T;
    expect_throw_with<InvalidGait>([&] { (void)ClockGait(gp, mp); }, {"period_s"});
  }
  {
    GaitParams gp{};
    gp.clearance_m = -0.01;
    expect_throw_with<InvalidGait>([&] { (void)ClockGait(gp, mp); }, {"clearance_m"});
  }
  {
    GaitParams gp{};
    gp.step_length_m = std::nan("");
    expect_throw_with<InvalidGait>([&] { (void)ClockGait(gp, mp); }, {"step_length_m"});
  }
  // InvalidGait is an invalid_argument (the CLI maps that to exit code 2).
  GaitParams gp{};
  gp.hip_height_m = 0.7;
  EXPECT_THROW((void)ClockGait(gp, mp), std::invalid_argument);
  EXPECT_NO_THROW((void)ClockGait(GaitParams{}, mp));
}

// The shared two-link IK (clock and phase gaits): the legs it returns span the
// foot-to-hip vector with the knee bent forward, and the double and Jet
// instantiations give the same angles.
TEST(Gait, TwoLinkIkSpansTheVectorInDoubleAndJet) {
  const double shank = 0.4, thigh = 0.45;
  for (const auto& [dx, dy] : {std::pair{0.1, 0.7}, std::pair{-0.15, 0.6}, std::pair{0.3, 0.5}}) {
    const auto a = detail::two_link_ik(dx, dy, shank, thigh);
    EXPECT_NEAR(shank * std::sin(a.shank) + thigh * std::sin(a.thigh), dx, 1e-14);
    EXPECT_NEAR(shank * std::cos(a.shank) + thigh * std::cos(a.thigh), dy, 1e-14);
    EXPECT_GT(a.shank, a.thigh);  // knee flexed forward
    EXPECT_NEAR(std::cos(a.shank - a.thigh), detail::knee_cos(std::hypot(dx, dy), shank, thigh), 1e-14);
    const auto j = detail::two_link_ik(Jet::variable(dx), Jet(dy), shank, thigh);
    EXPECT_EQ(j.shank.v, a.shank);
    EXPECT_EQ(j.thigh.v, a.thigh);
  }
}

}  // namespace
}  // namespace biped
