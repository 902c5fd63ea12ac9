// biped_analysis: regenerates every number in docs/RESULTS.md.
//
//   cmake --build build/<dir> --target biped_analysis && build/<dir>/tools/analysis/biped_analysis
//
// Prints Markdown sections (A..G) to stdout; each is built from Scenario::paper()
// with one change stated in its heading. Deterministic: the same build gives
// the same output.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "biped/model/relative.hpp"
#include "biped/sim/scenario.hpp"
#include "learning_config.hpp"

using namespace biped;

namespace {

ControllerSpec spec(const std::string& name, const std::string& kind, const SmcParams& p = SmcParams::paper_hybrid()) {
  return ControllerSpec::make(name, kind, p);
}

const ControllerRun& find(const ScenarioResult& r, const std::string& name) {
  for (const auto& run : r.runs)
    if (run.spec.name == name) return run;
  throw std::runtime_error("no run " + name);
}

std::string v4(const Vec4& v, const char* f = "%.2e") {
  std::string s;
  char b[64];
  for (int l = 0; l < 4; ++l) {
    std::snprintf(b, sizeof b, f, v[l]);
    s += (l ? " | " : "") + std::string(b);
  }
  return s;
}

double mean4(const Vec4& v) { return v.mean(); }

// RMS over samples of the second difference of the applied torque (N m): zero
// for a torque that is linear over three samples; 4x the amplitude of a
// period-2 (sample-to-sample) oscillation.
Vec4 second_difference_rms(const Trajectory& tr) {
  Vec4 acc = Vec4::Zero();
  const auto& S = tr.samples;
  if (S.size() < 3) return acc;
  for (std::size_t i = 2; i < S.size(); ++i)
    for (int l = 0; l < 4; ++l) {
      const double d = S[i].tau_q[l + 1] - 2.0 * S[i - 1].tau_q[l + 1] + S[i - 2].tau_q[l + 1];
      acc[l] += d * d;
    }
  return (acc / double(S.size() - 2)).cwiseSqrt();
}

// Per-joint statistics of the true Upsilon and of the observer residual.
struct UpsStats {
  Vec4 max_ups = Vec4::Zero(), rms_ups = Vec4::Zero(), rms_res = Vec4::Zero(), max_res = Vec4::Zero();
};
UpsStats ups_stats(const Trajectory& tr) {
  UpsStats u;
  for (const auto& s : tr.samples)
    for (int l = 0; l < 4; ++l) {
      const double y = s.upsilon[l + 1], r = y - s.upsilon_hat[l];
      u.max_ups[l] = std::max(u.max_ups[l], std::abs(y));
      u.max_res[l] = std::max(u.max_res[l], std::abs(r));
      u.rms_ups[l] += y * y;
      u.rms_res[l] += r * r;
    }
  const double n = double(tr.samples.size());
  u.rms_ups = (u.rms_ups / n).cwiseSqrt();
  u.rms_res = (u.rms_res / n).cwiseSqrt();
  return u;
}

void table2(SimMode mode) {
  Scenario sc = Scenario::paper();
  sc.sim.mode = mode;
  const auto r = run_scenario(sc);
  std::printf("\n### %s mode (Scenario::paper(), one step, h = T = 1 ms)\n\n", to_string(mode));
  std::printf(
      "| controller | max e1 | max e2 | max e3 | max e4 | RMS e1 | RMS e2 | RMS e3 | RMS e4 | chattering (max over "
      "joints, N m) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::printf("| paper CTC (Table 2) | 0.0835 | 0.0631 | 0.0233 | 0.0292 | - | - | - | - | - |\n");
  std::printf("| paper hybrid SMC (Table 2) | 5.7e-08 | 5.7e-08 | 1.3e-07 | 2.6e-08 | - | - | - | - | - |\n");
  for (const auto& run : r.runs)
    std::printf("| ours %s | %s | %s | %.3f |\n", run.spec.name.c_str(), v4(run.metrics.max_abs_error).c_str(),
                v4(run.metrics.rms_error).c_str(), run.metrics.chattering.maxCoeff());
}

void explanation() {
  Scenario sc = Scenario::paper();
  const auto r = run_scenario(sc);
  const auto& hyb = find(r, "hybrid_smc");
  const auto& smcp = hyb.spec.params_as<SmcParams>();
  const UpsStats u = ups_stats(hyb.result.trajectory);
  std::printf("\n## B. Why the error is 1e-5..1e-4 and not 1e-7 (Scenario::paper(), continuous)\n\n");
  std::printf(
      "Boundary-layer residual: s ~ Phi (Upsilon - Upsilon_hat) / k, e ~ s / lambda1, so e ~ Phi |Upsilon - "
      "Upsilon_hat| / (k lambda1) = %.1e x |Upsilon - Upsilon_hat|.\n\n",
      smcp.phi / (smcp.k[0] * smcp.lambda1[0]));
  std::printf("| hybrid SMC, paper gains | joint 1 | joint 2 | joint 3 | joint 4 |\n|---|---|---|---|---|\n");
  std::printf("| max abs Upsilon (rad/s^2) | %s |\n", v4(u.max_ups, "%.1f").c_str());
  std::printf("| RMS Upsilon (rad/s^2) | %s |\n", v4(u.rms_ups, "%.1f").c_str());
  Vec4 pred_max, pred_rms;
  for (int l = 0; l < 4; ++l) {
    const double g = smcp.phi / (smcp.k[l] * smcp.lambda1[l]);
    pred_max[l] = g * u.max_res[l];
    pred_rms[l] = g * u.rms_res[l];
  }
  std::printf("| predicted max e = Phi max abs(Ups - Ups_hat)/(k lambda1) | %s |\n", v4(pred_max).c_str());
  std::printf("| measured max e | %s |\n", v4(hyb.metrics.max_abs_error).c_str());
  std::printf("| predicted RMS e = Phi RMS(Ups - Ups_hat)/(k lambda1) | %s |\n", v4(pred_rms).c_str());
  std::printf("| measured RMS e | %s |\n", v4(hyb.metrics.rms_error).c_str());
  std::printf("| corr(Upsilon_hat, Upsilon) | %s |\n", v4(hyb.metrics.observer_correlation, "%.3f").c_str());
  std::printf("| explained fraction | %s |\n", v4(hyb.metrics.observer_explained, "%.2e").c_str());
  Vec4 max_hat = Vec4::Zero();
  for (const auto& s : hyb.result.trajectory.samples) max_hat = max_hat.cwiseMax(s.upsilon_hat.cwiseAbs());
  std::printf("| max abs Upsilon_hat (rad/s^2) | %s |\n", v4(max_hat).c_str());
  std::printf("| final E_hat (rad/s^2) | %s |\n", v4(hyb.result.trajectory.samples.back().e_hat).c_str());
  std::printf(
      "\nWNN weight norm at the end of the step: %.2e (paper lambda_C = %.1f; effective LMS rate lambda_C Phi / k = "
      "%.1e 1/s).\n",
      hyb.result.trajectory.samples.back().wnn_weight_norm, smcp.lambda_c[0], smcp.lambda_c[0] * smcp.phi / smcp.k[0]);

  std::printf(
      "\nNominal plant (UncertaintyLaw::none(), Upsilon = 0): classical SMC error vs RK4 step h (integration error "
      "only).\n\n");
  std::printf("| h (ms) | max e1 | max e2 | max e3 | max e4 |\n|---|---|---|---|---|\n");
  for (double h : {1e-3, 5e-4, 2.5e-4}) {
    Scenario n = Scenario::paper();
    n.uncertainty = UncertaintyLaw::none();
    n.sim.dt_s = h;
    n.controllers = {spec("smc", "smc", SmcParams::classical())};
    const auto rn = run_scenario(n);
    std::printf("| %.2f | %s |\n", h * 1e3, v4(rn.runs[0].metrics.max_abs_error).c_str());
  }
  std::printf(
      "\nPaper uncertainty, classical SMC vs RK4 step h (the boundary-layer residual does not depend on h):\n\n");
  std::printf("| h (ms) | max e1 | max e2 | max e3 | max e4 |\n|---|---|---|---|---|\n");
  for (double h : {1e-3, 5e-4, 2.5e-4}) {
    Scenario n = Scenario::paper();
    n.sim.dt_s = h;
    n.controllers = {spec("smc", "smc", SmcParams::classical())};
    const auto rn = run_scenario(n);
    std::printf("| %.2f | %s |\n", h * 1e3, v4(rn.runs[0].metrics.max_abs_error).c_str());
  }
  std::printf("\nPaper uncertainty, classical SMC, boundary layer Phi scaled (error should scale with Phi):\n\n");
  std::printf("| Phi | max e1 | max e2 | max e3 | max e4 |\n|---|---|---|---|---|\n");
  for (double phi : {0.1, 0.01, 0.001}) {
    Scenario n = Scenario::paper();
    SmcParams p = SmcParams::classical();
    p.phi = phi;
    n.controllers = {spec("smc", "smc", p)};
    const auto rn = run_scenario(n);
    std::printf("| %g | %s |%s\n", phi, v4(rn.runs[0].metrics.max_abs_error).c_str(),
                rn.runs[0].result.ok() ? "" : (" " + std::string(to_string(rn.runs[0].result.status))).c_str());
  }
}

Scenario learning_scenario(int trials, SimMode mode = SimMode::Continuous) {
  Scenario sc = Scenario::paper();
  sc.trials = trials;
  sc.sim.mode = mode;
  sc.controllers = {spec("smc", "smc", SmcParams::classical()),
                    spec("hybrid_learn", "hybrid_smc", analysis::learning_hybrid())};
  return sc;
}

void learning() {
  const auto p = analysis::learning_hybrid();
  std::printf("\n## C. Learning configuration (analysis::learning_hybrid(), tools/analysis/learning_config.hpp)\n\n");
  std::printf(
      "inputs = {phase}, input_scale = {1}, nodes = %d, grid_inputs = {0}, centres [%g, %g], dilation %g..%g, lambda_C "
      "= %g, sigma = %g, dead_zone = %g, lambda_E = %g, lambda1 = %g, lambda2 = %g, k = %g, Phi = %g; trials = %d "
      "(continuous mode).\n\n",
      p.wnn.nodes, p.wnn.centre_min, p.wnn.centre_max, p.wnn.dilation_min, p.wnn.dilation_max, p.lambda_c[0],
      p.sigma[0], p.dead_zone[0], p.lambda_e[0], p.lambda1[0], p.lambda2[0], p.k[0], p.phi, analysis::kLearningTrials);
  const int N = 100;
  const auto r = run_scenario(learning_scenario(N));
  const auto& smc = find(r, "smc");
  const auto& hl = find(r, "hybrid_learn");
  std::printf(
      "| trial | SMC max e (j1..j4) | learning hybrid max e (j1..j4) | SMC RMS e | learning hybrid RMS e | "
      "corr(Ups_hat, Ups) | explained |\n|---|---|---|---|---|---|---|\n");
  for (int t : {1, 2, 5, 10, 20, 30, 40, 50, 75, 100}) {
    const auto& ms = smc.trial_metrics[t - 1];
    const auto& mh = hl.trial_metrics[t - 1];
    std::printf("| %d | %s | %s | %s | %s | %s | %s |\n", t, v4(ms.max_abs_error).c_str(), v4(mh.max_abs_error).c_str(),
                v4(ms.rms_error).c_str(), v4(mh.rms_error).c_str(), v4(mh.observer_correlation, "%.3f").c_str(),
                v4(mh.observer_explained, "%.4f").c_str());
  }
  const auto& ms = smc.trial_metrics[analysis::kLearningTrials - 1];
  const auto& mh = hl.trial_metrics[analysis::kLearningTrials - 1];
  std::printf("\nAt trial %d: SMC / learning hybrid, max e ratio = %s, RMS e ratio = %s.\n", analysis::kLearningTrials,
              v4(ms.max_abs_error.cwiseQuotient(mh.max_abs_error), "%.1f").c_str(),
              v4(ms.rms_error.cwiseQuotient(mh.rms_error), "%.1f").c_str());
  Vec4 worst = Vec4::Zero();
  for (int t = 20; t <= N; ++t) worst = worst.cwiseMax(hl.trial_metrics[t - 1].max_abs_error);
  std::printf("Worst max e of the learning hybrid over trials 20..%d: %s (SMC: %s).\n", N, v4(worst).c_str(),
              v4(ms.max_abs_error).c_str());
  std::printf("Final weight norm after %d trials: %.1f; final E_hat: %s.\n", N,
              hl.result.trajectory.samples.back().wnn_weight_norm,
              v4(hl.result.trajectory.samples.back().e_hat).c_str());

  // Robustness of the drift levers: sigma-modification with the same configuration.
  std::printf("\nSigma-modification (same configuration, %d trials): trade-off between drift protection and bias.\n\n",
              N);
  std::printf(
      "| sigma | leak lambda_C sigma (1/s) | max e at trial 30 | max e at trial 100 | RMS e at trial 100 | min corr at "
      "trial 100 |\n|---|---|---|---|---|---|\n");
  for (double sg : {0.0, 1e-7, 1e-6, 1e-5}) {
    Scenario sc = learning_scenario(N);
    sc.controllers[1].params_as<SmcParams>().sigma = Vec4::Constant(sg);
    sc.controllers.erase(sc.controllers.begin());
    const auto rr = run_scenario(sc);
    const auto& tm = rr.runs[0].trial_metrics;
    std::printf("| %g | %g | %s | %s | %s | %.3f |\n", sg, sg * p.lambda_c[0], v4(tm[29].max_abs_error).c_str(),
                v4(tm[N - 1].max_abs_error).c_str(), v4(tm[N - 1].rms_error).c_str(),
                tm[N - 1].observer_correlation.minCoeff());
  }
  std::printf(
      "\nLearning-rate sensitivity (trial 30):\n\n| lambda_C | max e (j1..j4) | RMS e | min corr "
      "|\n|---|---|---|---|\n");
  for (double lc : {1e5, 3e5, 1e6, 3e6, 1e7}) {
    Scenario sc = learning_scenario(analysis::kLearningTrials);
    sc.controllers[1].params_as<SmcParams>().lambda_c = Vec4::Constant(lc);
    sc.controllers.erase(sc.controllers.begin());
    const auto rr = run_scenario(sc);
    const auto& run = rr.runs[0];
    if (!run.result.ok())
      std::printf("| %g | %s at trial %zu, t = %.3f s | - | - |\n", lc, to_string(run.result.status),
                  run.trial_metrics.size(), run.result.end_time_s);
    else
      std::printf("| %g | %s | %s | %.3f |\n", lc, v4(run.metrics.max_abs_error).c_str(),
                  v4(run.metrics.rms_error).c_str(), run.metrics.observer_correlation.minCoeff());
  }
  std::printf(
      "\nRandom vs grid translations (same configuration otherwise, trial 30):\n\n| translations | max e | RMS e | "
      "corr |\n|---|---|---|---|\n");
  for (bool grid : {false, true}) {
    Scenario sc = learning_scenario(analysis::kLearningTrials);
    if (!grid) sc.controllers[1].params_as<SmcParams>().wnn.grid_inputs.clear();
    sc.controllers.erase(sc.controllers.begin());
    const auto rr = run_scenario(sc);
    const auto& m = rr.runs[0].metrics;
    std::printf("| %s | %s | %s | %s |\n", grid ? "grid" : "random (seed 1)", v4(m.max_abs_error).c_str(),
                v4(m.rms_error).c_str(), v4(m.observer_correlation, "%.3f").c_str());
  }
}

void ablation(SimMode mode) {
  std::printf("\n### Ablation, %s mode\n\n", to_string(mode));
  std::printf(
      "| configuration | controller | max e (j1..j4) | mean RMS e | min corr | final E_hat (max over joints) "
      "|\n|---|---|---|---|---|---|\n");
  for (int cfg = 0; cfg < 2; ++cfg) {
    const SmcParams base = cfg == 0 ? SmcParams::paper_hybrid() : analysis::learning_hybrid();
    SmcParams noE = base, noW = base;
    noE.compensator = false;
    noW.observer = false;
    Scenario sc = Scenario::paper();
    sc.sim.mode = mode;
    sc.trials = cfg == 0 ? 1 : analysis::kLearningTrials;
    const ControllerSpec ctc = ControllerSpec::of_kind("ctc", "CTC");
    sc.controllers = {ctc, spec("SMC", "smc", SmcParams::classical()), spec("hybrid SMC", "hybrid_smc", base),
                      spec("hybrid without E_hat", "hybrid_smc", noE), spec("hybrid without WNN", "hybrid_smc", noW)};
    const auto r = run_scenario(sc);
    for (const auto& run : r.runs) {
      const bool wnn = run.spec.observer_seed().has_value();
      char corr[32] = "-";
      if (wnn) std::snprintf(corr, sizeof corr, "%.3f", run.metrics.observer_correlation.minCoeff());
      std::printf("| %s | %s%s | %s | %.2e | %s | %.2e |\n", cfg == 0 ? "paper (1 step)" : "learning (trial 30)",
                  run.spec.name.c_str(),
                  run.result.ok() ? "" : (" [" + std::string(to_string(run.result.status)) + "]").c_str(),
                  v4(run.metrics.max_abs_error).c_str(), mean4(run.metrics.rms_error), corr,
                  run.result.trajectory.samples.back().e_hat.maxCoeff());
    }
  }
}

// Linearised sampled-data error dynamics inside the boundary layer (lambda2 = 0):
// e'' = B u held over T, u = -lambda1 de - (k/Phi)(de + lambda1 e), with B the
// true/nominal input gain of the actuated joints after the ankle row is closed
// (B = I for a perfect model). Returns the spectral radius of the 8x8 map.
double spectral_radius(const Eigen::Matrix4d& B, double T, double lambda1, double K) {
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  // u = Fe e + Fd de
  const Eigen::Matrix4d Fe = -K * lambda1 * I, Fd = -(lambda1 + K) * I;
  A.block<4, 4>(0, 0) = I + 0.5 * T * T * B * Fe;
  A.block<4, 4>(0, 4) = T * I + 0.5 * T * T * B * Fd;
  A.block<4, 4>(4, 0) = T * B * Fe;
  A.block<4, 4>(4, 4) = I + T * B * Fd;
  return A.eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::Matrix4d input_gain_at_start() {
  const Scenario sc = Scenario::paper();
  const Model nominal(sc.model);
  const TruePlant plant(sc.model, sc.uncertainty);
  const ClockGait gait(sc.gait, sc.model);
  const auto x0 = initial_state_on_reference(gait);
  const RelativeDynamics rn = relative_dynamics(nominal, x0.q, x0.dq);
  const RelativeDynamics rt = relative_dynamics(plant.model_at(0.0), x0.q, x0.dq);
  // U_act -> U (ankle row closed: U0 = -sum H0l Ul / H00) -> tau = H U -> qdd = Hbar^-1 tau.
  Eigen::Matrix<double, 5, 4> P = Eigen::Matrix<double, 5, 4>::Zero();
  for (int l = 0; l < 4; ++l) {
    P(l + 1, l) = 1.0;
    P(0, l) = -rn.H(0, l + 1) / rn.H(0, 0);
  }
  const Eigen::Matrix<double, 5, 4> M = rt.H.llt().solve(rn.H * P);
  return M.block<4, 4>(1, 0);
}

void sampled_analysis() {
  const double T = 1e-3;
  const Eigen::Matrix4d B = input_gain_at_start();
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  std::printf("\n## F. Sampled mode (T = 1 ms, zero-order hold)\n\n");
  std::printf("Input gain B = d(true qdd)/d(U) of the actuated joints at t = 0 (nominal robot: B = I); eigenvalues: ");
  const auto ev = B.eigenvalues();
  for (int i = 0; i < 4; ++i) std::printf("%s%.3f%+.3fi", i ? ", " : "", ev[i].real(), ev[i].imag());
  std::printf(
      "\n\nSpectral radius rho of the linearised sampled error dynamics inside the boundary layer (rho < 1: stable; "
      "rho near 1 with a negative eigenvalue: sample-to-sample oscillation):\n\n");
  std::printf(
      "| lambda1 | k | Phi | k/Phi (1/s) | T k/Phi | rho (B = I) | rho (true B) |\n|---|---|---|---|---|---|---|\n");
  struct G {
    double l1, k, phi;
  };
  const std::vector<G> grid{{500, 200, 0.1}, {500, 200, 0.2}, {500, 200, 0.4}, {500, 200, 0.8}, {500, 100, 0.1},
                            {500, 50, 0.1},  {200, 200, 0.4}, {200, 200, 1.0}, {100, 200, 1.0}, {100, 100, 1.0}};
  for (const auto& g : grid)
    std::printf("| %g | %g | %g | %g | %.2f | %.3f | %.3f |\n", g.l1, g.k, g.phi, g.k / g.phi, T * g.k / g.phi,
                spectral_radius(I, T, g.l1, g.k / g.phi), spectral_radius(B, T, g.l1, g.k / g.phi));

  std::printf(
      "\nSimulated, classical SMC on the paper's plant, one step (chattering = RMS of the torque change per sample; d2 "
      "= RMS of the second difference of torque, ~4x a period-2 oscillation's amplitude), max over joints:\n\n");
  std::printf(
      "| lambda1 | k | Phi | mode | max e (j1..j4) | mean RMS e | chattering (N m) | d2 (N m) "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& g : grid)
    for (SimMode mode : {SimMode::Continuous, SimMode::Sampled}) {
      Scenario sc = Scenario::paper();
      sc.sim.mode = mode;
      SmcParams p = SmcParams::classical();
      p.lambda1 = Vec4::Constant(g.l1);
      p.k = Vec4::Constant(g.k);
      p.phi = g.phi;
      sc.controllers = {spec("smc", "smc", p)};
      const auto r = run_scenario(sc);
      const auto& run = r.runs[0];
      std::printf("| %g | %g | %g | %s | %s%s | %.2e | %.3f | %.3f |\n", g.l1, g.k, g.phi, to_string(mode),
                  v4(run.metrics.max_abs_error).c_str(),
                  run.result.ok() ? "" : (" [" + std::string(to_string(run.result.status)) + "]").c_str(),
                  mean4(run.metrics.rms_error), run.metrics.chattering.maxCoeff(),
                  second_difference_rms(run.result.trajectory).maxCoeff());
    }

  std::printf("\nSampled mode, the paper's hybrid SMC and the learning configuration (trial 30), Phi varied:\n\n");
  std::printf(
      "| controller | Phi | trials | status | max e (j1..j4) | mean RMS e | min corr | chattering (N m) | d2 (N m) "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (int cfg = 0; cfg < 2; ++cfg)
    for (double phi : {0.1, 0.4}) {
      Scenario sc = Scenario::paper();
      sc.sim.mode = SimMode::Sampled;
      SmcParams p = cfg == 0 ? SmcParams::paper_hybrid() : analysis::learning_hybrid();
      p.phi = phi;
      sc.trials = cfg == 0 ? 1 : analysis::kLearningTrials;
      sc.controllers = {spec("h", "hybrid_smc", p)};
      const auto r = run_scenario(sc);
      const auto& run = r.runs[0];
      std::printf("| %s | %g | %zu | %s | %s | %.2e | %.3f | %.3f | %.3f |\n",
                  cfg == 0 ? "paper hybrid" : "learning hybrid", phi, run.trial_metrics.size(),
                  to_string(run.result.status), v4(run.metrics.max_abs_error).c_str(), mean4(run.metrics.rms_error),
                  run.metrics.observer_correlation.minCoeff(), run.metrics.chattering.maxCoeff(),
                  second_difference_rms(run.result.trajectory).maxCoeff());
    }
}

}  // namespace

int main() {
  std::printf("# biped_analysis output\n\n## A. Table 2\n");
  table2(SimMode::Continuous);
  table2(SimMode::Sampled);
  explanation();
  learning();
  std::printf("\n## D/E. Ablation (paper's uncertainty; paper gains; learning configuration at trial %d)\n",
              analysis::kLearningTrials);
  ablation(SimMode::Continuous);
  ablation(SimMode::Sampled);
  sampled_analysis();
  return 0;
}
