// Both feet with Coulomb friction in extended coordinates (model/contact_lcp.hpp).
// Each mode pair that an older, separately derived function covers is checked
// against it: single support (forward_dynamics and the ground reaction), double
// support (the 5 + 2 KKT system of model/double_support.hpp), the swap impact
// (impact_map), the two-foot touchdown (double_support_impact) and the sliding foot
// (model/sliding_foot.hpp, derived in the pinned foot's coordinates). Then the
// enumeration's properties on random landings: some mode is consistent, an impact
// never adds energy, and a stuck foot's impulse lies in the cone.
#include <gtest/gtest.h>

#include <random>

#include "biped/model/contact_lcp.hpp"
#include "biped/model/double_support.hpp"
#include "biped/model/impact.hpp"
#include "biped/model/sliding_foot.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;

const auto posture = test_support::ds_posture;
const auto normals = test_support::random_normals;
double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / (1.0 + b.norm()); }

TEST(ContactLcp, StanceStuckFrontInTheAirIsSingleSupport) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(1);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    FloatingState x;
    x.theta = posture(rng);
    x.dtheta = normals(rng, 1.0);
    const Vec5 tau = normals(rng, 20.0);
    const ContactSolution c = contact_dynamics(m, x, tau, FootMode::Stick, FootMode::Air, 0.7);
    ASSERT_TRUE(c.solvable);
    const Vec5 ddth = m.forward_dynamics(x.theta, x.dtheta, tau);
    const Vec2 F = m.total_mass() *
                   (m.jacobian(Point::Com, x.theta) * ddth +
                    m.jacobian_dot_times_velocity(Point::Com, x.theta, x.dtheta) + Vec2(0.0, m.params().gravity_mps2));
    worst = std::max({worst, rel(c.solution.head<5>(), ddth), c.solution.tail<2>().norm(), rel(c.rear.force, F)});
  }
  report("single_support_worst", worst);
  EXPECT_LT(worst, 1e-10);
}

TEST(ContactLcp, BothStuckIsDoubleSupport) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(2);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    FloatingState x;
    x.theta = posture(rng);
    x.dtheta = double_support_velocity(m, x.theta, normals(rng, 1.0));
    const Vec5 tau = normals(rng, 20.0);
    const ContactSolution c = contact_dynamics(m, x, tau, FootMode::Stick, FootMode::Stick, 0.7);
    ASSERT_TRUE(c.solvable);
    const DoubleSupportDynamics d = double_support_dynamics(m, x.theta, x.dtheta, tau);
    worst = std::max({worst, rel(c.solution.head<5>(), d.ddtheta), c.solution.tail<2>().norm(),
                      rel(c.rear.force, d.rear_force), rel(c.front.force, d.front_force)});
  }
  report("double_support_worst", worst);
  EXPECT_LT(worst, 1e-10);
}

// A force on the torso's centre of mass (a push): J^T F on the angles and F on the rear
// foot's rows; both feet stuck, that is the closed chain with J^T F added to its
// torques, the rear foot carrying F less (the robot's momentum balance).
TEST(ContactLcp, APushIsTheClosedChainWithItsGeneralisedForce) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(6);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    FloatingState x;
    x.theta = posture(rng);
    x.dtheta = double_support_velocity(m, x.theta, normals(rng, 1.0));
    const Vec5 tau = normals(rng, 20.0);
    const Vec2 F(300.0 * std::cos(i), 300.0 * std::sin(i));
    const Vec5 tau_push = tau + m.link_com_jacobian(2, x.theta).transpose() * F;
    const ContactSolution c = contact_dynamics(m, x, tau_push, FootMode::Stick, FootMode::Stick, 0.7, F);
    const DoubleSupportDynamics d = double_support_dynamics(m, x.theta, x.dtheta, tau_push);
    worst = std::max({worst, rel(c.solution.head<5>(), d.ddtheta), c.solution.tail<2>().norm(),
                      rel(c.front.force, d.front_force), rel(c.rear.force, d.rear_force - F)});
  }
  report("push_worst", worst);
  EXPECT_LT(worst, 1e-10);
}

TEST(ContactLcp, FrontSlidingIsTheSlidingFootModel) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    FloatingState x;
    x.theta = posture(rng);
    x.dtheta = normals(rng, 1.0);
    const Vec5 tau = normals(rng, 20.0);
    for (int s : {1, -1}) {
      const ContactSolution c =
          contact_dynamics(m, x, tau, FootMode::Stick, s > 0 ? FootMode::SlideForward : FootMode::SlideBack, 0.7);
      const SlidingFootDynamics d = sliding_foot_dynamics(m, x.theta, x.dtheta, tau, 0.7, s);
      ASSERT_TRUE(c.solvable);
      if (!d.solvable) continue;  // J_y H^-1 w <= 0: the pinned-foot form does not compute it
      worst = std::max({worst, rel(c.solution.head<5>(), d.ddtheta), c.solution.tail<2>().norm(),
                        rel(c.front.force, d.sliding_force), rel(c.rear.force, d.pinned_force)});
      EXPECT_NEAR(c.front.acceleration[1], 0.0, 1e-9);
    }
  }
  report("sliding_foot_worst", worst);
  EXPECT_LT(worst, 1e-10);
}

TEST(ContactLcp, ImpactsAreTheExistingImpactMaps) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(4);
  double worst_swap = 0.0, worst_both = 0.0, worst_slide = 0.0;
  for (int i = 0; i < 200; ++i) {
    FloatingState x;
    x.theta = posture(rng);
    x.dtheta = normals(rng, 1.0);
    const ImpactResult im = impact_map(m, x.theta, x.dtheta, 0.7);
    const ContactSolution a = contact_impact(m, x, FootMode::Air, FootMode::Stick, 0.7);
    ASSERT_TRUE(a.solvable);
    worst_swap = std::max({worst_swap, rel(a.solution.head<5>(), im.dtheta_plus),
                           rel(a.solution.tail<2>(), im.base_velocity_plus), rel(a.front.force, im.impulse)});
    const DoubleSupportImpact di = double_support_impact(m, x.theta, x.dtheta, 0.7);
    const ContactSolution b = contact_impact(m, x, FootMode::Stick, FootMode::Stick, 0.7);
    worst_both = std::max({worst_both, rel(b.solution.head<5>(), di.dtheta_plus), b.solution.tail<2>().norm(),
                           rel(b.front.force, di.front_impulse), rel(b.rear.force, di.rear_impulse)});
    const SlidingLanding sl = sliding_landing(m, x.theta, x.dtheta, 0.7);
    if (!sl.solvable) continue;
    const ContactSolution c =
        contact_impact(m, x, FootMode::Stick, sl.s > 0 ? FootMode::SlideForward : FootMode::SlideBack, 0.7);
    worst_slide = std::max({worst_slide, rel(c.solution.head<5>(), sl.dtheta_plus), c.solution.tail<2>().norm(),
                            rel(c.front.force, sl.landing_impulse), rel(c.rear.force, sl.pinned_impulse)});
  }
  report("swap_impact_worst", worst_swap);
  report("two_foot_impact_worst", worst_both);
  report("sliding_landing_worst", worst_slide);
  EXPECT_LT(worst_swap, 1e-10);
  EXPECT_LT(worst_both, 1e-10);
  EXPECT_LT(worst_slide, 1e-10);
}

// Random landings of the front foot (both feet on the ground, the rear at rest,
// the front moving down at up to 0.5 m/s in any direction in the lower half-plane):
// the enumeration always finds a consistent mode, which never adds energy and
// whose impulses push inside the cone where a foot sticks.
TEST(ContactLcp, EveryLandingHasAConsistentModeThatLosesEnergy) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-3.1, -0.04), speed(0.001, 0.5);
  int none = 0, several = 0, counts[4][4] = {};
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    FloatingState x;
    x.theta = posture(rng);
    const Mat25 J = m.jacobian(Point::SwingFoot, x.theta);
    const double a = ang(rng), v = speed(rng);
    const Vec2 vf(v * std::cos(a), v * std::sin(a));
    // The H-nearest rates with the rear foot at rest and the front foot at vf.
    const Mat5 H = m.mass_matrix(x.theta);
    const Eigen::Matrix<double, 5, 2> HiJt = H.ldlt().solve(J.transpose());
    x.dtheta = HiJt * (J * HiJt).ldlt().solve(vf);
    const ContactLcp lcp = contact_impact_lcp(m, x, 0.7, LcpFeet{});
    if (lcp.consistent_modes == 0) {
      ++none;
      continue;
    }
    if (lcp.consistent_modes > 1) ++several;
    const ContactSolution& c = lcp.chosen;
    ++counts[static_cast<int>(c.rear.mode)][static_cast<int>(c.front.mode)];
    EXPECT_LE(c.ke_after_J, c.ke_before_J * (1 + 1e-12) + 1e-15);
    for (const FootResult* f : {&c.rear, &c.front}) {
      EXPECT_GE(f->force[1], 0.0);
      EXPECT_LE(std::abs(f->force[0]), 0.7 * f->force[1] * (1 + 1e-12) + 1e-15);
    }
  }
  report("landings_without_consistent_mode", none);
  report("landings_with_several_modes", several);
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      if (counts[a][b])
        report(std::string("mode_") + to_string(static_cast<FootMode>(a)) + "_" + to_string(static_cast<FootMode>(b)),
               counts[a][b]);
  EXPECT_EQ(none, 0);
}

}  // namespace
}  // namespace biped
