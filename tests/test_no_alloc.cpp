// The hot path never allocates: controller compute, Model::dynamics, the true
// plant's relative dynamics and a whole closed-loop step (STYLE.md, MuJoCo's
// "no allocation once a simulation runs").
//
// This TU replaces the global operator new/delete for the whole biped_tests
// binary; the replacement only counts (an atomic) and forwards to malloc/free.
// Tests read the counter before and after the code under test, so allocations
// elsewhere (gtest, other tests) do not matter.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "biped/sim/batch.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/sim/stepper.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace {
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_alloc_aligned(std::size_t n, std::align_val_t al) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(al);
  const std::size_t size = n == 0 ? a : (n + a - 1) / a * a;  // aligned_alloc wants a multiple of a
  if (void* p = std::aligned_alloc(a, size)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

// For the other test files (tests/test_every_controller.cpp): the same counter.
namespace biped::test_support {
long allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace biped::test_support

namespace {

using namespace biped;

long allocations() { return biped::test_support::allocation_count(); }

struct Paper {
  Scenario sc = Scenario::paper();
  Model nominal{sc.model};
  TruePlant plant{sc.model, sc.uncertainty};
  ClockGait gait{sc.gait, sc.model};
};

TEST(NoAlloc, CounterSeesAllocations) {  // the harness itself must be able to fail
  const long before = allocations();
  auto* p = new std::string(100, 'x');
  delete p;
  EXPECT_GE(allocations() - before, 1);
}

TEST(NoAlloc, ControllerCompute) {
  const Paper p;
  for (const auto& spec : p.sc.controllers) {
    const auto c = spec.build();
    std::vector<double> x(static_cast<std::size_t>(c->state_size()), 0.01), dx(x.size());
    const GaitSample ref = p.gait.at(0.2);
    const Vec5 q = ref.q + Vec5::Constant(1e-3), dq = ref.dq;
    const RelativeDynamics rd = relative_dynamics(p.nominal, q, dq);
    ControlOutput out;
    const ControlContext ctx{0.2, &q, &dq, &ref, &rd};
    const long before = allocations();
    for (int k = 0; k < 100; ++k) c->compute(ctx, x, out, dx);
    EXPECT_EQ(allocations() - before, 0) << spec.name;
    EXPECT_TRUE(out.tau_q.allFinite());
  }
}

TEST(NoAlloc, ModelAndTruePlantDynamics) {
  const Paper p;
  const Vec5 q = p.gait.at(0.3).q, dq = p.gait.at(0.3).dq;
  const Trig trig = Trig::of(to_absolute(q));
  Dynamics d;
  RelativeDynamics r, rt;
  const long before = allocations();
  for (int k = 0; k < 100; ++k) {
    p.nominal.dynamics(trig, to_absolute(dq), d);
    to_relative(d, r);
    p.plant.relative_dynamics(trig, dq, 1e-3 * k, rt);  // time-varying torso mass
  }
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_TRUE(rt.H.allFinite());
}

TEST(NoAlloc, ClosedLoopStepBothModes) {
  const Paper p;
  for (const SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
    for (const auto& spec : p.sc.controllers) {
      const auto c = spec.build();
      SimOptions opt = p.sc.sim;
      opt.mode = mode;
      opt.substeps = 2;
      ClosedLoopStepper st({&p.nominal, &p.plant, &p.gait, c.get()}, opt);
      std::string why;
      why.reserve(256);
      ASSERT_EQ(st.reset(initial_state_on_reference(p.gait), why), RunStatus::Completed);
      Trajectory traj;
      traj.reserve(101);
      const long before = allocations();
      for (int k = 0; k < 100; ++k) {
        ASSERT_EQ(st.step(why), RunStatus::Completed) << why;
        traj.samples.push_back(st.sample());
      }
      EXPECT_EQ(allocations() - before, 0) << spec.name << " " << to_string(mode);
      EXPECT_EQ(st.step_index(), 100u);
    }
  }
}

// The adaptive integrator allocates its solver at construction; its steps, in
// both modes (the sampled one restarting CVODE at every sample), allocate nothing.
TEST(NoAlloc, AdaptiveStepsBothModes) {
  const Paper p;
  for (const SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
    for (const auto& spec : p.sc.controllers) {
      const auto c = spec.build();
      SimOptions opt = p.sc.sim;
      opt.mode = mode;
      opt.integrator = Integrator::CvodeBdf;
      ClosedLoopStepper st({&p.nominal, &p.plant, &p.gait, c.get()}, opt);
      std::string why;
      why.reserve(256);
      ASSERT_EQ(st.reset(initial_state_on_reference(p.gait), why), RunStatus::Completed);
      ASSERT_EQ(st.step(why), RunStatus::Completed) << why;  // the first step may still allocate (lazily built tables)
      const long before = allocations();
      for (int k = 0; k < 100; ++k) ASSERT_EQ(st.step(why), RunStatus::Completed) << why;
      EXPECT_EQ(allocations() - before, 0) << spec.name << " " << to_string(mode);
      EXPECT_GT(st.adaptive_integrator()->stats().steps, 0u);
    }
  }
}

// The stepper is what simulate() runs: the same trajectory step by step.
// A batch (sim/batch.hpp) allocates its lanes' state once per run: the count
// does not grow with the steps.
TEST(NoAlloc, BatchAllocatesPerRunNotPerStep) {
  const Paper p;
  const TruePlant* plants[4] = {&p.plant, &p.plant, &p.plant, &p.plant};
  BatchRunResult out[4];
  for (const auto& spec : p.sc.controllers) {
    const auto c = spec.build();
    long count[2];
    for (int k = 0; k < 2; ++k) {
      SimOptions opt = p.sc.sim;
      opt.duration_s = k == 0 ? 0.05 : 0.2;
      const ReferenceTable table(p.gait, opt.dt_s, static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s)),
                                 true);
      const long before = allocations();
      simulate_batch(p.nominal, table, *c, plants, initial_state_on_reference(p.gait), opt, out);
      count[k] = allocations() - before;
      ASSERT_EQ(out[3].status, RunStatus::Completed) << out[3].reason;
    }
    EXPECT_EQ(count[0], count[1]) << spec.name;
  }
}

TEST(NoAlloc, StepperMatchesSimulate) {
  const Paper p;
  const auto c = p.sc.controllers[2].build();
  const InitialState x0 = initial_state_on_reference(p.gait);
  const RunResult r = simulate({&p.nominal, &p.plant, &p.gait, c.get()}, x0, p.sc.sim);
  ASSERT_TRUE(r.ok()) << r.reason;
  ClosedLoopStepper st({&p.nominal, &p.plant, &p.gait, c.get()}, p.sc.sim);
  std::string why;
  ASSERT_EQ(st.reset(x0, why), RunStatus::Completed);
  for (std::size_t n = 0; n < st.total_steps(); ++n) ASSERT_EQ(st.step(why), RunStatus::Completed);
  st.evaluate();
  const Sample& last = r.trajectory.samples.back();
  EXPECT_EQ(st.time(), last.t);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(st.q()[i], last.q[i]);
    EXPECT_EQ(st.dq()[i], last.dq[i]);
  }
}

// Walking runs on the same stepper: after the first step (which may still
// allocate: the first formatted message, lazily built tables), whole steps --
// the closed loop, the touchdown search, the impact map, the restart, the
// per-step statistics (reserved for max_steps) -- allocate nothing, recording
// off or with the rows reserved. Nominal and time-varying (paper) plants, the
// phase reference with and without the post-impact blend, and the clock reference.
TEST(NoAlloc, WalkingStepsAfterTheFirst) {
  struct Case {
    const char* file;
    const char* controller;
    bool record;
  };
  for (const Case c : {Case{"/scenarios/walk.yaml", "hybrid_smc", false}, Case{"/scenarios/walk.yaml", "ctc", true},
                       Case{"/scenarios/walk_uncertain_blend.yaml", "hybrid_smc", true},
                       Case{"/scenarios/walk_uncertain.yaml", "smc", false}}) {
    for (const ReferenceKind kind : {ReferenceKind::Phase, ReferenceKind::Clock}) {
      WalkScenario sc = load_walk_scenario(std::string(BIPED_SOURCE_DIR) + c.file);
      ASSERT_TRUE(set_walk_controller_kind(sc, c.controller));
      sc.walk.max_steps = 8;
      sc.walk.record = c.record;
      sc.reference = kind;
      const WalkRig rig(sc);
      const WalkSetup setup = rig.setup();
      Vec5 q0, dq0;
      initial_state_for_walk(setup, sc.initial_phase_rate_per_s, q0, dq0);
      Walker w(setup, q0, dq0, sc.walk);
      if (c.record) w.reserve_rows(20000);  // 8 steps of < 1 s at 1 ms
      ASSERT_TRUE(w.next_step()) << c.file << ": " << w.result().reason;
      const std::size_t steps_before = w.result().steps.size();
      const long before = allocations();
      int taken = 0;
      for (; taken < 5 && w.next_step(); ++taken) {
      }
      const long during = allocations() - before;
      const std::string label = std::string(c.file) + " " + c.controller + " " + to_string(kind);
      EXPECT_EQ(during, 0) << label;
      // Steps were really taken (a walk that falls at once would allocate nothing either).
      EXPECT_EQ(w.result().steps.size(), steps_before + 5) << label << ": " << w.result().reason;
      if (c.record) {
        EXPECT_GT(w.result().rows.size(), 5u * 300u) << label;
      }
    }
  }
}

}  // namespace
