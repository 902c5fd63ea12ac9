// The metrics stream: simulate() feeds a MetricsAccumulator at every
// integration step, so what is recorded (record_every, record = false) changes
// the trajectory and nothing else; with every step recorded the metrics are
// those of the recorded rows (compute_metrics, the same summation order).
// Walking's per-step statistics stream the same way.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "biped/sim/closed_loop.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped {
namespace {

// Every number of the metrics, in a fixed order (contact_valid as 0/1).
std::vector<double> values_of(const RunMetrics& m) {
  std::vector<double> v;
  for (const Vec4* x : {&m.max_abs_error, &m.rms_error, &m.final_abs_error, &m.max_abs_torque, &m.chattering,
                        &m.observer_correlation, &m.observer_explained, &m.max_abs_upsilon, &m.time_saturated})
    v.insert(v.end(), x->data(), x->data() + 4);
  for (double d :
       {m.ankle_drift, m.final_ankle_drift, m.min_normal_force, m.max_friction_ratio, m.time_normal_violated,
        m.time_friction_violated, m.first_contact_violation_t, m.min_swing_foot_height, m.contact_valid ? 1.0 : 0.0})
    v.push_back(d);
  return v;
}

// Bit for bit (a NaN equals the same NaN), naming the first value that differs.
void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b, const std::string& label) {
  ASSERT_EQ(a.size(), b.size()) << label;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i]))
        << label << ": value " << i << " is " << a[i] << " vs " << b[i];
}

RunResult run(const Scenario& sc, const Controller& c, const SimOptions& opt) {
  const Model nominal(sc.model);
  const TruePlant plant(sc.model, sc.uncertainty);
  const ClockGait gait(sc.gait, sc.model);
  return simulate({&nominal, &plant, &gait, &c}, initial_state_on_reference(gait), opt);
}

// The paper's experiment in both modes, and with a torque limit that
// saturates (time_saturated) and a friction limit the run violates (time_*_violated).
std::vector<std::pair<std::string, Scenario>> single_support_cases() {
  std::vector<std::pair<std::string, Scenario>> out;
  Scenario sc = Scenario::paper();
  out.emplace_back("continuous", sc);
  sc.sim.mode = SimMode::Sampled;
  sc.sim.substeps = 2;
  out.emplace_back("sampled/2", sc);
  sc = Scenario::paper();
  sc.sim.torque_limit.setConstant(40.0);
  sc.sim.contact.mu = 0.2;
  out.emplace_back("continuous, saturated, mu 0.2", sc);
  return out;
}

TEST(EngineMetrics, RecordEveryAndRecordingNothingLeaveTheMetricsBitForBit) {
  bool saturated = false, violated = false;
  for (const auto& [name, sc] : single_support_cases()) {
    for (const ControllerSpec& spec : sc.controllers) {
      const std::string label = name + " " + spec.name;
      const auto c = spec.build();
      SimOptions every = sc.sim;
      every.record_every = 1;
      const RunResult r1 = run(sc, *c, every);
      SimOptions sparse = every;
      sparse.record_every = 50;
      const RunResult r50 = run(sc, *c, sparse);
      SimOptions none = every;
      none.record = false;
      const RunResult r0 = run(sc, *c, none);

      // The recording really differs ...
      ASSERT_GT(r1.trajectory.samples.size(), 40 * r50.trajectory.samples.size()) << label;
      EXPECT_TRUE(r0.trajectory.samples.empty()) << label;
      EXPECT_EQ(r1.status, r50.status) << label;
      EXPECT_EQ(r1.status, r0.status) << label;
      EXPECT_EQ(r1.end_time_s, r0.end_time_s) << label;
      // ... the metrics do not, and with every step recorded they are the rows' own.
      expect_same_bits(values_of(r50.metrics), values_of(r1.metrics), label + " record_every 50");
      expect_same_bits(values_of(r0.metrics), values_of(r1.metrics), label + " record = false");
      expect_same_bits(values_of(compute_metrics(r1.trajectory, sc.sim.contact)), values_of(r1.metrics),
                       label + " compute_metrics of every row");
      saturated |= r1.metrics.time_saturated.maxCoeff() > 0.0;
      violated |= r1.metrics.time_friction_violated > 0.0;
    }
  }
  // The time-weighted metrics were exercised, not only zero.
  EXPECT_TRUE(saturated);
  EXPECT_TRUE(violated);
}

// A contact violation that ends the run: the metrics stop at the same sample whatever is recorded.
TEST(EngineMetrics, StoppingOnAContactViolationGivesTheSameMetricsWhateverIsRecorded) {
  Scenario sc = Scenario::paper();
  sc.sim.contact.mu = 0.2;
  sc.sim.stop_on_contact_violation = true;
  const auto c = sc.controllers.back().build();
  SimOptions every = sc.sim, none = sc.sim;
  none.record = false;
  const RunResult r1 = run(sc, *c, every), r0 = run(sc, *c, none);
  ASSERT_EQ(r1.status, RunStatus::ContactLost) << r1.reason;
  EXPECT_EQ(r0.status, RunStatus::ContactLost);
  EXPECT_EQ(r0.reason, r1.reason);
  expect_same_bits(values_of(r0.metrics), values_of(r1.metrics), "stop on contact");
  expect_same_bits(values_of(compute_metrics(r1.trajectory, sc.sim.contact)), values_of(r1.metrics),
                   "stop on contact, compute_metrics of every row");
}

// Every number of a step's statistics.
std::vector<double> values_of(const StepStats& s) {
  std::vector<double> v{double(s.index),
                        s.t_start_s,
                        s.duration_s,
                        s.length_m,
                        s.speed_mps,
                        s.impulse[0],
                        s.impulse[1],
                        s.ke_before_J,
                        s.ke_after_J,
                        double(s.impact_valid),
                        s.max_abs_y,
                        s.max_abs_y_late,
                        s.min_foot_before_mid_m,
                        double(s.scuffed),
                        s.min_normal_force_N,
                        s.max_normal_force_N,
                        s.max_friction_ratio,
                        s.time_normal_violated_s,
                        s.time_friction_violated_s,
                        double(s.contact_valid),
                        double(s.first_violation.step),
                        s.first_violation.t_s,
                        s.first_violation.tau,
                        s.first_violation.value,
                        s.x_stance_world_m,
                        s.momentum_error};
  v.insert(v.end(), s.q_plus.data(), s.q_plus.data() + 5);
  v.insert(v.end(), s.dq_plus.data(), s.dq_plus.data() + 5);
  return v;
}

std::vector<double> summary_of(const WalkResult& r) {
  std::vector<double> v{double(r.status), r.end_time_s, double(r.scuff_count), r.distance_m(), r.mean_speed_mps()};
  for (const StepStats& s : r.steps) {
    const auto sv = values_of(s);
    v.insert(v.end(), sv.begin(), sv.end());
  }
  if (r.unfinished) {
    const auto sv = values_of(*r.unfinished);
    v.insert(v.end(), sv.begin(), sv.end());
  }
  v.insert(v.end(), r.q_final.data(), r.q_final.data() + 5);
  v.insert(v.end(), r.dq_final.data(), r.dq_final.data() + 5);
  return v;
}

// A walk's summary (every per-step statistic, the contact verdict, the end)
// streams too: record_every 1, 50 and no recording give the same numbers.
TEST(EngineMetrics, WalkSummaryDoesNotDependOnWhatIsRecorded) {
  for (const char* file : {"/scenarios/walk.yaml", "/scenarios/walk_uncertain.yaml"}) {
    WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + file);
    sc.walk.max_steps = 6;
    std::vector<WalkResult> results;
    for (const int every : {1, 50, 0}) {
      WalkScenario s = sc;
      s.walk.record = every > 0;
      s.walk.record_every = every > 0 ? every : 1;
      results.push_back(run_walk(s).result);
    }
    const WalkResult& r1 = results[0];
    ASSERT_FALSE(r1.steps.empty()) << file << ": " << r1.reason;
    ASSERT_GT(r1.rows.size(), 40 * results[1].rows.size()) << file;
    EXPECT_TRUE(results[2].rows.empty()) << file;
    for (std::size_t k = 1; k < results.size(); ++k) {
      const std::string label = std::string(file) + (k == 1 ? " record_every 50" : " record = false");
      EXPECT_EQ(results[k].reason, r1.reason) << label;
      expect_same_bits(summary_of(results[k]), summary_of(r1), label);
      const WalkContact a = results[k].contact(), b = r1.contact();
      EXPECT_EQ(a.steps_with_violation, b.steps_with_violation) << label;
      expect_same_bits({a.min_normal_force_N, a.max_normal_force_N, a.max_friction_ratio, a.time_normal_violated_s,
                        a.time_friction_violated_s},
                       {b.min_normal_force_N, b.max_normal_force_N, b.max_friction_ratio, b.time_normal_violated_s,
                        b.time_friction_violated_s},
                       label + " contact");
    }
  }
}

}  // namespace
}  // namespace biped

// ISE, ITAE and the actuators' work on a trajectory whose integrals are known:
// 11 samples 0.1 s apart, each weighted by its interval (the last by the one
// before it), e1 = 0.1 rad, u1 = 2 N m, dq1 = 3 rad/s, the other joints at rest.
TEST(EngineMetrics, IntegralCriteriaOnAKnownTrajectory) {
  using namespace biped;
  MetricsAccumulator acc;
  for (int k = 0; k <= 10; ++k) {
    Sample s;
    s.t = 0.1 * k;
    s.q.setZero();
    s.dq.setZero();
    s.qd.setZero();
    s.dqd.setZero();
    s.tau_q.setZero();
    s.s.setZero();
    s.upsilon_hat.setZero();
    s.upsilon.setZero();
    s.e_hat.setZero();
    s.grf = Vec2(0.0, 100.0);
    s.hip.setZero();
    s.swing_foot.setZero();
    s.q[1] = 0.1;
    s.tau_q[1] = 2.0;
    s.dq[1] = 3.0;
    acc.add(s);
  }
  const RunMetrics m = acc.result();
  EXPECT_NEAR(m.ise, 11 * 0.01 * 0.1, 1e-15);        // sum e^2 dt
  EXPECT_NEAR(m.itae, 0.1 * 0.1 * 0.1 * 55, 1e-15);  // sum t |e| dt, t = 0.1 k
  EXPECT_NEAR(m.energy_J, 11 * 6.0 * 0.1, 1e-13);    // sum |u dq| dt
}
