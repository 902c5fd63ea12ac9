// Controller compute(): one evaluation of each controller at a state near the
// paper's reference (the nominal dynamics precomputed, as in the closed loop).
#include <benchmark/benchmark.h>

#include <vector>

#include "biped/control/ctc.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/gait/clock_gait.hpp"
#include "biped/model/relative.hpp"
#include "biped/sim/scenario.hpp"

namespace {

using namespace biped;

struct Fixture {
  Model nominal{ModelParams::paper()};
  ClockGait gait{GaitParams{}, ModelParams::paper()};
  GaitSample ref = gait.at(0.2);
  Vec5 q = ref.q + Vec5::Constant(1e-3);
  Vec5 dq = ref.dq + Vec5::Constant(-2e-3);
  RelativeDynamics rd = relative_dynamics(nominal, q, dq);
};

void run_compute(benchmark::State& state, const Controller& c) {
  const Fixture f;
  std::vector<double> x(static_cast<std::size_t>(c.state_size()), 0.01), dx(x.size());
  ControlOutput out;
  const ControlContext ctx{0.2, &f.q, &f.dq, &f.ref, &f.rd};
  for (auto _ : state) {
    c.compute(ctx, x, out, dx);
    benchmark::DoNotOptimize(out);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
}

void BM_Compute_Ctc(benchmark::State& s) { run_compute(s, ComputedTorqueController(CtcParams{})); }
void BM_Compute_Smc(benchmark::State& s) { run_compute(s, SlidingModeController(SmcParams::classical(), "smc")); }
void BM_Compute_HybridSmc(benchmark::State& s) {
  run_compute(s, SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"));
}
BENCHMARK(BM_Compute_Ctc);
BENCHMARK(BM_Compute_Smc);
BENCHMARK(BM_Compute_HybridSmc);

// Nominal dynamics in q coordinates (trig + H B G + S^T H S), what every stage pays once per model.
void BM_NominalRelativeDynamics(benchmark::State& state) {
  const Fixture f;
  for (auto _ : state) {
    RelativeDynamics r = relative_dynamics(f.nominal, f.q, f.dq);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_NominalRelativeDynamics);

void BM_TruePlantRelativeDynamics(benchmark::State& state) {
  const Fixture f;
  const TruePlant plant(ModelParams::paper(), UncertaintyLaw::paper());
  const Trig trig = Trig::of(to_absolute(f.q));
  double t = 0.0;
  for (auto _ : state) {
    RelativeDynamics r;
    plant.relative_dynamics(trig, f.dq, t, r);
    t += 1e-4;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_TruePlantRelativeDynamics);

void BM_GaitReference(benchmark::State& state) {
  const Fixture f;
  double t = 0.0;
  for (auto _ : state) {
    GaitSample g = f.gait.at(t);
    t = t > 0.6 ? 0.0 : t + 1e-4;
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GaitReference);

}  // namespace
