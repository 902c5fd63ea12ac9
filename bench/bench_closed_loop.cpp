// The closed loop: whole 0.6 s runs of simulate() per controller and mode, with
// the time reported per RK4 step (items = steps), and the paper's experiment.
#include <benchmark/benchmark.h>

#include "biped/sim/scenario.hpp"

namespace {

using namespace biped;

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

// The paper's experiment as `biped reproduce` runs it: three controllers, 0.6 s each, metrics included.
void BM_PaperExperiment(benchmark::State& state) {
  const Scenario sc = Scenario::paper();
  for (auto _ : state) {
    ScenarioResult r = run_scenario(sc);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PaperExperiment)->Unit(benchmark::kMillisecond);

}  // namespace
