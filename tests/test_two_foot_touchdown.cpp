// The touchdown with both feet unilateral (model/two_foot_touchdown.hpp): of
// its two cases, the stance foot held (its impulse must push) or free (it must
// leave the ground), exactly one is consistent at every landing, and each case's
// impact is what it claims (momentum, the feet's velocities).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "biped/gait/phase_gait.hpp"
#include "biped/model/two_foot_touchdown.hpp"

namespace biped {
namespace {

// Landings at the double support's posture: the front foot landing in front of
// the rear one (the touchdown), and the rear foot landing behind the front one
// (a micro-flight's re-landing: the same posture in the other legs' labels). With
// the cone out of the way, the two cases never both hold. For the front foot
// landing within 78.75 degrees of the downward vertical one of them always holds
// (measured: a nearly horizontal landing can make both feet pull). Landing behind,
// some fast landings have neither: the LCP's third case, the held foot's impulse
// alone throwing the landing foot up, which the walker reports as an invalid
// impact (the re-landings of a walk are slow and nearly vertical; measured below).
TEST(TwoFootTouchdown, ExactlyOneCaseIsConsistentAtEveryLanding) {
  const Model m(ModelParams::paper());
  PhaseGaitParams g;
  g.double_support_fraction = 0.15;
  const PhaseGait gait(g, m.params());
  const Vec5 touchdown = gait.at(1.0 - 0.5 * g.double_support_fraction).theta;  // both feet on the ground
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const double mu = 1e9;  // the cone out of the way: the normal complementarity alone
  for (const bool behind : {false, true}) {
    SCOPED_TRACE(behind ? "the rear foot landing behind" : "the front foot landing in front");
    const Vec5 theta = behind ? relabel_absolute(touchdown) : touchdown;
    ASSERT_NEAR(m.position(Point::SwingFoot, theta)[1], 0.0, 1e-9);
    int both = 0, lifts = 0, tested = 0, steep = 0;
    for (int k = 0; k < 2000; ++k) {
      Vec5 dth;
      for (int i = 0; i < 5; ++i) dth[i] = n(rng);
      const Vec2 v_landing = m.jacobian(Point::SwingFoot, theta) * dth;
      if (!(v_landing[1] < 0.0)) continue;  // a landing foot moves down
      ++tested;
      const TwoFootTouchdown t = two_foot_touchdown(m, theta, dth, mu);
      const bool held = t.both.rear_impulse[1] >= 0.0 && t.both.front_impulse[1] > 0.0;
      const bool free = t.lifts.base_velocity_plus[1] > 0.0 && t.lifts.impulse[1] > 0.0;
      EXPECT_FALSE(held && free) << "state " << k << ": both cases";
      if (std::atan2(std::abs(v_landing[0]), -v_landing[1]) < 7.0 * 3.14159265358979 / 16.0) {
        ++steep;
        if (!behind)
          EXPECT_TRUE(held || free) << "state " << k << ": neither case, rear impulse " << t.both.rear_impulse[1]
                                    << ", free foot's velocity " << t.lifts.base_velocity_plus[1];
      }
      EXPECT_EQ(t.outcome == TwoFootOutcome::Invalid, !held && !free);
      if (t.outcome == TwoFootOutcome::BothDown) {
        ++both;
        // Both feet at rest after it.
        EXPECT_LT((m.jacobian(Point::SwingFoot, theta) * t.both.dtheta_plus).norm(), 1e-12);
      } else if (t.outcome == TwoFootOutcome::StanceLifts) {
        ++lifts;
        EXPECT_LT(t.both.rear_impulse[1], 0.0);
        // The landing foot at rest, the old stance foot moving up.
        EXPECT_LT((m.jacobian(Point::SwingFoot, theta) * t.lifts.dtheta_plus + t.lifts.base_velocity_plus).norm(),
                  1e-12);
      }
    }
    std::printf("%s: %d landings (%d within 78.75 deg of vertical): %d keep the stance foot down, %d lift it\n",
                behind ? "behind" : "in front", tested, steep, both, lifts);
    EXPECT_GT(steep, 300);
    if (!behind) EXPECT_GE(both + lifts, steep);
    EXPECT_GT(both + lifts, 0);
  }
}

// Friction: a case whose impulse leaves the cone is not consistent, and the reason names both cases.
TEST(TwoFootTouchdown, ACaseOutsideTheConeIsNotConsistent) {
  const Model m(ModelParams::paper());
  PhaseGaitParams g;
  g.double_support_fraction = 0.15;
  const PhaseGait gait(g, m.params());
  const Vec5 theta = gait.at(1.0 - 0.5 * g.double_support_fraction).theta;
  Vec5 dth = Vec5::Zero();
  dth[4] = -1.0;  // the swing shank swept: the foot lands at an angle
  const TwoFootTouchdown loose = two_foot_touchdown(m, theta, dth, 1e9),
                         tight = two_foot_touchdown(m, theta, dth, 1e-3);
  ASSERT_NE(loose.outcome, TwoFootOutcome::Invalid);
  EXPECT_EQ(tight.outcome, TwoFootOutcome::Invalid);
  EXPECT_NE(tight.problem().find("with the stance foot held: "), std::string::npos) << tight.problem();
  EXPECT_NE(tight.problem().find("; with it free: "), std::string::npos) << tight.problem();
}

}  // namespace
}  // namespace biped
