// The reference table (sim/reference_table.hpp) and its reuse between runs
// (ReferenceCache): what a run reads from the table is exactly what evaluating
// the gait at that time gives, runs with a shared, an own or a cached table are
// bit-identical, and the cache rebuilds exactly when the gait, the nominal
// model, the step, the duration or the mode change.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/sim/reference_table.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/sim/stepper.hpp"

namespace biped {
namespace {

void expect_same(const GaitSample& a, const GaitSample& b) {
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.dq, b.dq);
  EXPECT_EQ(a.ddq, b.ddq);
  EXPECT_EQ(a.phase, b.phase);
}

TEST(ReferenceTable, HoldsTheGaitAtTheStepperTimes) {
  const Scenario sc = Scenario::paper();
  const ClockGait gait(sc.gait, sc.model);
  const double h = sc.sim.dt_s;
  const ReferenceTable with_mid(gait, h, 600, true), starts_only(gait, h, 600, false);
  for (std::size_t n = 0; n <= 600; ++n) {
    expect_same(with_mid.start(n), gait.at(static_cast<double>(n) * h));
    expect_same(starts_only.start(n), gait.at(static_cast<double>(n) * h));
    if (n < 600) expect_same(with_mid.midpoint(n), gait.at(static_cast<double>(n) * h + 0.5 * h));
  }
  EXPECT_TRUE(with_mid.serves(h, 600, true));
  EXPECT_TRUE(with_mid.serves(h, 300, true));
  EXPECT_FALSE(with_mid.serves(h, 601, true));
  EXPECT_FALSE(with_mid.serves(0.5 * h, 600, true));
  EXPECT_FALSE(starts_only.serves(h, 600, true));
  EXPECT_TRUE(starts_only.serves(h, 600, false));
}

void expect_identical(const ScenarioResult& a, const ScenarioResult& b) {
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    const auto& ta = a.runs[k].result.trajectory.samples;
    const auto& tb = b.runs[k].result.trajectory.samples;
    ASSERT_EQ(ta.size(), tb.size());
    for (std::size_t i = 0; i < ta.size(); ++i) {
      ASSERT_EQ(ta[i].q, tb[i].q) << a.runs[k].spec.name << " sample " << i;
      ASSERT_EQ(ta[i].tau_q, tb[i].tau_q) << a.runs[k].spec.name << " sample " << i;
    }
  }
}

TEST(ReferenceTable, SharedOwnAndCachedTablesGiveIdenticalRuns) {
  Scenario sc = Scenario::paper();
  for (SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
    sc.sim.mode = mode;
    const ScenarioResult fresh = run_scenario(sc);  // one table for the three controllers
    ReferenceCache cache;
    const ScenarioResult cached1 = run_scenario(sc, &cache);
    const ScenarioResult cached2 = run_scenario(sc, &cache);  // reused table
    EXPECT_EQ(cache.builds(), 1);
    expect_identical(fresh, cached1);
    expect_identical(fresh, cached2);
    // simulate() without a table samples its own.
    const Model nominal(sc.model);
    const TruePlant plant(sc.model, sc.uncertainty);
    const ClockGait gait(sc.gait, sc.model);
    const auto ctrl = sc.controllers[2].build();
    const RunResult own = simulate({&nominal, &plant, &gait, ctrl.get()}, initial_state_on_reference(gait), sc.sim);
    const auto& a = own.trajectory.samples;
    const auto& b = fresh.runs[2].result.trajectory.samples;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].q, b[i].q) << "sample " << i;
  }
}

TEST(ReferenceTable, CacheRebuildsWhenTheReferenceChanges) {
  Scenario sc = Scenario::paper();
  sc.controllers.resize(1);  // ctc only: fast
  ReferenceCache cache;
  run_scenario(sc, &cache);
  sc.uncertainty.disturbance[1].amplitude *= 2.0;  // the plant only: same reference
  sc.uncertainty.mass_factor[2] = 1.5;
  sc.initial_q_offset[1] = 0.01;
  run_scenario(sc, &cache);
  EXPECT_EQ(cache.builds(), 1);
  sc.gait.clearance_m += 0.005;
  run_scenario(sc, &cache);
  EXPECT_EQ(cache.builds(), 2);
  sc.model.link[0].length_m += 0.01;  // the nominal legs change the inverse kinematics
  run_scenario(sc, &cache);
  EXPECT_EQ(cache.builds(), 3);
  sc.sim.dt_s = 5e-4;
  run_scenario(sc, &cache);
  EXPECT_EQ(cache.builds(), 4);
  sc.sim.mode = SimMode::Sampled;
  run_scenario(sc, &cache);
  EXPECT_EQ(cache.builds(), 5);
}

TEST(ReferenceTable, StepperRefusesToRunPastTheReference) {
  const Scenario sc = Scenario::paper();
  const Model nominal(sc.model);
  const TruePlant plant(sc.model, sc.uncertainty);
  const ClockGait gait(sc.gait, sc.model);
  const auto ctrl = sc.controllers[0].build();
  SimOptions opt = sc.sim;
  opt.duration_s = 0.01;
  ClosedLoopStepper st({&nominal, &plant, &gait, ctrl.get()}, opt);
  std::string why;
  ASSERT_EQ(st.reset(initial_state_on_reference(gait), why), RunStatus::Completed);
  for (std::size_t n = 0; n < st.total_steps(); ++n) ASSERT_EQ(st.step(why), RunStatus::Completed) << why;
  EXPECT_THROW(st.step(why), std::out_of_range);
}

}  // namespace
}  // namespace biped
