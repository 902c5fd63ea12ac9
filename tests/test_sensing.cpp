// Sensors and actuators (sim/sensing.hpp) against hand computations: a
// quantisation of 2^12 counts per revolution, a delay of one step, the
// differenced velocity and its low-pass, the rate limit, the motor lag, the
// friction law; the noise a function of the seed alone; the defaults the exact
// loop, bit for bit; the controller sees the measured state, the truth is integrated.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "biped/scenario/scenario_yaml.hpp"
#include "biped/sim/batch.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/sim/sensing.hpp"

namespace biped {
namespace {

constexpr double kH = 1e-3;

Vec5 v5(double a, double b, double c, double d, double e) {
  Vec5 v;
  v << a, b, c, d, e;
  return v;
}

TEST(Sensing, QuantisationOf4096CountsIsRoundingToTheNearestCount) {
  SensingOptions o;
  o.counts_per_rev = Vec5::Constant(4096);
  Sensors s(o, kH, 1);
  s.reset(Vec5::Zero(), Vec5::Zero());
  Vec5 q_m, dq_m;
  const Vec5 q = v5(0.1, -0.25, 1.0, 0.0, 0.0007);
  const Vec5 dq = v5(1, 2, 3, 4, 5);
  s.measure(q, dq, q_m, dq_m);
  // delta = 2 pi / 4096 = 1.5339807878856412e-3 rad; 0.1 / delta = 65.19 -> 65 counts,
  // -0.25 / delta = -162.97 -> -163, 1.0 / delta = 651.90 -> 652, 0.0007 / delta = 0.456 -> 0.
  EXPECT_DOUBLE_EQ(q_m[0], 0.09970875121256667);
  EXPECT_DOUBLE_EQ(q_m[1], -0.2500388684253595);
  EXPECT_DOUBLE_EQ(q_m[2], 1.000155473701438);
  EXPECT_EQ(q_m[3], 0.0);
  EXPECT_EQ(q_m[4], 0.0);
  EXPECT_EQ(dq_m, dq);  // a measured velocity is not quantised
}

TEST(Sensing, ADelayOfOneStepReportsThePreviousSample) {
  SensingOptions o;
  o.delay_s = kH;
  Sensors s(o, kH, 1);
  const Vec5 q0 = Vec5::Constant(0.5), dq0 = Vec5::Constant(-1.0);
  s.reset(q0, dq0);
  Vec5 q_m, dq_m;
  s.measure(q0, dq0, q_m, dq_m);  // sample 0: before t = d the sensors report the initial state
  EXPECT_EQ(q_m, q0);
  EXPECT_EQ(dq_m, dq0);
  const Vec5 q1 = Vec5::Constant(0.6), dq1 = Vec5::Constant(2.0);
  s.measure(q1, dq1, q_m, dq_m);  // sample 1: sample 0's truth
  EXPECT_EQ(q_m, q0);
  EXPECT_EQ(dq_m, dq0);
  const Vec5 q2 = Vec5::Constant(0.7);
  s.measure(q2, Vec5::Zero(), q_m, dq_m);  // sample 2: sample 1's
  EXPECT_EQ(q_m, q1);
  EXPECT_EQ(dq_m, dq1);
}

TEST(Sensing, ThreeStepDelayAndQuantisationCompose) {
  SensingOptions o;
  o.delay_s = 3 * kH;
  o.counts_per_rev = Vec5::Constant(4096);
  Sensors s(o, kH, 1);
  s.reset(Vec5::Zero(), Vec5::Zero());
  Vec5 q_m, dq_m;
  for (int k = 0; k < 6; ++k) {
    s.measure(Vec5::Constant(0.1 * k), Vec5::Zero(), q_m, dq_m);
    const double truth = k >= 3 ? 0.1 * (k - 3) : 0.0;
    const double delta = 2 * std::numbers::pi / 4096;
    EXPECT_EQ(q_m[2], delta * std::round(truth / delta)) << "sample " << k;
  }
}

TEST(Sensing, DifferencedVelocityIsTheBackwardDifferenceThroughTheLowPass) {
  SensingOptions o;
  o.dq_source = VelocitySource::Difference;
  Sensors raw(o, kH, 1);
  o.dq_cutoff_hz = 50;
  Sensors filtered(o, kH, 1);
  const Vec5 dq0 = Vec5::Constant(0.25);
  raw.reset(Vec5::Zero(), dq0);
  filtered.reset(Vec5::Zero(), dq0);
  const double qs[] = {0.0, 0.001, 0.003};
  // a = 1 - exp(-2 pi 50 Hz 1 ms) = 0.26959730895135436
  const double a = 0.26959730895135436;
  const double y1 = 0.25 + a * (1.0 - 0.25), y2 = y1 + a * (2.0 - y1);
  const double want_raw[] = {0.25, 1.0, 2.0}, want_filtered[] = {0.25, y1, y2};
  for (int k = 0; k < 3; ++k) {
    Vec5 q_m, dq_m;
    raw.measure(Vec5::Constant(qs[k]), Vec5::Constant(99.0), q_m, dq_m);
    EXPECT_NEAR(dq_m[1], want_raw[k], 1e-12) << "sample " << k;
    filtered.measure(Vec5::Constant(qs[k]), Vec5::Constant(99.0), q_m, dq_m);
    EXPECT_NEAR(dq_m[1], want_filtered[k], 1e-12) << "sample " << k;
  }
}

// With a delay of D samples the differenced velocity reports dq(0) until two of
// the robot's own samples have arrived (k = D + 1), not the zero rate of the
// initial state held in the delay line.
TEST(Sensing, ADelayedDifferencedVelocityStartsAtTheInitialRate) {
  SensingOptions o;
  o.dq_source = VelocitySource::Difference;
  o.delay_s = 2 * kH;
  Sensors s(o, kH, 1);
  const Vec5 dq0 = Vec5::Constant(0.5);
  s.reset(Vec5::Zero(), dq0);
  const double qs[] = {0.0, 0.001, 0.0015, 0.003};
  // Samples 0, 1, 2 report q(0) (the fill, then sample 0): dq(0); sample 3 differences q(1) - q(0).
  const double want[] = {0.5, 0.5, 0.5, 1.0};
  for (int k = 0; k < 4; ++k) {
    Vec5 q_m, dq_m;
    s.measure(Vec5::Constant(qs[k]), Vec5::Constant(99.0), q_m, dq_m);
    EXPECT_NEAR(dq_m[2], want[k], 1e-12) << "sample " << k;
  }
}

TEST(Sensing, NoiseIsAFunctionOfTheSeedAloneOneStreamPerSignal) {
  SensingOptions o;
  o.q_noise_std_rad = Vec5::Constant(1e-3);
  o.dq_noise_std_radps = Vec5::Constant(1e-2);
  Sensors a(o, kH, 42), b(o, kH, 42), c(o, kH, 43);
  SensingOptions only_q = o;
  only_q.dq_noise_std_radps.setZero();
  Sensors d(only_q, kH, 42);  // the q stream does not depend on whether dq is noisy
  for (Sensors* s : {&a, &b, &c, &d}) s->reset(Vec5::Zero(), Vec5::Zero());
  Vec5 qa, dqa, qb, dqb, qc, dqc, qd, dqd;
  for (int k = 0; k < 10; ++k) {
    a.measure(Vec5::Zero(), Vec5::Zero(), qa, dqa);
    b.measure(Vec5::Zero(), Vec5::Zero(), qb, dqb);
    c.measure(Vec5::Zero(), Vec5::Zero(), qc, dqc);
    d.measure(Vec5::Zero(), Vec5::Zero(), qd, dqd);
    EXPECT_EQ(qa, qb);
    EXPECT_EQ(dqa, dqb);
    EXPECT_NE(qa, qc);
    EXPECT_EQ(qa, qd);
    EXPECT_LT(qa.cwiseAbs().maxCoeff(), 6e-3);  // 6 sigma
  }
  a.reset(Vec5::Zero(), Vec5::Zero());  // a reset restarts the streams
  Vec5 q0, dq0;
  a.measure(Vec5::Zero(), Vec5::Zero(), q0, dq0);
  b.reset(Vec5::Zero(), Vec5::Zero());
  b.measure(Vec5::Zero(), Vec5::Zero(), qb, dqb);
  EXPECT_EQ(q0, qb);
}

TEST(Actuation, RateLimitThenFirstOrderMotorSolvedExactly) {
  ActuationOptions o;
  o.rate_limit_Nmps = Vec4::Constant(1000.0);  // 1 N m per 1 ms sample
  o.time_constant_s = Vec4::Constant(0.002);
  Actuators m(o, kH, 1);
  m.reset();
  m.command(Vec5::Constant(10.0));  // the first command passes; the motor starts there
  EXPECT_EQ(m.torque_at(0.0)[1], 10.0);
  EXPECT_EQ(m.torque_at(0.0)[0], 0.0);  // the ankle has no motor
  m.command(Vec5::Constant(100.0));     // rate-limited to 11
  const double at_half = 11.0 + (10.0 - 11.0) * std::exp(-0.0005 / 0.002);
  EXPECT_DOUBLE_EQ(m.torque_at(0.0005)[2], at_half);
  EXPECT_DOUBLE_EQ(m.torque_at(0.0)[2], 10.0);
  m.command(Vec5::Constant(-100.0));  // from 11 down by 1: 10; the motor starts at its value at 1 ms
  const double start = 11.0 - std::exp(-0.5);
  EXPECT_DOUBLE_EQ(m.torque_at(0.0)[3], start);
  EXPECT_DOUBLE_EQ(m.torque_at(kH)[3], 10.0 + (start - 10.0) * std::exp(-0.5));
}

TEST(Actuation, FrictionIsCoulombPlusViscousOnTheActuatedJoints) {
  ActuationOptions o;
  o.coulomb_Nm << 1, 2, 3, 4;
  o.viscous_Nms = Vec4::Constant(0.5);
  const Vec5 f = friction_torque(o, v5(7, 2.0, -1.0, 0.0, 4.0));
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], -(1.0 + 0.5 * 2.0));
  EXPECT_EQ(f[2], -(-2.0 - 0.5));
  EXPECT_EQ(f[3], 0.0);  // sign(0) = 0
  EXPECT_EQ(f[4], -(4.0 + 2.0));
}

Scenario short_sampled() {
  Scenario sc = io::scenario_from_yaml(YAML::Load("{sim: {mode: sampled, duration_s: 0.1}}"), "<test>");
  return sc;
}

TEST(SensingRun, ExplicitDefaultsAreTheExactLoopBitForBit) {
  const Scenario a = short_sampled();
  const Scenario b = io::scenario_from_yaml(
      YAML::Load(
          "{sim: {mode: sampled, duration_s: 0.1}, sensing: {counts_per_rev: 0, delay_s: 0, dq_source: measured},"
          " actuation: {rate_limit_Nmps: .inf, time_constant_s: 0, coulomb_Nm: 0}}"),
      "<test>");
  const auto ra = run_scenario(a), rb = run_scenario(b);
  ASSERT_EQ(ra.runs.size(), rb.runs.size());
  for (std::size_t k = 0; k < ra.runs.size(); ++k) {
    const auto& sa = ra.runs[k].result.trajectory.samples;
    const auto& sb = rb.runs[k].result.trajectory.samples;
    ASSERT_EQ(sa.size(), sb.size());
    for (std::size_t i = 0; i < sa.size(); ++i) {
      ASSERT_EQ(sa[i].q, sb[i].q) << i;
      ASSERT_EQ(sa[i].tau_q, sb[i].tau_q) << i;
    }
  }
  // The resolved dump of a default scenario has no sensing or actuation section.
  const std::string dump = io::scenario_to_yaml_text(a);
  EXPECT_EQ(dump.find("sensing"), std::string::npos);
  EXPECT_EQ(dump.find("actuation"), std::string::npos);
}

TEST(SensingRun, TheControllerSeesTheDelayedStateTheTruthIsIntegrated) {
  Scenario exact = short_sampled();
  Scenario delayed = exact;
  delayed.sim.sensing.delay_s = 2e-3;
  const auto re = run_scenario(exact), rd = run_scenario(delayed);
  const auto& se = re.runs[0].result.trajectory.samples;  // CTC
  const auto& sd = rd.runs[0].result.trajectory.samples;
  // The first torque is the same (both see the initial state), the states at t = 1 ms too; then they part.
  EXPECT_EQ(se[0].tau_q, sd[0].tau_q);
  EXPECT_EQ(se[1].q, sd[1].q);
  EXPECT_NE(se[3].q, sd[3].q);
  // The resolved dump carries the key and reads back to the same scenario.
  const std::string dump = io::scenario_to_yaml_text(delayed);
  EXPECT_NE(dump.find("delay_s: 0.002"), std::string::npos) << dump;
  const Scenario back = io::scenario_from_yaml(YAML::Load(dump), "<dump>");
  EXPECT_EQ(back.sim.sensing, delayed.sim.sensing);
}

TEST(SensingRun, TorqueNoiseIsTheSameForEveryRunOfOneSeed) {
  Scenario sc = short_sampled();
  sc.sim.actuation.torque_noise_std_Nm = Vec4::Constant(1.0);
  sc.sim.noise_seed = 7;
  const auto a = run_scenario(sc), b = run_scenario(sc);
  EXPECT_EQ(a.runs[1].result.trajectory.samples.back().q, b.runs[1].result.trajectory.samples.back().q);
  sc.sim.noise_seed = 8;
  const auto c = run_scenario(sc);
  EXPECT_NE(a.runs[1].result.trajectory.samples.back().q, c.runs[1].result.trajectory.samples.back().q);
}

TEST(SensingRun, SensingNeedsSampledModeFrictionDoesNot) {
  Scenario sc = Scenario::paper();
  sc.sim.sensing.delay_s = 1e-3;
  const auto pr = sc.problems();
  ASSERT_FALSE(pr.empty());
  EXPECT_NE(pr.front().find("sensing: needs sim.mode: sampled"), std::string::npos) << pr.front();
  sc.sim.sensing = {};
  sc.sim.actuation.viscous_Nms = Vec4::Constant(0.1);
  EXPECT_TRUE(sc.problems().empty());
  sc.sim.duration_s = 0.05;
  const auto r = run_scenario(sc);  // continuous mode, friction in every RK4 stage
  EXPECT_TRUE(r.all_completed());
}

TEST(SensingRun, LanesDeclineSensorsMotorsAndFrictionTheAdaptiveIntegratorIsRefused) {
  const auto ctrl = Scenario::paper().controllers[1].build();  // the SMC: a lane law
  SimOptions opt;
  EXPECT_TRUE(batch_supports(*ctrl, opt));
  opt.actuation.viscous_Nms = Vec4::Constant(0.1);  // friction works in continuous mode, one robot at a time
  EXPECT_FALSE(batch_supports(*ctrl, opt));
  opt = SimOptions{};
  opt.mode = SimMode::Sampled;
  opt.integrator = Integrator::CvodeBdf;
  opt.actuation.time_constant_s = Vec4::Constant(1e-3);
  const auto pr = opt.problems();
  ASSERT_FALSE(pr.empty());
  EXPECT_NE(pr.back().find("actuation: needs sim.mode: sampled with sim.integrator: rk4"), std::string::npos)
      << pr.back();
}

}  // namespace
}  // namespace biped
