// The closed loop: whole 0.6 s runs of simulate() per controller and mode, with
// the time reported per RK4 step (items = steps), and the paper's experiment.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <string>

#include "biped/sim/batch.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/sim/stepper.hpp"

namespace {

using namespace biped;

// On a shared machine the fastest repetition is the best estimate of the cost
// itself (interference only adds time): report it beside mean/median.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

struct Plant {
  Scenario sc = Scenario::paper();
  Model nominal{sc.model};
  TruePlant plant{sc.model, sc.uncertainty};
  ClockGait gait{sc.gait, sc.model};
  InitialState x0 = initial_state_on_reference(gait);
};

// arg0: controller index in Scenario::paper() (0 ctc, 1 smc, 2 hybrid_smc); arg1: 0 continuous, 1 sampled.
void BM_Simulate(benchmark::State& state) {
  const Plant p;
  const auto ctrl = p.sc.controllers[static_cast<std::size_t>(state.range(0))].build();
  SimOptions opt = p.sc.sim;
  opt.mode = state.range(1) == 0 ? SimMode::Continuous : SimMode::Sampled;
  opt.record_every = 1;
  std::size_t steps = 0;
  for (auto _ : state) {
    RunResult r = simulate({&p.nominal, &p.plant, &p.gait, ctrl.get()}, p.x0, opt);
    steps += r.steps;
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.SetLabel(ctrl->name() + std::string(opt.mode == SimMode::Continuous ? "/continuous" : "/sampled"));
}
BENCHMARK(BM_Simulate)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

// One closed-loop RK4 step as the target counts it (continuous: four
// evaluations of the controller, the nominal model and the true plant; sampled:
// one controller evaluation and one plant RK4 step), with the reference table
// shared as run_scenario shares it and nothing recorded. Items = steps.
void BM_ClosedLoopStep(benchmark::State& state) {
  const Plant p;
  const auto ctrl = p.sc.controllers[static_cast<std::size_t>(state.range(0))].build();
  SimOptions opt = p.sc.sim;
  opt.mode = state.range(1) == 0 ? SimMode::Continuous : SimMode::Sampled;
  const auto steps = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
  const ReferenceTable table(p.gait, opt.dt_s, steps, opt.mode == SimMode::Continuous);
  ClosedLoopStepper st({&p.nominal, &p.plant, &p.gait, ctrl.get(), {}, &table}, opt);
  std::string why;
  std::size_t done = 0;
  for (auto _ : state) {
    if (st.reset(p.x0, why) != RunStatus::Completed) state.SkipWithError(why.c_str());
    for (std::size_t n = 0; n < st.total_steps(); ++n)
      if (st.step(why) != RunStatus::Completed) state.SkipWithError(why.c_str());
    done += st.total_steps();
    benchmark::DoNotOptimize(st.q());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
  state.SetLabel(ctrl->name() + std::string(opt.mode == SimMode::Continuous ? "/continuous" : "/sampled"));
}
BENCHMARK(BM_ClosedLoopStep)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMicrosecond)
    ->ComputeStatistics("min", fastest);

// Four robots per step (sim/batch.hpp): simulate_batch() of the paper's plant
// in every lane, the reference table shared, 600 steps. Items = robot-steps,
// so the time per item compares with BM_ClosedLoopStep's per step (which
// keeps no metrics; a batch accumulates a campaign row's).
void BM_BatchStep(benchmark::State& state) {
  const Plant p;
  const auto ctrl = p.sc.controllers[static_cast<std::size_t>(state.range(0))].build();
  const SimOptions opt = p.sc.sim;
  const auto steps = static_cast<std::size_t>(std::llround(opt.duration_s / opt.dt_s));
  const ReferenceTable table(p.gait, opt.dt_s, steps, true);
  const TruePlant* plants[4] = {&p.plant, &p.plant, &p.plant, &p.plant};
  BatchRunResult out[4];
  std::size_t done = 0;
  for (auto _ : state) {
    simulate_batch(p.nominal, table, *ctrl, plants, p.x0, opt, out);
    if (out[0].status != RunStatus::Completed) state.SkipWithError(out[0].reason.c_str());
    done += 4 * steps;
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(done));
  state.SetLabel(ctrl->name() + "/continuous/4 lanes");
}
BENCHMARK(BM_BatchStep)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond)->ComputeStatistics("min", fastest);

// The paper's experiment as `biped reproduce` runs it: three controllers, 0.6 s each, metrics included.
void BM_PaperExperiment(benchmark::State& state) {
  const Scenario sc = Scenario::paper();
  for (auto _ : state) {
    ScenarioResult r = run_scenario(sc);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PaperExperiment)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", fastest);

}  // namespace
