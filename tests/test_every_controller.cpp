// One suite over every registered controller kind (as Crocoddyl tests every
// model): the built-in kinds and the toy of test_controller_registry.cpp, which
// this binary registers at start-up. A new kind is covered by being registered.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "biped/control/registry.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/batch.hpp"
#include "batch_compare.hpp"

namespace biped::test_support {
long allocation_count();  // tests/test_no_alloc.cpp counts every operator new
}

namespace {

using namespace biped;

class EveryController : public ::testing::TestWithParam<std::string> {
 protected:
  Scenario sc = Scenario::paper();
  Model nominal{sc.model};
  ClockGait gait{sc.gait, sc.model};
  ControllerSpec spec = ControllerSpec::of_kind(GetParam());
};

// The controller at a few points off the reference, with a non-zero adaptive state.
struct Probe {
  GaitSample ref;
  Vec5 q, dq;
  RelativeDynamics rd;
};
std::vector<Probe> probes(const Model& nominal, const ClockGait& gait) {
  std::vector<Probe> out;
  for (double t : {0.0, 0.17, 0.31, 0.59}) {
    Probe p;
    p.ref = gait.at(t);
    p.q = p.ref.q + Vec5(1e-3, -2e-3, 3e-3, -1e-3, 2e-3);
    p.dq = p.ref.dq + Vec5::Constant(1e-2);
    p.rd = relative_dynamics(nominal, p.q, p.dq);
    out.push_back(p);
  }
  return out;
}

bool same_bits(const ControlOutput& a, const ControlOutput& b) {
  return std::memcmp(a.tau_q.data(), b.tau_q.data(), sizeof(double) * 5) == 0 &&
         std::memcmp(a.U.data(), b.U.data(), sizeof(double) * 5) == 0;
}

TEST_P(EveryController, FiniteOutputsAnkleRowExactlyZeroNoAllocation) {
  const auto c = spec.build();
  std::vector<double> x(static_cast<std::size_t>(c->state_size()), 0.0), dx(x.size(), 0.0);
  c->initial_state(x);
  for (double& v : x) v += 0.01;
  for (const Probe& p : probes(nominal, gait)) {
    const ControlContext ctx{0.2, &p.q, &p.dq, &p.ref, &p.rd};
    ControlOutput out;
    const long before = test_support::allocation_count();
    c->compute(ctx, x, out, dx);
    EXPECT_EQ(test_support::allocation_count() - before, 0) << "compute allocated";
    EXPECT_TRUE(out.tau_q.allFinite());
    EXPECT_EQ(out.tau_q[0], 0.0) << "the ankle is not actuated";
    for (double v : dx) EXPECT_TRUE(std::isfinite(v));
  }
}

TEST_P(EveryController, CloneAndRepeatAreBitIdentical) {
  const auto c = spec.build();
  const auto twin = c->clone();
  EXPECT_EQ(twin->state_size(), c->state_size());
  std::vector<double> x(static_cast<std::size_t>(c->state_size()), 0.02), dx1(x.size()), dx2(x.size()), dx3(x.size());
  for (const Probe& p : probes(nominal, gait)) {
    const ControlContext ctx{0.3, &p.q, &p.dq, &p.ref, &p.rd};
    ControlOutput a, b, d;
    c->compute(ctx, x, a, dx1);
    c->compute(ctx, x, b, dx2);     // determinism: the same inputs, the same bits
    twin->compute(ctx, x, d, dx3);  // the clone is the same controller
    EXPECT_TRUE(same_bits(a, b));
    EXPECT_TRUE(same_bits(a, d));
    EXPECT_EQ(dx1, dx2);
    EXPECT_EQ(dx1, dx3);
  }
}

TEST_P(EveryController, RunsOneStepInBothModesDeterministically) {
  for (const SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
    Scenario s = sc;
    s.sim.mode = mode;
    s.controllers = {spec};
    const ScenarioResult r1 = run_scenario(s), r2 = run_scenario(s);
    ASSERT_EQ(r1.runs.size(), 1u);
    const RunResult& a = r1.runs[0].result;
    EXPECT_TRUE(a.ok()) << to_string(mode) << ": " << a.reason;
    ASSERT_GT(a.trajectory.size(), 0u);
    EXPECT_EQ(r1.runs[0].metrics.max_abs_error, r2.runs[0].metrics.max_abs_error);
    EXPECT_EQ(r1.runs[0].metrics.max_abs_torque, r2.runs[0].metrics.max_abs_torque);
    EXPECT_TRUE(r1.runs[0].metrics.max_abs_error.allFinite());
  }
}

// Every kind walks (the same Controller objects close the loop on the phase
// reference); whether it keeps walking is a property of its gains: the paper's
// kinds walk all five steps, any kind ends with a physical status and a reason,
// never a non-finite state.
TEST_P(EveryController, WalksFiveStepsOnTheNominalRobot) {
  WalkScenario w;
  w.controllers = {spec};
  w.walk.max_steps = 5;
  const WalkRun run = run_walk(w), again = run_walk(w);
  ASSERT_FALSE(run.result.rows.empty());
  for (const auto& row : run.result.rows) {
    ASSERT_TRUE(row.q.allFinite());
    ASSERT_TRUE(row.u.allFinite());
  }
  EXPECT_NE(run.result.status, WalkStatus::NonFinite) << run.result.reason;
  if (!run.result.ok()) EXPECT_FALSE(run.result.reason.empty());
  EXPECT_EQ(run.result.end_time_s, again.result.end_time_s);  // deterministic
  EXPECT_EQ(run.result.steps.size(), again.result.steps.size());
  const bool paper_kind = GetParam() == "ctc" || GetParam() == "smc" || GetParam() == "hybrid_smc";
  if (paper_kind) {
    EXPECT_TRUE(run.result.ok()) << to_string(run.result.status) << " after " << run.result.steps.size()
                                 << " steps: " << run.result.reason;
    EXPECT_EQ(run.result.steps.size(), 5u);
  }
}

// Several robots per step (sim/batch.hpp): a kind that declares a law in lanes
// (Controller::lane_law) runs four robots at once exactly as simulate() runs
// each, in continuous and sampled mode, with torque limits; a kind that does not
// is run one robot at a time (batch_supports() says no). Robots differ in their
// masses, lengths, torso-mass law and disturbances.
TEST_P(EveryController, LanesAreEachRobotsOwnRunBitForBit) {
  const auto c = spec.build();
  std::vector<TruePlant> plants;
  for (int i = 0; i < 4; ++i) {
    UncertaintyLaw u = UncertaintyLaw::paper(0.6);
    for (int k = 0; k < 5; ++k) {
      u.mass_factor[k] = 1.4 + 0.2 * ((i + k) % 4);
      u.length_factor[k] = 1.0 + 0.03 * i;
      u.disturbance[k].omega_radps = 4.0 + 3.0 * i + k;
    }
    u.torso_mass_amplitude = 0.05 * i;
    plants.emplace_back(sc.model, u);
  }
  std::vector<const TruePlant*> pp;
  for (const auto& p : plants) pp.push_back(&p);
  const InitialState x0 = initial_state_on_reference(gait);
  for (const SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
    SimOptions opt = sc.sim;
    opt.mode = mode;
    opt.duration_s = 0.1;
    opt.record = false;
    opt.substeps = 3;
    opt.torque_limit = Vec4(40.0, 25.0, 20.0, 10.0);
    if (!batch_supports(*c, opt)) {
      EXPECT_EQ(c->lane_law(), LaneLaw::None) << "a kind with a lane law that the lanes refuse";
      continue;
    }
    const auto steps = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
    const ReferenceTable table(gait, opt.dt_s, steps, true);
    std::vector<BatchRunResult> lanes(pp.size());
    simulate_batch(nominal, table, *c, pp, x0, opt, lanes);
    for (std::size_t i = 0; i < pp.size(); ++i) {
      const ClosedLoopSetup setup{&nominal, pp[i], &gait, c.get(), {}, &table};
      test_support::expect_same(batch_result_of(simulate(setup, x0, opt)), lanes[i],
                                std::string(to_string(mode)) + " robot " + std::to_string(i));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryController, ::testing::ValuesIn(controller_kinds()),
                         [](const auto& info) { return info.param; });

// The suite covers the toy of item 1 too (registered by test_controller_registry.cpp).
TEST(EveryControllerSuite, IncludesTheToyAndTheBuiltIns) {
  const auto kinds = controller_kinds();
  for (const char* k : {"ctc", "smc", "hybrid_smc", "pd_gravity"})
    EXPECT_NE(std::find(kinds.begin(), kinds.end(), k), kinds.end()) << k;
}

}  // namespace
