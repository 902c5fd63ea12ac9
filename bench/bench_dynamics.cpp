// Cost of the dynamics building blocks that every RK4 stage of a closed-loop
// run calls: sines/cosines, H B G, the change to relative coordinates, the
// forward dynamics (absolute, relative, the uncertain true plant) and the
// reference gait.
//
// Each benchmark cycles through a table of slightly different states so the
// compiler cannot hoist the work out of the loop and no branch predictor or
// cache sees the very same input twice in a row.
//
// The binary reports the build type in its context ("biped_build_type") and
// warns when it is not Release: Debug numbers are meaningless.
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <iostream>
#include <random>
#include <string>

#include "biped/campaign/campaign.hpp"
#include "biped/gait/clock_gait.hpp"
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"
#include "biped/numerics/spd_solve.hpp"
#include "biped/plant/true_plant.hpp"

namespace {

using namespace biped;

// --- build type in the context, warning if not Release ---------------------
const bool kContextRegistered = [] {
  campaign::keep_buffers_in_heap();  // as the biped CLI does at startup (campaign.hpp)
  const std::string build_type = BIPED_BUILD_TYPE;
  benchmark::AddCustomContext("biped_build_type", build_type);
  if (build_type != "Release") {
    benchmark::AddCustomContext("biped_warning", "not a Release build: timings are not representative");
    std::cerr << "***WARNING*** biped_bench was built as '" << build_type
              << "', not Release: timings are not representative\n";
  }
  return true;
}();

// --- a table of nearby states ----------------------------------------------
constexpr std::size_t kStates = 64;  // power of two

struct States {
  std::array<Vec5, kStates> theta, dtheta, q, dq, tau_theta, tau_q;
  std::array<Trig, kStates> trig;
  std::array<double, kStates> t;
  States() {
    std::mt19937 rng(123u);
    std::uniform_real_distribution<double> small(-0.05, 0.05);
    Vec5 base;
    base << 0.15, -0.05, 0.0, 0.25, 0.1;  // a mid-step posture
    for (std::size_t k = 0; k < kStates; ++k) {
      for (int i = 0; i < 5; ++i) {
        theta[k][i] = base[i] + small(rng);
        dtheta[k][i] = 1.0 + 20.0 * small(rng);
      }
      q[k] = to_relative(theta[k]);
      dq[k] = to_relative(dtheta[k]);
      Vec4 u;
      for (int i = 0; i < 4; ++i) u[i] = 400.0 * small(rng);
      tau_theta[k] = E_matrix() * u;
      tau_q[k] << 0.0, u;
      trig[k] = Trig::of(theta[k]);
      t[k] = 0.6 * static_cast<double>(k) / kStates;
    }
  }
};

const States& states() {
  static const States s;
  return s;
}

const Model& nominal() {
  static const Model m(ModelParams::paper());
  return m;
}

// --- benchmarks ------------------------------------------------------------
void BM_Trig_of(benchmark::State& state) {
  const States& s = states();
  std::size_t k = 0;
  for (auto _ : state) {
    Trig t = Trig::of(s.theta[k++ & (kStates - 1)]);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_Trig_of);

void BM_Model_dynamics_HBG(benchmark::State& state) {  // with a precomputed Trig
  const States& s = states();
  const Model& m = nominal();
  Dynamics d;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & (kStates - 1);
    m.dynamics(s.trig[i], s.dtheta[i], d);
    benchmark::DoNotOptimize(d);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Model_dynamics_HBG);

void BM_to_relative_STHS(benchmark::State& state) {  // H_q = S^T H S, B_q, G_q
  const States& s = states();
  const Model& m = nominal();
  std::array<Dynamics, kStates> dyn;
  for (std::size_t i = 0; i < kStates; ++i) m.dynamics(s.trig[i], s.dtheta[i], dyn[i]);
  RelativeDynamics r;
  std::size_t k = 0;
  for (auto _ : state) {
    to_relative(dyn[k++ & (kStates - 1)], r);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_to_relative_STHS);

// The 5x5 SPD solve of every forward-dynamics evaluation: Eigen's LLT against
// the unrolled L D L^T of spd_solve.hpp, on the mass matrices of the state table.
template <bool kEigen>
void BM_MassMatrixSolve(benchmark::State& state) {
  const States& s = states();
  const Model& m = nominal();
  std::array<Mat5, kStates> H;
  for (std::size_t i = 0; i < kStates; ++i) H[i] = m.mass_matrix(s.theta[i]);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & (kStates - 1);
    Vec5 x;
    if constexpr (kEigen)
      x = H[i].llt().solve(s.tau_theta[i]);
    else
      x = solve_spd(H[i], s.tau_theta[i]);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_MassMatrixSolve<true>)->Name("BM_MassMatrixSolve/eigen_llt");
BENCHMARK(BM_MassMatrixSolve<false>)->Name("BM_MassMatrixSolve/ldlt_unrolled");

void BM_Model_forward_dynamics(benchmark::State& state) {
  const States& s = states();
  const Model& m = nominal();
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & (kStates - 1);
    Vec5 a = m.forward_dynamics(s.theta[i], s.dtheta[i], s.tau_theta[i]);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_Model_forward_dynamics);

void BM_relative_forward_dynamics(benchmark::State& state) {
  const States& s = states();
  const Model& m = nominal();
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & (kStates - 1);
    Vec5 a = relative_forward_dynamics(m, s.q[i], s.dq[i], s.tau_q[i]);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_relative_forward_dynamics);

void BM_TruePlant_acceleration_paper(benchmark::State& state) {  // time-varying torso mass + disturbance
  const States& s = states();
  const TruePlant plant(ModelParams::paper(), UncertaintyLaw::paper());
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & (kStates - 1);
    Vec5 a = plant.acceleration(s.q[i], s.dq[i], s.tau_q[i], s.t[i]);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_TruePlant_acceleration_paper);

void BM_ClockGait_at(benchmark::State& state) {
  const States& s = states();
  const ClockGait gait(GaitParams{}, ModelParams::paper());
  std::size_t k = 0;
  for (auto _ : state) {
    GaitSample g = gait.at(s.t[k++ & (kStates - 1)]);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_ClockGait_at);

}  // namespace
