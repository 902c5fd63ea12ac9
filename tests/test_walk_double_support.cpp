// Double support in the walking cycle (walk/double_support.hpp, docs/WALKING.md,
// "Double support"): the torque distribution of the redundant chain, the phase's
// reference, the gait with a double-support fraction, and a walk through both
// transitions (two-foot touchdown, rear-foot lift-off) at every step.
#include <gtest/gtest.h>

#include <limits>

#include <random>
#include <yaml-cpp/yaml.h>

#include "biped/control/ctc.hpp"
#include "biped/model/double_support.hpp"
#include "biped/scenario/walk_output.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/walk/double_support.hpp"
#include "support.hpp"

namespace biped {
namespace {

using test_support::report;

// A closed-chain state of the nominal model near the touchdown of the phase gait.
struct ChainState {
  Vec5 q, dq;
};
ChainState chain_state(const Model& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  Vec5 th;
  th << 0.25 + u(rng), 0.15 + u(rng), -0.07 + u(rng), 0.35 + u(rng), 0.25 + u(rng);
  std::normal_distribution<double> n(0.0, 1.0);
  Vec5 dth;
  for (int i = 0; i < 5; ++i) dth[i] = n(rng);
  return {to_relative(th), to_relative(double_support_velocity(m, th, dth))};
}

// The torque realises the accelerations it reports on the nominal closed chain
// (model/double_support.hpp's KKT solve with it finds the same q_dd and front
// force), the ankle carries none, both feet have the same friction ratio, and
// q_dd is the nearest closed-chain acceleration to the command in joints 1..4.
TEST(DoubleSupportControl, TorqueRealisesTheNearestConstrainedAccelerationWithEqualFrictionRatios) {
  const Model m(ModelParams::paper());
  std::mt19937 rng(21);
  double worst = 0.0, worst_opt = 0.0, worst_ratio = 0.0;
  for (int k = 0; k < 40; ++k) {
    const auto [q, dq] = chain_state(m, rng);
    std::normal_distribution<double> n(0.0, 5.0);
    Vec5 U;
    for (int i = 0; i < 5; ++i) U[i] = n(rng);
    const RelativeDynamics dyn = relative_dynamics(m, q, dq);
    const DoubleSupportTorque t = double_support_torque(m, q, dq, dyn, U);
    EXPECT_EQ(t.tau_q[0], 0.0);
    const Vec5 th = to_absolute(q), dth = to_absolute(dq);
    const DoubleSupportDynamics d = double_support_dynamics(m, th, dth, torque_to_absolute(t.tau_q));
    worst = std::max({worst, (to_relative(d.ddtheta) - t.ddq).cwiseAbs().maxCoeff() / (1 + t.ddq.norm()),
                      (d.front_force - t.front_force).norm() / (1 + t.front_force.norm()),
                      (d.rear_force - t.rear_force).norm() / (1 + t.rear_force.norm())});
    // Optimality: the residual W (q_dd - U) is orthogonal to every closed-chain direction w.
    const Mat25 Jq = m.jacobian(Point::SwingFoot, th) * S_matrix();
    const Eigen::Matrix<double, 5, 3> N = Eigen::FullPivLU<Mat25>(Jq).kernel();
    Vec5 r = t.ddq - U;
    r[0] = 0.0;
    worst_opt = std::max(worst_opt, (N.transpose() * r).cwiseAbs().maxCoeff() / (1 + U.norm()));
    if (t.front_force[1] > 0.0 && t.rear_force[1] > 0.0)
      worst_ratio =
          std::max(worst_ratio, std::abs(t.front_force[0] / t.front_force[1] - t.rear_force[0] / t.rear_force[1]));
  }
  report("distribution_vs_kkt", worst);
  report("distribution_optimality", worst_opt);
  report("friction_ratio_difference", worst_ratio);
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_opt, 1e-10);
  EXPECT_LT(worst_ratio, 1e-10);
}

// The phase's reference starts at the post-touchdown state, keeps both feet where
// they are, ends with the hip at the next step's tau = f/2 at the planned speed, and
// its rates are the derivatives of its positions.
TEST(DoubleSupportControl, ReferenceStartsAtTheStateAndKeepsBothFeetDown) {
  const Model m(ModelParams::paper());
  PhaseGaitParams g;
  g.step_length_m = 0.30;
  g.hip_height_m = 0.58;
  g.double_support_fraction = 0.1;
  g.double_support_hip_speed_mps = 0.6;
  const PhaseGait gait(g, m.params());
  const PhaseSample s = gait.at(1.0 - 0.5 * g.double_support_fraction);  // the touchdown posture
  const Vec5 dq = double_support_velocity(m, s.theta, to_absolute(s.dq_dtau * 2.5));
  DoubleSupportReference ref;
  std::string why;
  ASSERT_TRUE(ref.start(m, g, s.q, to_relative(dq), why)) << why;
  ASSERT_GT(ref.duration_s(), 0.0);
  GaitSample r0, r;
  ref.at(0.0, r0);
  EXPECT_LT((r0.q - s.q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r0.dq - to_relative(dq)).cwiseAbs().maxCoeff(), 1e-9);
  const Vec2 front = m.position(Point::SwingFoot, s.theta);
  const double T = ref.duration_s(), h = 1e-6;
  double foot = 0.0, fd = 0.0;
  for (int k = 1; k < 20; ++k) {
    const double t = T * k / 20.0;
    GaitSample a, b;
    ref.at(t, r);
    ref.at(t - h, a);
    ref.at(t + h, b);
    foot = std::max(foot, (m.position(Point::SwingFoot, to_absolute(r.q)) - front).norm());
    fd = std::max({fd, ((b.q - a.q) / (2 * h) - r.dq).cwiseAbs().maxCoeff(),
                   ((b.dq - a.dq) / (2 * h) - r.ddq).cwiseAbs().maxCoeff() / 10.0});
  }
  ref.at(T, r);
  const Vec2 hip = m.position(Point::Hip, to_absolute(r.q));
  const Vec2 vhip = m.jacobian(Point::Hip, to_absolute(r.q)) * to_absolute(r.dq);
  report("reference_front_foot_drift_m", foot);
  report("reference_rates_vs_differences", fd);
  EXPECT_LT(foot, 1e-12);
  EXPECT_LT(fd, 1e-5);
  EXPECT_NEAR(hip[0], front[0] + (0.5 * g.double_support_fraction - 0.5) * g.step_length_m, 1e-12);
  EXPECT_NEAR(hip[1], g.hip_height_m, 1e-12);
  // The planned end speed: 0.6 m/s, or as near as an acceleration of 1 m/s^2 over the travel allows.
  const Vec2 p0 = m.position(Point::Hip, s.theta), v0 = m.jacobian(Point::Hip, s.theta) * dq;
  const double D = hip[0] - p0[0];
  const double v1 = std::sqrt(std::clamp(0.36, std::max(v0[0] * v0[0] - 2.0 * D, 0.01), v0[0] * v0[0] + 2.0 * D));
  EXPECT_NEAR(vhip[0], v1, 1e-9);
  EXPECT_NEAR(T, 2.0 * D / (v0[0] + v1), 1e-12);
  EXPECT_NEAR(vhip[1], 0.0, 1e-9);
}

// The gait with a double-support fraction: its single support starts at tau = f/2
// with the swing foot on the ground at -S at rest, and it lands at +S at tau = 1 - f/2
// at rest, the hip at -(1 - f) S/2 and (1 - f) S/2 (symmetric about the stance foot);
// f = 0 is the gait without it, bit for bit.
TEST(DoubleSupportControl, GaitWithAFractionLiftsAndLandsTheFootAtRest) {
  const ModelParams mp = ModelParams::paper();
  PhaseGaitParams g;
  g.hip_height_m = 0.58;
  g.clearance_m = 0.08;
  const PhaseGait plain(g, mp);
  PhaseGaitParams g0 = g;
  g0.double_support_fraction = 0.0;
  const PhaseGait zero(g0, mp);
  for (double tau : {-0.1, 0.0, 0.3, 0.77, 1.0, 1.1}) {
    EXPECT_EQ(plain.at(tau).q, zero.at(tau).q);
    EXPECT_EQ(plain.at(tau).ddq_dtau2, zero.at(tau).ddq_dtau2);
  }
  PhaseGaitParams gf = g;
  gf.double_support_fraction = 0.2;
  const PhaseGait ds(gf, mp);
  const Model m(mp);
  for (double tau : {0.1, 0.9}) {
    const PhaseSample s = ds.at(tau);
    const Vec2 foot = m.position(Point::SwingFoot, s.theta);
    const Vec2 vfoot = m.jacobian(Point::SwingFoot, s.theta) * to_absolute(s.dq_dtau);
    EXPECT_NEAR(ds.hip(tau)[0], (tau > 0.5 ? 0.4 : -0.4) * g.step_length_m, 1e-12) << tau;
    EXPECT_NEAR(foot[0], tau > 0.5 ? g.step_length_m : -g.step_length_m, 1e-12) << tau;
    EXPECT_NEAR(foot[1], 0.0, 1e-12) << tau;
    EXPECT_LT(vfoot.norm(), 1e-12) << tau;
  }
}

WalkScenario ds_walk(int steps) {
  WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk.yaml");
  sc.phase_gait.double_support_fraction = 0.15;
  sc.phase_gait.double_support_hip_speed_mps = 0.6;
  sc.walk.post_impact_blend_tau = 0.4;
  sc.walk.double_support_pull_tol_Ns = 0.001;  // nominal landings leave <= 6e-5 N s
  sc.walk.max_steps = steps;
  return sc;
}

// Every step of a nominal walk: the touchdown keeps the rear foot down (front
// impulse pushing inside the cone, the rear one within the tolerance), the angular
// momentum about the rear foot changes by the front impulse's moment, the front
// foot stays put through the phase, both feet push inside the friction cone, and
// the rear foot lifts without pulling and accelerates up.
TEST(DoubleSupportWalk, EveryStepPassesThroughDoubleSupportWithValidTransitions) {
  const WalkScenario sc = ds_walk(8);
  const WalkRun run = run_walk(sc);
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::Completed) << r.reason;
  ASSERT_EQ(r.steps.size(), 8u);
  double momentum = 0.0, drift = 0.0;
  for (const StepStats& s : r.steps) {
    EXPECT_TRUE(s.double_support) << s.index << ": " << s.touchdown_problem;
    EXPECT_TRUE(s.impact_valid) << s.index;
    EXPECT_GT(s.impulse[1], 0.0);
    EXPECT_LE(std::abs(s.impulse[0]), sc.walk.mu * s.impulse[1]);
    EXPECT_LE(s.rear_impulse.norm(), sc.walk.double_support_pull_tol_Ns);
    EXPECT_LE(s.ke_after_J, s.ke_before_J);
    momentum = std::max(momentum, s.momentum_error);
    EXPECT_GT(s.ds_duration_s, 0.0);
    EXPECT_GE(s.ds_rear.min_normal_force_N, 0.0) << s.index;
    EXPECT_GT(s.ds_front.min_normal_force_N, 0.0) << s.index;
    EXPECT_LE(s.ds_rear.max_friction_ratio, sc.walk.mu) << s.index;
    EXPECT_LE(s.ds_front.max_friction_ratio, sc.walk.mu) << s.index;
    EXPECT_TRUE(s.liftoff_valid) << s.index;
    EXPECT_GE(s.liftoff_rear_force_N, 0.0);
    EXPECT_GT(s.liftoff_foot_accel_mps2, 0.0);
    EXPECT_FALSE(s.liftoff_cause.empty());
  }
  // The front foot (world) does not move while both feet are down.
  const WalkRow* first = nullptr;
  for (const WalkRow& w : r.rows) {
    if (!w.double_support) {
      first = nullptr;
      continue;
    }
    if (!first) first = &w;
    drift = std::max(drift, (w.swing_foot - first->swing_foot).norm());
    EXPECT_GE(w.grf[1], 0.0);
    EXPECT_GT(w.front_grf[1], 0.0);
  }
  // The speed holds: no impact takes energy out, and the symmetric single support plus the
  // double support's braking to the target make every step after the first the same
  // (0.4016 m/s; with the single support over tau in [f, 1] the walk sped up every step).
  double spread = 0.0;
  for (std::size_t k = 2; k < r.steps.size(); ++k)
    spread = std::max(spread, std::abs(r.steps[k].speed_mps - r.steps[1].speed_mps));
  report("step_speed_spread_mps", spread);
  EXPECT_LT(spread, 1e-4);  // measured 7e-6
  report("touchdown_momentum_error", momentum);
  report("front_foot_drift_m", drift);
  EXPECT_LT(momentum, 1e-12);
  EXPECT_LT(drift, 1e-7);  // RK4 on the acceleration-level constraint, no stabilisation: ~3e-8 m per phase
  const WalkDoubleSupport d = r.double_support();
  EXPECT_EQ(d.steps, 8);
  EXPECT_EQ(d.swap_touchdowns, 0);
  EXPECT_TRUE(d.transitions_valid);
  double ds = 0.0, total = 0.0;
  for (const StepStats& s : r.steps) ds += s.ds_duration_s, total += s.duration_s;
  EXPECT_NEAR(d.time_fraction, ds / total, 1e-15);
  EXPECT_GT(d.time_fraction, 0.02);
  const auto j = walk_summary_json(sc, r);
  ASSERT_TRUE(j.contains("double_support"));
  EXPECT_DOUBLE_EQ(j["double_support"]["time_fraction"].get<double>(), d.time_fraction);
  EXPECT_DOUBLE_EQ(j["double_support"]["front_foot"]["min_normal_force_N"].get<double>(), d.front.min_normal_force_N);
  EXPECT_NE(walk_steps_csv(r, true).find("ds_rear_min_normal_force"), std::string::npos);
  EXPECT_NE(walk_rows_csv(r, true).find("front_grf_y"), std::string::npos);
}

// The done-when: the shipped double-support walk, under the paper's
// uncertainty, walks 50 steps through double support at every step with every
// transition valid and both feet's contact valid throughout (normal force >= 0 and
// inside the friction cone in single and double support), and the summary has the
// double-support time fraction and both feet's extremes.
TEST(DoubleSupportWalk, ShippedScenarioWalks50StepsWithBothFeetsContactValid) {
  const WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_double_support.yaml");
  ASSERT_GT(sc.phase_gait.double_support_fraction, 0.0);
  const WalkRun run = run_walk(sc);
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::Completed) << r.reason;
  ASSERT_EQ(r.steps.size(), 50u);
  const auto j = walk_summary_json(sc, r);
  EXPECT_TRUE(j["contact"]["contact_valid"].get<bool>()) << j["contact"].dump();
  EXPECT_EQ(j["contact"]["steps_with_violation_count"].get<int>(), 0);
  EXPECT_GT(j["contact"]["min_normal_force_N"].get<double>(), 0.0);
  EXPECT_LE(j["contact"]["max_friction_ratio"].get<double>(), sc.walk.mu);
  const WalkDoubleSupport d = r.double_support();
  EXPECT_EQ(d.steps, 50);
  EXPECT_EQ(d.swap_touchdowns, 0);
  EXPECT_TRUE(d.transitions_valid);
  EXPECT_GT(d.rear.min_normal_force_N, 0.0);
  EXPECT_GT(d.front.min_normal_force_N, 0.0);
  EXPECT_LE(d.rear.max_friction_ratio, sc.walk.mu);
  EXPECT_LE(d.front.max_friction_ratio, sc.walk.mu);
  EXPECT_GT(d.time_fraction, 0.05);
  EXPECT_DOUBLE_EQ(j["double_support"]["time_fraction"].get<double>(), d.time_fraction);
  double rear_impulse = 0.0;
  for (const StepStats& s : r.steps) {
    EXPECT_TRUE(s.impact_valid) << s.index;
    EXPECT_TRUE(s.liftoff_valid) << s.index;
    EXPECT_TRUE(s.contact_valid) << s.index;
    rear_impulse = std::max(rear_impulse, s.rear_impulse.norm());
  }
  report("shipped_ds_rear_impulse_Ns", rear_impulse);
  report("shipped_ds_time_fraction", d.time_fraction);
  // Exact contact, no tolerance: every touchdown lifts the rear foot, the feet hop
  // and slide (nanometres) until both stick, and every impulse of each sequence is
  // the friction LCP's: each foot's total pushes inside the cone.
  EXPECT_EQ(sc.walk.double_support_pull_tol_Ns, 0.0);
  EXPECT_TRUE(d.impulses_push);
  EXPECT_GE(d.micro_flights, 50);
  EXPECT_GT(d.micro_slides, 0);
  EXPECT_LT(d.micro_flight_max_height_m, 1e-8);
  report("shipped_ds_micro_flights", d.micro_flights);
  report("shipped_ds_micro_slides", d.micro_slides);
  report("shipped_ds_micro_flight_max_height_m", d.micro_flight_max_height_m);
  report("shipped_ds_micro_slide_distance_m", d.micro_slide_dist_m);
  for (const StepStats& s : r.steps) {
    EXPECT_TRUE(s.impulses_push) << s.index;
    EXPECT_GE(s.micro_flights, 1) << s.index;
    EXPECT_LT(s.micro_slide_dist_m, 1e-6) << s.index;
    EXPECT_LT(s.micro_flight_s + s.micro_slide_s, 1e-3) << s.index;
  }
  // Both feet at every double-support sample (the recorded rows): pushing, inside the cone.
  for (const WalkRow& w : r.rows) {
    if (!w.double_support) continue;
    for (const Vec2& f : {w.grf, w.front_grf}) {
      EXPECT_GE(f[1], 0.0) << w.t;
      EXPECT_LE(std::abs(f[0]), sc.walk.mu * f[1]) << w.t;
    }
  }
}

// Exact contact (walk.double_support_pull_tol_Ns = 0), nominal: keeping the rear
// foot down at a touchdown needs it to pull, by a little, at every landing of this
// robot, so the friction LCP lifts it. It flies for a fraction of a microsecond
// under the double support's torques and re-lands; the sequence of micro-impacts
// ends with both feet stuck, and the walk goes on. Each step's sequence is reported
// (micro-flights, their time and height) and every impulse in it pushes inside the cone.
TEST(DoubleSupportWalk, ExactContactLiftsTheRearFootWhichReLands) {
  WalkScenario sc = ds_walk(3);
  sc.walk.double_support_pull_tol_Ns = 0.0;
  const WalkRun run = run_walk(sc);
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::Completed) << r.reason;
  ASSERT_EQ(r.steps.size(), 3u);
  for (const StepStats& s : r.steps) {
    EXPECT_TRUE(s.double_support);
    EXPECT_GE(s.micro_flights, 1) << s.index;
    EXPECT_TRUE(s.impulses_push) << s.index;
    EXPECT_GT(s.impulse[1], 0.0);
    EXPECT_GE(s.rear_impulse[1], 0.0) << "the lifted foot's re-landing pushes";
    EXPECT_GT(s.micro_flight_s, 0.0);
    EXPECT_LT(s.micro_flight_s, 1e-4);
    EXPECT_GE(s.micro_flight_max_height_m, 0.0);
    EXPECT_LT(s.micro_flight_max_height_m, 1e-9);
    EXPECT_TRUE(s.contact_valid) << s.index;
    EXPECT_TRUE(s.liftoff_valid) << s.index;
  }
  report("exact_contact_micro_flight_s", r.steps[0].micro_flight_s);
  report("exact_contact_micro_flight_max_height_m", r.steps[0].micro_flight_max_height_m);
  report("exact_contact_micro_flights", r.steps[0].micro_flights);
}

// The Zeno guard: under the paper's uncertainty every touchdown starts a sequence of
// 10-30 contact changes; allowed fewer, the walk ends at the first touchdown with
// status zeno and a reason naming the limit, the unfinished step reporting the
// sequence so far.
TEST(DoubleSupportWalk, TooManyContactChangesEndTheWalkAsZeno) {
  WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_double_support.yaml");
  sc.walk.max_steps = 2;
  sc.walk.max_contact_changes = 3;
  const WalkRun run = run_walk(sc);
  const WalkResult& r = run.result;
  ASSERT_EQ(r.status, WalkStatus::Zeno) << r.reason;
  EXPECT_NE(r.reason.find("more than 3 contact changes after the touchdown at t = "), std::string::npos) << r.reason;
  EXPECT_TRUE(r.steps.empty());
  ASSERT_TRUE(r.unfinished.has_value());
  EXPECT_GE(r.unfinished->micro_flights + r.unfinished->micro_slides, 1);
  sc.walk.max_contact_changes = 100;
  EXPECT_EQ(run_walk(sc).result.status, WalkStatus::Completed);
}

// A force pulse in double support (environment.pushes with a fraction): it acts on the
// free robot of the phase as in single support; a pulse of zero magnitude is the walk
// without it bit for bit, a real one changes the walk from its start on and not before.
// Impulses and the ground's shape stay single-support only, refused with their key.
TEST(DoubleSupportWalk, AForcePulseActsInDoubleSupport) {
  WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_double_support.yaml");
  sc.walk.max_steps = 3;
  sc.walk.record_every = 1;
  const WalkRun plain = run_walk(sc);
  ASSERT_EQ(plain.result.status, WalkStatus::Completed) << plain.result.reason;
  // Step 1's double support, from its touchdown: step 1 starts at step 0's lift-off.
  const StepStats& s1 = plain.result.steps[1];
  const double t_ds = s1.t_start_s + s1.duration_s - s1.ds_duration_s;
  Push p;
  p.magnitude_N = 0.0;
  p.angle_rad = 0.0;
  p.start_s = t_ds + 0.02;
  p.duration_s = 0.02;
  sc.walk.environment.pushes = {p};
  const WalkRun zero = run_walk(sc);
  ASSERT_EQ(zero.result.rows.size(), plain.result.rows.size());
  for (std::size_t i = 0; i < zero.result.rows.size(); ++i)
    ASSERT_EQ(zero.result.rows[i].q, plain.result.rows[i].q) << i;
  sc.walk.environment.pushes[0].magnitude_N = 150.0;
  const WalkRun pushed = run_walk(sc);
  // Whatever its end (this push makes the feet slip until no contact mode is
  // consistent: docs/WALKING.md, "Exact contact", limits), it ends with a status and
  // its reason, and it walked past the push's start.
  EXPECT_TRUE(pushed.result.status == WalkStatus::Completed || !pushed.result.reason.empty());
  ASSERT_FALSE(pushed.result.rows.empty());
  ASSERT_GT(pushed.result.rows.back().t, p.start_s);
  bool differs_after = false;
  for (std::size_t i = 0; i < pushed.result.rows.size() && i < plain.result.rows.size(); ++i) {
    const WalkRow &a = pushed.result.rows[i], &b = plain.result.rows[i];
    if (a.t <= p.start_s) {
      ASSERT_EQ(a.q, b.q) << "before the push, at t = " << a.t;
    } else {
      differs_after = differs_after || a.q != b.q;
    }
  }
  EXPECT_TRUE(differs_after || pushed.result.rows.size() != plain.result.rows.size());
  sc.walk.environment.pushes[0].impulse_Ns = 1.0;
  sc.walk.environment.pushes[0].magnitude_N = 0.0;
  try {
    check_walk_scenario(sc, "push.yaml");
    ADD_FAILURE() << "an impulse with double support was accepted";
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("environment.pushes[0].impulse_Ns"), std::string::npos) << e.what();
  }
}

// A hard push just before the touchdown (200 N for 0.05 s at phase 0.65 of step 3,
// the CTC): the phase's feet lift, land and slip until the walk ends with a status
// naming why. Its step bound once shrank to nanoseconds for a flight that turned
// long and the walk never returned; it must now end (any status but completed is
// physics; a hang or a crash is not).
TEST(DoubleSupportWalk, AHardPushNearTheTouchdownEndsWithAStatus) {
  WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_double_support.yaml");
  sc.uncertainty = UncertaintyLaw::none();
  sc.walk.max_steps = 10;
  sc.walk.max_time_s = 20;
  Push p;
  p.magnitude_N = 200.0;
  p.step = 3;
  p.phase = 0.6501088557899527;
  p.duration_s = 0.05;
  sc.walk.environment.pushes = {p};
  CtcParams gains;
  gains.kp.setConstant(1000.0);
  gains.kd.setConstant(500.0);
  sc.controllers = {ControllerSpec::make("ctc", "ctc", gains)};
  const WalkRun run = run_walk(sc);
  EXPECT_NE(run.result.status, WalkStatus::NonFinite) << run.result.reason;
  EXPECT_FALSE(run.result.reason.empty() && run.result.status != WalkStatus::Completed);
  report("hard_push_status", static_cast<double>(run.result.status));
}

// Without a fraction nothing changes: the walk and its tables are today's.
// walk.torque_limit saturates the applied torque in single and double support
// (every recorded row's u within its limit, in both phases), and the default
// (infinite) limits are the walk without them.
TEST(DoubleSupportWalk, TorqueLimitsHoldInBothPhases) {
  WalkScenario sc = ds_walk(3);
  sc.walk.record_every = 1;
  const WalkRun free = run_walk(sc);
  ASSERT_EQ(free.result.status, WalkStatus::Completed) << free.result.reason;
  Vec4 peak_ss = Vec4::Zero(), peak_ds = Vec4::Zero();
  for (const WalkRow& w : free.result.rows)
    for (int l = 0; l < 4; ++l)
      (w.double_support ? peak_ds : peak_ss)[l] = std::max((w.double_support ? peak_ds : peak_ss)[l], std::abs(w.u[l]));
  ASSERT_GT(peak_ds.maxCoeff(), 0.0);
  // A limit on the swing knee (q4) at 0.8 of its peak in both phases; the others
  // free (the walk still completes: on the stance joints or the swing hip such a
  // limit makes this robot fall or land sliding).
  Vec4 limit = Vec4::Constant(std::numeric_limits<double>::infinity());
  limit[3] = 0.8 * std::min(peak_ss[3], peak_ds[3]);
  WalkScenario lim = sc;
  lim.walk.sim.torque_limit = limit;
  const WalkRun limited = run_walk(lim);
  ASSERT_EQ(limited.result.status, WalkStatus::Completed) << limited.result.reason;
  int at_limit_ss = 0, at_limit_ds = 0;
  for (const WalkRow& w : limited.result.rows)
    for (int l = 0; l < 4; ++l) {
      EXPECT_LE(std::abs(w.u[l]), limit[l]) << "t = " << w.t << " joint " << l + 1;
      if (std::abs(w.u[l]) == limit[l]) ++(w.double_support ? at_limit_ds : at_limit_ss);
    }
  EXPECT_GT(at_limit_ss, 0);
  EXPECT_GT(at_limit_ds, 0);
  // Infinite limits: bit for bit the walk without the key.
  WalkScenario inf = sc;
  inf.walk.sim.torque_limit.setConstant(std::numeric_limits<double>::infinity());
  const WalkRun same = run_walk(inf);
  ASSERT_EQ(same.result.rows.size(), free.result.rows.size());
  for (std::size_t i = 0; i < free.result.rows.size(); ++i)
    ASSERT_EQ(same.result.rows[i].q, free.result.rows[i].q) << i;
}

TEST(DoubleSupportWalk, ZeroFractionIsTheWalkWithoutIt) {
  WalkScenario a = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk.yaml");
  a.walk.max_steps = 2;
  WalkScenario b = a;
  b.walk.double_support_pull_tol_Ns = 0.05;  // only read with a fraction
  const WalkRun ra = run_walk(a), rb = run_walk(b);
  EXPECT_EQ(walk_rows_csv(ra.result), walk_rows_csv(rb.result));
  EXPECT_EQ(walk_steps_csv(ra.result), walk_steps_csv(rb.result));
  EXPECT_FALSE(walk_summary_json(a, ra.result).contains("double_support"));
}

TEST(DoubleSupportWalk, LoaderChecksTheKeys) {
  auto load = [](const std::string& text) { return walk_scenario_from_yaml(YAML::Load(text), "t.yaml"); };
  EXPECT_NO_THROW(
      load("gait: {kind: phase, double_support_fraction: 0.1, double_support_hip_speed_mps: 0.6}\n"
           "walk: {double_support_pull_tol_Ns: 0.05}"));
  for (const char* bad :
       {"gait: {kind: phase, double_support_fraction: 0.5}", "gait: {kind: phase, double_support_fraction: -0.1}",
        "gait: {kind: phase, double_support_hip_speed_mps: -1}", "walk: {double_support_pull_tol_Ns: -1}"}) {
    try {
      load(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      const std::string key = std::string(bad).find("fraction") != std::string::npos ? "gait.double_support_fraction"
                              : std::string(bad).find("speed") != std::string::npos
                                  ? "gait.double_support_hip_speed_mps"
                                  : "walk.double_support_pull_tol_Ns";
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// A fraction so large that the swing foot starts out of the legs' reach: the
// message names the fraction, not the hip height and step length it used to
// blame; a gait unreachable without double support still names those two.
TEST(DoubleSupportGait, AnUnreachableFractionIsNamed) {
  PhaseGaitParams g;
  g.double_support_fraction = 0.45;
  try {
    PhaseGait gait(g, ModelParams::paper());
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(
        what.find("with gait.double_support_fraction = 0.45 (the gait is reachable without double support): lower "
                  "gait.double_support_fraction"),
        std::string::npos)
        << what;
    EXPECT_EQ(what.find("change gait.hip_height_m"), std::string::npos) << what;
  }
  g.hip_height_m = 0.9;
  try {
    PhaseGait gait(g, ModelParams::paper());
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("change gait.hip_height_m (= 0.9)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace biped
