// Double support (model/double_support.hpp): the closed chain of both feet on
// the ground. Checked against its projected twin, against the same robot seen
// from the other foot (the legs relabelled: the rear foot's force must be what
// that model finds at its front foot), and by a passive motion that must keep
// the front foot still and conserve energy.
#include <gtest/gtest.h>

#include <random>

#include "biped/model/double_support.hpp"
#include "biped/model/impact.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;
const auto posture = test_support::ds_posture;
const auto random_rates = test_support::random_normals;

// The same robot with its legs swapped, in absolute angles: the front foot becomes
// the origin. theta' = P theta with P = the signed reversal (-th5, -th4, th3, -th2, -th1)
// (docs/MODEL.md §1: the stance links are measured from the upward vertical, the swing
// links from the downward one). P is orthogonal, so generalized forces map by P too.
Vec5 swap_legs(const Vec5& v) {
  Vec5 w;
  w << -v[4], -v[3], v[2], -v[1], -v[0];
  return w;
}

// A random closed-chain state: a posture, a velocity with the front foot at rest, torques.
struct State {
  Vec5 th, dth, tau;
};
State random_state(const Model& m, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  State x{posture(rng), Vec5::Zero(), Vec5::Zero()};
  for (int i = 0; i < 5; ++i) x.dth[i] = n(rng), x.tau[i] = 20 * n(rng);
  x.dth = double_support_velocity(m, x.th, x.dth);
  return x;
}

TEST(DoubleSupport, KktAndProjectedFormsAgree) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    const auto [th, dth, tau] = random_state(m, rng);
    const auto a = double_support_dynamics(m, th, dth, tau);
    const auto b = double_support_dynamics_projected(m, th, dth, tau);
    worst = std::max({worst, (a.ddtheta - b.ddtheta).cwiseAbs().maxCoeff() / (1 + a.ddtheta.cwiseAbs().maxCoeff()),
                      (a.front_force - b.front_force).cwiseAbs().maxCoeff() / (1 + a.front_force.norm())});
    // The front foot does not accelerate: J theta_dd + Jdot theta_d = 0.
    const Vec2 acc =
        m.jacobian(Point::SwingFoot, th) * a.ddtheta + m.jacobian_dot_times_velocity(Point::SwingFoot, th, dth);
    EXPECT_LT(acc.cwiseAbs().maxCoeff(), 1e-9) << k;
    // With the constraint force added as an external force, the single-support model gives the same motion.
    const Vec5 free = m.forward_dynamics(th, dth, tau + m.jacobian(Point::SwingFoot, th).transpose() * a.front_force);
    EXPECT_LT((free - a.ddtheta).cwiseAbs().maxCoeff(), 1e-9 * (1 + a.ddtheta.norm())) << k;
  }
  report("kkt_vs_projected", worst);
  EXPECT_LT(worst, 1e-12);
}

// Seen from the front foot, the robot is the same robot (symmetric legs) with the
// legs swapped, translated by the front foot's position: its front foot is our rear
// foot, so its front force is our rear force, and its motion is ours, swapped.
TEST(DoubleSupport, RearFootForceIsWhatTheOtherFootsModelFinds) {
  for (const ModelParams& p : {ModelParams::paper(), ModelParams::rabbit()}) {
    const Model m(p);
    std::mt19937 rng(11);
    double worst = 0.0;
    for (int k = 0; k < 30; ++k) {
      const auto [th, dth, tau] = random_state(m, rng);
      const auto here = double_support_dynamics(m, th, dth, tau);
      const auto there = double_support_dynamics(m, swap_legs(th), swap_legs(dth), swap_legs(tau));
      // The swapped posture puts its front foot where our rear foot is, relative to the other.
      const Vec2 front = m.position(Point::SwingFoot, th);
      EXPECT_LT((m.position(Point::SwingFoot, swap_legs(th)) + front).cwiseAbs().maxCoeff(), 1e-12);
      worst = std::max(
          {worst, (there.front_force - here.rear_force).cwiseAbs().maxCoeff() / (1 + here.rear_force.norm()),
           (there.rear_force - here.front_force).cwiseAbs().maxCoeff() / (1 + here.front_force.norm()),
           (there.ddtheta - swap_legs(here.ddtheta)).cwiseAbs().maxCoeff() / (1 + here.ddtheta.cwiseAbs().maxCoeff())});
    }
    report("other_foot_model", worst);
    EXPECT_LT(worst, 1e-12);
  }
}

// Standing still in a symmetric posture, held by the torques that keep it still,
// the two feet carry the weight between them and no net horizontal force.
TEST(DoubleSupport, AtRestTheFeetCarryTheWeight) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(3);
  const Vec5 th = posture(rng), zero = Vec5::Zero();
  // Any tau gives forces summing to M (a_com + g); with theta_dd = 0 (tau = G + J^T lambda
  // for some lambda) they sum to M g.
  const Vec2 lambda(15.0, 120.0);
  const Vec5 tau = m.gravity(th) - m.jacobian(Point::SwingFoot, th).transpose() * lambda;
  const auto d = double_support_dynamics(m, th, zero, tau);
  EXPECT_LT(d.ddtheta.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(d.front_force[0], lambda[0], 1e-8);
  EXPECT_NEAR(d.front_force[1], lambda[1], 1e-8);
  EXPECT_NEAR(d.front_force[1] + d.rear_force[1], m.total_mass() * m.params().gravity_mps2, 1e-8);
  EXPECT_NEAR(d.front_force[0] + d.rear_force[0], 0.0, 1e-8);
}

// Passive motion (tau = 0) of the closed chain from a consistent state, RK4: the
// constraint forces do no work (the front foot does not move), so the energy is
// conserved, and the front foot stays where it started.
TEST(DoubleSupport, PassiveMotionConservesEnergyAndKeepsTheFrontFootStill) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(5);
  Vec5 th = posture(rng), dth;
  dth << 0.4, -0.3, 0.2, 0.5, -0.6;
  dth = double_support_velocity(m, th, dth);
  const Vec2 foot0 = m.position(Point::SwingFoot, th);
  auto energy = [&](const Vec5& a, const Vec5& b) { return m.kinetic_energy(a, b) + m.potential_energy(a); };
  const double e0 = energy(th, dth);
  const Vec5 tau = Vec5::Zero();
  auto f = [&](const Vec5& a, const Vec5& b) { return double_support_dynamics(m, a, b, tau).ddtheta; };
  const double h = 1e-4;
  double drift = 0.0, foot = 0.0;
  for (int k = 0; k < 1000; ++k) {  // 0.1 s
    const Vec5 k1v = dth, k1a = f(th, dth);
    const Vec5 k2v = dth + 0.5 * h * k1a, k2a = f(th + 0.5 * h * k1v, k2v);
    const Vec5 k3v = dth + 0.5 * h * k2a, k3a = f(th + 0.5 * h * k2v, k3v);
    const Vec5 k4v = dth + h * k3a, k4a = f(th + h * k3v, k4v);
    th += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    dth += h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
    drift = std::max(drift, std::abs(energy(th, dth) - e0));
    foot = std::max(foot, (m.position(Point::SwingFoot, th) - foot0).norm());
  }
  report("energy_drift_J", drift);
  report("front_foot_drift_m", foot);
  EXPECT_LT(drift, 1e-12);
  EXPECT_LT(foot, 1e-13);
}

// The plastic front-foot touchdown that keeps the rear foot down: the front foot
// ends at rest, and the velocity change is H-orthogonal to the closed chain's motions.
TEST(DoubleSupport, TouchdownVelocityStopsTheFrontFootAndIsTheNearestInH) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(9);
  const Vec5 th = posture(rng);
  Vec5 dth;
  dth << 0.8, 0.1, -0.2, 1.1, -0.4;
  const Vec5 plus = double_support_velocity(m, th, dth);
  const Mat25 J = m.jacobian(Point::SwingFoot, th);
  EXPECT_LT((J * plus).cwiseAbs().maxCoeff(), 1e-12);
  // Any closed-chain velocity w (J w = 0) is H-orthogonal to the jump.
  const Vec5 w = double_support_velocity(m, th, Vec5(0.3, -0.7, 0.2, 0.9, 0.1));
  EXPECT_LT(std::abs((plus - dth).dot(m.mass_matrix(th) * w)), 1e-12);
  // A second touchdown changes nothing.
  EXPECT_LT((double_support_velocity(m, th, plus) - plus).cwiseAbs().maxCoeff(), 1e-13);
}

// The two-foot touchdown against the extended coordinates of model/impact.hpp:
// q_e = (theta, x_b, y_b), De the 7x7 kinetic-energy matrix, and two stops, the
// front foot ([J_f, I2] dq_e+ = 0) and the rear foot (v_b+ = 0), solved as one
// 11x11 KKT system whose multipliers are the two impulses. Independent of
// double_support_impact(), which finds the rear impulse from the linear momentum.
TEST(DoubleSupport, TouchdownImpulsesMatchTheExtendedCoordinatesWithBothFeetStopped) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(13);
  double worst = 0.0, worst_L = 0.0, worst_carnot = 0.0;
  for (int k = 0; k < 30; ++k) {
    const Vec5 th = posture(rng), dth = random_rates(rng, 1.0);
    const DoubleSupportImpact r = double_support_impact(m, th, dth, 0.7);
    const double M = m.total_mass();
    const Mat5 H = m.mass_matrix(th);
    const Mat25 Jc = m.jacobian(Point::Com, th), Jf = m.jacobian(Point::SwingFoot, th);
    Eigen::Matrix<double, 11, 11> K = Eigen::Matrix<double, 11, 11>::Zero();
    K.block<5, 5>(0, 0) = H;
    K.block<5, 2>(0, 5) = M * Jc.transpose();
    K.block<2, 5>(5, 0) = M * Jc;
    K.block<2, 2>(5, 5) = M * Mat2::Identity();
    Eigen::Matrix<double, 4, 7> E = Eigen::Matrix<double, 4, 7>::Zero();
    E.block<2, 5>(0, 0) = Jf;
    E.block<2, 2>(0, 5) = Mat2::Identity();
    E.block<2, 2>(2, 5) = Mat2::Identity();
    K.block<7, 4>(0, 7) = -E.transpose();
    K.block<4, 7>(7, 0) = E;
    Eigen::Matrix<double, 11, 1> rhs = Eigen::Matrix<double, 11, 1>::Zero();
    Eigen::Matrix<double, 7, 1> dqe = Eigen::Matrix<double, 7, 1>::Zero();
    dqe.head<5>() = dth;
    rhs.head<7>() = K.block<7, 7>(0, 0) * dqe;
    const Eigen::Matrix<double, 11, 1> x = K.fullPivLu().solve(rhs);
    const double scale = 1 + r.front_impulse.norm() + r.rear_impulse.norm();
    worst = std::max({worst, (x.head<5>() - r.dtheta_plus).cwiseAbs().maxCoeff() / (1 + dth.norm()),
                      (x.segment<2>(7) - r.front_impulse).cwiseAbs().maxCoeff() / scale,
                      (x.segment<2>(9) - r.rear_impulse).cwiseAbs().maxCoeff() / scale});
    // Angular momentum about the front foot is kept (the rear impulse acts at the
    // origin, its moment about the front foot is -p_f x Lambda_r), and about the rear
    // foot it changes by p_f x Lambda_f: both from link COMs and inertias (model/impact.hpp).
    const Vec2 pf = m.position(Point::SwingFoot, th);
    const double cross_f = pf[0] * r.front_impulse[1] - pf[1] * r.front_impulse[0];
    const double dL_rear = angular_momentum_about(m, th, r.dtheta_plus, Vec2::Zero(), Vec2::Zero()) -
                           angular_momentum_about(m, th, dth, Vec2::Zero(), Vec2::Zero());
    worst_L = std::max(worst_L, std::abs(dL_rear - cross_f) / (1 + std::abs(cross_f)));
    // Carnot: a plastic impact loses the kinetic energy of the velocity jump.
    const Vec5 jump = r.dtheta_plus - dth;
    worst_carnot =
        std::max(worst_carnot, std::abs(r.ke_before_J - r.ke_after_J - 0.5 * jump.dot(H * jump)) / (1 + r.ke_before_J));
    EXPECT_LT((Jf * r.dtheta_plus).norm(), 1e-12) << k;
    EXPECT_LE(r.ke_after_J, r.ke_before_J + 1e-12) << k;
  }
  report("two_foot_touchdown_vs_extended", worst);
  report("two_foot_touchdown_momentum", worst_L);
  report("two_foot_touchdown_carnot", worst_carnot);
  EXPECT_LT(worst, 1e-11);
  EXPECT_LT(worst_L, 1e-11);
  EXPECT_LT(worst_carnot, 1e-11);
}

// Complementarity of the touchdown: when keeping the rear foot down would need it
// to pull (Lambda_r,y < 0) the two-foot touchdown is refused and says so.
TEST(DoubleSupport, TouchdownRefusesARearFootThatWouldPull) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(17);
  int refused = 0, kept = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec5 th = posture(rng), dth = random_rates(rng, 2.0);
    const DoubleSupportImpact r = double_support_impact(m, th, dth, 0.7);
    EXPECT_EQ(r.rear_normal_ok, r.rear_impulse[1] >= 0.0);
    EXPECT_EQ(r.front_normal_ok, r.front_impulse[1] > 0.0);
    EXPECT_EQ(r.valid(), r.problem().empty()) << r.problem();
    if (!r.rear_normal_ok) {
      ++refused;
      EXPECT_NE(r.problem().find("rear-foot impulse F_y"), std::string::npos) << r.problem();
    }
    if (r.rear_normal_ok) ++kept;
  }
  // Both outcomes occur among random pre-impact rates, so the checks above were exercised
  // (the walking tests have touchdowns that are valid in every respect).
  EXPECT_GT(refused, 10);
  EXPECT_GT(kept, 10);
}

}  // namespace
}  // namespace biped
