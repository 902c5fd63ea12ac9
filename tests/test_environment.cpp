// The environment (sim/environment.hpp) against hand computations: a push's
// generalised force J^T F is the virtual work of F at the torso's COM (finite
// differences of the point's position); the pushed robot's acceleration is
// H^-1 J^T F more than the unpushed one's at the same state; a pulse changes the
// angular momentum about the stance foot by r_T x F duration (the joint torques
// are internal, the foot's force acts at the pivot); the ground reaction carries
// -F. Walking: the touchdown lies on the inclined line through the stance foot,
// or on a step's height past its edge; the terrain heights a function of (seed,
// foothold) alone; no environment (or a push after the run) is the same run bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <fstream>

#include "biped/model/impact.hpp"
#include "biped/numerics/random.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/batch.hpp"
#include "biped/sim/environment.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/sim/stepper.hpp"

namespace biped {
namespace {

Vec5 some_theta() {
  Vec5 th;
  th << 0.12, 0.35, -0.05, 0.21, -0.1;
  return th;
}

TEST(Environment, GeneralisedForceIsTheVirtualWorkAtTheTorsoCom) {
  const Model m(ModelParams::paper());
  const Vec5 th = some_theta();
  const Vec2 F(130.0, -45.0);
  const Vec5 gen = Model::jacobian_from(m.link_com_coefficients(2), Trig::of(th)).transpose() * F;
  for (int i = 0; i < 5; ++i) {  // dW / dtheta_i = F . dp / dtheta_i, by central differences
    const double e = 1e-6;
    Vec5 a = th, b = th;
    a[i] += e;
    b[i] -= e;
    const double dw = F.dot(m.link_com_position(2, a) - m.link_com_position(2, b)) / (2 * e);
    EXPECT_NEAR(gen[i], dw, 1e-6 * (1 + std::abs(dw))) << "theta " << i;
  }
}

// A stepper of the paper's robot (no uncertainty, no disturbance) with `pushes`, evaluated at its start.
struct PushedLoop {
  Scenario sc = [] {
    Scenario s = Scenario::paper();
    s.uncertainty = UncertaintyLaw::none();
    return s;
  }();
  Model nominal{sc.model};
  TruePlant plant{sc.model, sc.uncertainty};
  ClockGait gait{sc.gait, sc.model};
  std::unique_ptr<Controller> ctc = sc.controllers[0].build();
  std::optional<ClosedLoopStepper> st;
  explicit PushedLoop(const std::vector<Push>& pushes) {
    SimOptions o = sc.sim;
    o.pushes = pushes;
    st.emplace(ClosedLoopSetup{&nominal, &plant, &gait, ctc.get()}, o);
    std::string why;
    EXPECT_EQ(st->reset(initial_state_on_reference(gait), why), RunStatus::Completed) << why;
    st->evaluate();
  }
};

TEST(Environment, PushAddsHInverseJTransposeFToTheAcceleration) {
  Push p;
  p.magnitude_N = 150.0;
  p.angle_rad = 0.4;
  p.start_s = 0.0;
  p.duration_s = 0.01;
  PushedLoop with({p}), without({});
  const Vec5 q = with.st->q();
  ASSERT_EQ(q, without.st->q());
  const Model& m = with.plant.model_at_zero();
  const Vec5 th = to_absolute(q);
  const Vec2 F = p.force();
  EXPECT_EQ(with.st->push_force(), F);
  EXPECT_EQ(without.st->push_force(), Vec2::Zero());
  // Same state, same controller torque: the accelerations differ by the push's alone.
  const Vec5 dth = m.mass_matrix(th).ldlt().solve(m.link_com_jacobian(2, th).transpose() * F);
  const Vec5 want = to_relative(dth);
  const Vec5 got = with.st->evaluation().ddq - without.st->evaluation().ddq;
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(got[i], want[i], 1e-9 * (1 + want.cwiseAbs().maxCoeff())) << i;
  // Linear momentum: M (a_com + g) = F_ground + F, so the ground's share drops by F at the same a_com.
  const Vec2 a_com = m.jacobian(Point::Com, th) * to_absolute(with.st->evaluation().ddq) +
                     m.jacobian_dot_times_velocity(Point::Com, th, to_absolute(with.st->dq()));
  const Vec2 total = m.total_mass() * (a_com + Vec2(0.0, m.params().gravity_mps2));
  const Vec2 ground = with.st->ground_reaction();
  EXPECT_NEAR((total - ground - F).norm(), 0.0, 1e-9 * total.norm());
}

// The angular momentum about the stance foot (the pivot) of a run's recorded sample k.
double momentum_at(const Model& m, const RunResult& r, std::size_t k) {
  const Sample& s = r.trajectory.samples.at(k);
  return angular_momentum_about(m, to_absolute(s.q), to_absolute(s.dq), Vec2::Zero(), Vec2::Zero());
}

TEST(Environment, APulseChangesTheMomentumAboutTheFootByRCrossFDuration) {
  Scenario sc = Scenario::paper();
  sc.uncertainty = UncertaintyLaw::none();
  sc.sim.duration_s = 0.2;
  Push p;
  p.magnitude_N = 80.0;
  p.angle_rad = 0.0;
  p.start_s = 0.1;
  p.duration_s = 0.004;  // four steps on the grid
  const std::size_t k0 = 100, k1 = 104;
  for (std::size_t c = 0; c < sc.controllers.size(); ++c) {
    Scenario one = sc;
    one.controllers = {sc.controllers[c]};
    const ScenarioResult plain = run_scenario(one);
    one.sim.pushes = {p};
    const ScenarioResult pushed = run_scenario(one);
    const RunResult& a = plain.runs[0].result;
    const RunResult& b = pushed.runs[0].result;
    ASSERT_TRUE(a.ok() && b.ok()) << a.reason << b.reason;
    const Model m(sc.model);
    const double dL = (momentum_at(m, b, k1) - momentum_at(m, b, k0)) - (momentum_at(m, a, k1) - momentum_at(m, a, k0));
    // r_T x F over the pulse (F along +x: -y_T F_x, the torso's COM barely moves in 4 ms).
    const Sample& s0 = b.trajectory.samples[k0];
    const Vec2 r = m.link_com_position(2, to_absolute(s0.q));
    const double want = (r[0] * p.force()[1] - r[1] * p.force()[0]) * p.duration_s;
    EXPECT_NEAR(dL, want, 0.01 * std::abs(want)) << sc.controllers[c].name;
    EXPECT_EQ(a.trajectory.samples[k0].q, s0.q);  // identical up to the push
    EXPECT_NE(a.trajectory.samples[k1].dq, b.trajectory.samples[k1].dq);
  }
}

TEST(Environment, AnImpulseJumpsTheRatesByHInverseJTransposeP) {
  Scenario sc = Scenario::paper();
  sc.uncertainty = UncertaintyLaw::none();
  sc.sim.duration_s = 0.15;
  sc.controllers = {sc.controllers[2]};
  Push p;
  p.impulse_Ns = 4.0;
  p.angle_rad = 0.3;
  p.start_s = 0.1;
  const std::size_t k = 100;  // the sample at t = 0.1 s
  const RunResult a = run_scenario(sc).runs[0].result;
  sc.sim.pushes = {p};
  const RunResult b = run_scenario(sc).runs[0].result;
  ASSERT_TRUE(a.ok() && b.ok()) << a.reason << b.reason;
  EXPECT_EQ(a.trajectory.samples[k - 1].dq, b.trajectory.samples[k - 1].dq);
  const Sample& before = a.trajectory.samples[k];
  const Sample& after = b.trajectory.samples[k];
  ASSERT_EQ(before.q, after.q);
  const Model m(sc.model);
  const Vec5 th = to_absolute(before.q);
  const Vec5 want = to_relative(m.mass_matrix(th).ldlt().solve(m.link_com_jacobian(2, th).transpose() * p.impulse()));
  const Vec5 got = after.dq - before.dq;
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(got[i], want[i], 1e-10 * want.cwiseAbs().maxCoeff()) << i;
  // The angular momentum about the pivot jumps by r_T x P.
  const Vec2 r = m.link_com_position(2, th);
  const double dL = momentum_at(m, b, k) - momentum_at(m, a, k);
  EXPECT_NEAR(dL, r[0] * p.impulse()[1] - r[1] * p.impulse()[0], 1e-10);
  EXPECT_NE(a.trajectory.samples[k + 1].q, b.trajectory.samples[k + 1].q);
}

TEST(Environment, APushAfterTheRunIsTheUnpushedRunBitForBit) {
  Scenario sc = Scenario::paper();
  sc.sim.duration_s = 0.1;
  const ScenarioResult plain = run_scenario(sc);
  Push late;
  late.magnitude_N = 500.0;
  late.start_s = 0.2;
  sc.sim.pushes = {late};
  const ScenarioResult pushed = run_scenario(sc);
  ASSERT_EQ(plain.runs.size(), pushed.runs.size());
  for (std::size_t c = 0; c < plain.runs.size(); ++c) {
    const auto& a = plain.runs[c].result.trajectory.samples;
    const auto& b = pushed.runs[c].result.trajectory.samples;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].q, b[k].q) << k;
      ASSERT_EQ(a[k].dq, b[k].dq) << k;
      ASSERT_EQ(a[k].tau_q, b[k].tau_q) << k;
      ASSERT_EQ(a[k].grf, b[k].grf) << k;
    }
  }
}

TEST(Environment, PulsesActOnTheStepsTheirMidpointsCover) {
  Push p;
  p.magnitude_N = 10.0;
  p.angle_rad = std::numbers::pi / 2;
  p.start_s = 0.002;
  p.duration_s = 0.003;
  const PushSchedule s({p});
  const double h = 1e-3;
  EXPECT_EQ(s.force_over(0.001, h), Vec2::Zero());
  EXPECT_EQ(s.force_over(0.002, h), p.force());
  EXPECT_EQ(s.force_over(0.004, h), p.force());
  EXPECT_EQ(s.force_over(0.005, h), Vec2::Zero());
  EXPECT_NEAR(p.force()[1], 10.0, 1e-12);
}

TEST(Environment, TheLanesDeclinePushes) {
  const Scenario sc = Scenario::paper();
  const auto c = sc.controllers[1].build();
  SimOptions o = sc.sim;
  EXPECT_TRUE(batch_supports(*c, o));
  o.pushes = {Push{}};
  EXPECT_FALSE(batch_supports(*c, o));
}

TEST(Environment, GroundFrameAndTerrainHeights) {
  const double a = 0.1;
  const Vec2 n = to_ground_frame(a, Vec2(-std::sin(a), std::cos(a)));  // the slope's normal
  EXPECT_NEAR(n[0], 0.0, 1e-15);
  EXPECT_NEAR(n[1], 1.0, 1e-15);
  EnvironmentOptions e;
  e.terrain_height_std_m = 0.01;
  e.terrain_seed = 7;
  EXPECT_EQ(terrain_height(e, 0), 0.0);  // the first stance foot is on the ground
  const double r3 = terrain_height(e, 3);
  EXPECT_NE(r3, 0.0);
  EXPECT_EQ(terrain_height(e, 3), r3);  // a function of (seed, foothold) alone
  numerics::StreamRng rng(7, 3);
  EXPECT_EQ(r3, rng.normal(0.0, 0.01));
  e.terrain_seed = 8;
  EXPECT_NE(terrain_height(e, 3), r3);
  e.step_at_m = 0.5;
  e.step_height_m = 0.02;
  e.terrain_height_std_m = 0.0;
  EXPECT_EQ(ground_world_y(e, 1, 0.49), 0.0);
  EXPECT_EQ(ground_world_y(e, 1, 0.5), 0.02);
}

WalkScenario walk_file() {
  return load_walk_scenario(std::filesystem::path(BIPED_SOURCE_DIR) / "scenarios" / "walk.yaml");
}

// The touchdown rows (the last row of each step, the sample at the touchdown instant).
std::vector<WalkRow> touchdowns(const WalkResult& r) {
  std::vector<WalkRow> out;
  for (std::size_t i = 0; i + 1 < r.rows.size(); ++i)
    if (r.rows[i + 1].step != r.rows[i].step) out.push_back(r.rows[i]);
  return out;
}

TEST(Environment, OnASlopeTheFootLandsOnTheInclinedLineThroughTheStanceFoot) {
  for (const double slope : {0.04, -0.04}) {
    WalkScenario sc = walk_file();
    sc.walk.max_steps = 3;
    sc.walk.environment.slope_rad = slope;
    const WalkRun run = run_walk(sc);
    const std::vector<WalkRow> td = touchdowns(run.result);
    ASSERT_GE(td.size(), 2u) << run.result.reason;
    for (const WalkRow& r : td) {
      const Vec2 d = r.swing_foot - r.stance_foot;  // hand geometry: on the line y = x tan(alpha)
      EXPECT_NEAR(d[1], d[0] * std::tan(slope), 1e-9) << slope;
      EXPECT_GT(d[0], 0.1);
    }
    // The next step's stance foot is the landing point.
    const WalkRow& first = td[0];
    const auto next =
        std::find_if(run.result.rows.begin(), run.result.rows.end(), [](const WalkRow& r) { return r.step == 1; });
    ASSERT_NE(next, run.result.rows.end());
    EXPECT_NEAR((next->stance_foot - first.swing_foot).norm(), 0.0, 1e-9);
  }
}

TEST(Environment, AStepUpIsLandedOnAtItsHeightPastItsEdge) {
  WalkScenario sc = walk_file();
  sc.walk.max_steps = 4;
  sc.walk.environment.step_at_m = 0.4;  // between the first and the second landing (steps of ~0.3 m)
  sc.walk.environment.step_height_m = 0.01;
  const WalkRun run = run_walk(sc);
  const std::vector<WalkRow> td = touchdowns(run.result);
  ASSERT_GE(td.size(), 2u) << run.result.reason;
  EXPECT_LT(td[0].swing_foot[0], 0.4);
  EXPECT_NEAR(td[0].swing_foot[1], 0.0, 1e-9);
  EXPECT_GE(td[1].swing_foot[0], 0.4);
  EXPECT_NEAR(td[1].swing_foot[1], 0.01, 1e-9);
}

TEST(Environment, NoEnvironmentIsTodaysWalkBitForBit) {
  WalkScenario sc = walk_file();
  sc.walk.max_steps = 3;
  const WalkRun a = run_walk(sc);
  Push late;
  late.magnitude_N = 100.0;
  late.step = 50;  // never reached
  sc.walk.environment.pushes = {late};
  const WalkRun b = run_walk(sc);
  ASSERT_EQ(a.result.rows.size(), b.result.rows.size());
  for (std::size_t k = 0; k < a.result.rows.size(); ++k) {
    ASSERT_EQ(a.result.rows[k].q, b.result.rows[k].q) << k;
    ASSERT_EQ(a.result.rows[k].grf, b.result.rows[k].grf) << k;
  }
  // A push in step 1 changes the walk from there on.
  Push push;
  push.magnitude_N = 60.0;
  push.step = 1;
  push.phase = 0.5;
  push.duration_s = 0.05;
  sc.walk.environment.pushes = {push};
  const WalkRun c = run_walk(sc);
  ASSERT_GE(c.result.steps.size(), 1u);
  EXPECT_EQ(a.result.steps[0].length_m, c.result.steps[0].length_m);
  ASSERT_GE(a.result.steps.size(), 2u);
  ASSERT_GE(c.result.steps.size(), 2u) << c.result.reason;
  EXPECT_NE(a.result.steps[1].length_m, c.result.steps[1].length_m);
}

}  // namespace
}  // namespace biped
