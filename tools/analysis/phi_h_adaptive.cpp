// phi_h_adaptive: docs/RESULTS.md §2f's Phi = 1e-4 row measured with error
// control. Classical SMC at Phi = 1e-4 on the paper's plant (continuous mode),
// each run through simulate() as `biped run` does it: RK4 at h = 1 ms, 0.1 ms,
// 10 us, 1 us and cvode_bdf at rtol 1e-8, 1e-10 (the default), 1e-11, against a
// tight-tolerance reference (cvode_bdf, rtol 1e-12, atol 1e-14). Prints a
// Markdown table: integrator steps, right-hand-side evaluations, wall time (the
// fastest of three runs), max |e| per joint (the run's metric: over RK4's own
// steps, over the 1 ms output grid for cvode_bdf) and max over the 1 ms grid of
// |q_l - q_ref,l| per joint.
//
//   cmake --build --preset release --target phi_h_adaptive && build/release/tools/analysis/phi_h_adaptive
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "biped/sim/scenario.hpp"

using namespace biped;

namespace {

struct Rig {
  Rig() {
    SmcParams p = SmcParams::classical();
    p.phi = 1e-4;
    controller = ControllerSpec::make("smc", "smc", p).build();
  }
  Scenario sc = Scenario::paper();
  Model nominal{sc.model};
  TruePlant plant{sc.model, sc.uncertainty};
  ClockGait gait{sc.gait, sc.model};
  std::unique_ptr<Controller> controller;
};

struct Timed {
  RunResult r;
  double wall_s = 0.0;
};

// The run with every 1 ms sample recorded; the fastest of three when it takes under a second.
Timed run(const Rig& rig, SimOptions opt) {
  opt.record_every = static_cast<int>(std::llround(1e-3 / opt.dt_s));
  Timed best;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = simulate({&rig.nominal, &rig.plant, &rig.gait, rig.controller.get()},
                           initial_state_on_reference(rig.gait), opt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (k == 0 || wall < best.wall_s) best = {std::move(r), wall};
    if (wall > 1.0) break;
  }
  return best;
}

SimOptions rk4(double h) {
  SimOptions o;
  o.dt_s = h;
  return o;
}

SimOptions bdf(double rtol, double atol) {
  SimOptions o;
  o.integrator = Integrator::CvodeBdf;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// max over the 1 ms grid of |q_l - q_ref,l|, joints 1..4.
Vec4 deviation(const RunResult& a, const RunResult& ref) {
  Vec4 d = Vec4::Constant(NAN);
  if (a.trajectory.size() != ref.trajectory.size()) return d;
  d.setZero();
  for (std::size_t k = 0; k < a.trajectory.size(); ++k)
    for (int l = 0; l < 4; ++l)
      d[l] = std::max(d[l], std::abs(a.trajectory.samples[k].q[l + 1] - ref.trajectory.samples[k].q[l + 1]));
  return d;
}

std::string v4(const Vec4& v) {
  char b[96];
  std::snprintf(b, sizeof b, "%.3e %.3e %.3e %.3e", v[0], v[1], v[2], v[3]);
  return b;
}

void row(const char* method, const char* setting, const Timed& t, const RunResult& ref) {
  const RunResult& r = t.r;
  const bool adaptive = r.integrator != Integrator::Rk4;
  const std::size_t steps = adaptive ? r.integrator_stats.steps : r.steps;
  const std::size_t evals = adaptive ? r.integrator_stats.rhs_evaluations : 4 * r.steps;
  std::printf("| %s | %s | %zu | %zu | %.4f | %s | %s |%s\n", method, setting, steps, evals, t.wall_s,
              v4(r.metrics.max_abs_error).c_str(), v4(deviation(r, ref)).c_str(),
              r.ok() ? "" : (" " + std::string(to_string(r.status))).c_str());
  std::fflush(stdout);
}

}  // namespace

int main() {
  const Rig rig;
  const Timed ref = run(rig, bdf(1e-12, 1e-14));
  std::printf(
      "Classical SMC, Phi = 1e-4, paper plant, continuous mode, 0.6 s. Reference: cvode_bdf rtol 1e-12, "
      "atol 1e-14 (%zu steps, %.3f s); max |e| of the reference: %s\n\n",
      ref.r.integrator_stats.steps, ref.wall_s, v4(ref.r.metrics.max_abs_error).c_str());
  std::printf(
      "| integrator | h or rtol (atol) | steps | f evaluations | wall s | max abs e1..e4 (rad) | "
      "max abs (q - q_ref) 1..4 on the 1 ms grid (rad) |\n|---|---|---|---|---|---|---|\n");
  for (const double h : {1e-3, 1e-4, 1e-5, 1e-6}) {
    char s[32];
    std::snprintf(s, sizeof s, "h = %g s", h);
    row("rk4", s, run(rig, rk4(h)), ref.r);
  }
  for (const double rtol : {1e-8, 1e-10, 1e-11}) {
    char s[48];
    std::snprintf(s, sizeof s, "rtol %g (atol %g)", rtol, 1e-2 * rtol);
    row("cvode_bdf", s, run(rig, bdf(rtol, 1e-2 * rtol)), ref.r);
  }
}
