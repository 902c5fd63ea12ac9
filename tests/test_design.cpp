// Gait design by hybrid zero dynamics (design/hzd_design.hpp): the templated
// kernels against the double ones, the transcription's exact derivatives
// against central differences, and the designed gait against a full-order
// simulation under an input-output linearising controller (CTC on the outputs):
// periodic at impact, on the predicted orbit, the restricted Poincare map's fixed
// point and slope those of the simulated return map, every constraint held at
// every RK4 sample, and the cost converged in the number of nodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "biped/control/ctc.hpp"
#include "biped/design/design_scenario.hpp"
#include "biped/model/impact.hpp"
#include "biped/model/impact_kernel.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped {
namespace {

std::string sci(double v) { return fmt::format("{:.3e}", v); }

TEST(DesignKernels, TemplatedImpactEqualsImpactMap) {
  const Model m(ModelParams::rabbit());
  const Vec5 th(0.21, -0.15, -0.3, 0.25, 0.1), dth(1.1, 0.4, -0.2, 0.9, -1.3);
  const ImpactResult ref = impact_map(m, th, dth);
  const Mat5 H = m.mass_matrix(th);
  const Mat25 Jc = m.jacobian(Point::Com, th), Jf = m.jacobian(Point::SwingFoot, th);
  double h[5][5], jc[2][5], jf[2][5], w[5];
  for (int i = 0; i < 5; ++i) {
    w[i] = dth[i];
    for (int j = 0; j < 5; ++j) h[i][j] = H(i, j);
    for (int r = 0; r < 2; ++r) jc[r][i] = Jc(r, i), jf[r][i] = Jf(r, i);
  }
  const auto u = impact_kernel::impact(h, jc, jf, m.total_mass(), w);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(u.dtheta_plus[i], ref.dtheta_plus[i], 1e-12);
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(u.impulse[r], ref.impulse[r], 1e-11);
    EXPECT_NEAR(u.base_velocity[r], ref.base_velocity_plus[r], 1e-12);
  }
}

DesignSpec paper_spec(int intervals = 20) {
  DesignSpec s;
  s.model = ModelParams::paper();
  s.step_length_m = 0.30;
  s.intervals = intervals;
  s.start.hip_height_m = 0.58;
  s.start.clearance_m = 0.08;
  return s;
}

TEST(Design, ExactDerivativesMatchCentralDifferences) {
  const DesignProblemProbe p = design_probe(paper_spec(8));
  std::vector<double> grad, jac, g0;
  double f0 = 0.0;
  ASSERT_TRUE(p.eval(p.x0, f0, g0));
  ASSERT_TRUE(p.jacobian(p.x0, grad, jac));
  const std::size_t n = p.x0.size(), m = g0.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double h = 1e-6 * (1.0 + std::abs(p.x0[i]));
    std::vector<double> xp = p.x0, xm = p.x0, gp, gm;
    xp[i] += h;
    xm[i] -= h;
    double fp = 0.0, fm = 0.0;
    ASSERT_TRUE(p.eval(xp, fp, gp) && p.eval(xm, fm, gm));
    const double df = (fp - fm) / (2 * h);
    worst = std::max(worst, std::abs(df - grad[i]) / (1.0 + std::abs(df)));
    for (std::size_t r = 0; r < m; ++r) {
      const double d = (gp[r] - gm[r]) / (2 * h);
      const double e = std::abs(d - jac[r * n + i]) / (1.0 + std::abs(d));
      EXPECT_LT(e, 1e-5) << p.constraint_names[r] << " / x[" << i << "]";
      worst = std::max(worst, e);
    }
  }
  EXPECT_LT(worst, 1e-5);
  RecordProperty("worst_relative_derivative_error", sci(worst));
}

struct Designed {
  DesignScenario sc;
  DesignResult r;
};
const Designed& paper_design() {
  static const Designed d = [] {
    Designed x;
    x.sc.spec = paper_spec();
    x.r = design_gait(x.sc.spec);
    return x;
  }();
  return d;
}

TEST(Design, PaperGaitConvergesWithItsOrbit) {
  const Designed& d = paper_design();
  ASSERT_TRUE(d.r.converged) << d.r.status << " " << d.r.worst;
  const ZeroDynamics& z = d.r.summary.zd;
  EXPECT_TRUE(z.exists);
  EXPECT_GT(z.slope, 0.0);
  EXPECT_LT(z.slope, d.sc.spec.max_map_slope + 1e-9);
  // Impact invariance holds by construction.
  EXPECT_LT(z.position_defect, 1e-12);
  EXPECT_LT(z.velocity_defect, 1e-9);
  EXPECT_NEAR(d.r.summary.step_length_m, 0.30, 1e-9);
  EXPECT_LT(d.r.summary.max_violation, 1e-2 * d.sc.spec.min_normal_force_N);
}

// The designed gait walked by CTC (the input-output linearisation of the outputs) on the
// nominal robot, RK4 at dt (the walk file's 1 ms, or finer to see the quadrature's accuracy).
// The outputs' poles at -50, -50 (kp = 2500, kd = 100): HZD's full-order orbit is stable when
// the outputs converge fast against the step (the walk files' kp = 1000, kd = 500 have a pole at
// -2 1/s, and there the paper gait's impact states drift apart by a factor ~1.3 a step from 1e-8).
WalkResult walk_designed(const Designed& d, int steps, double rate_scale = 1.0, double dt = 1e-3) {
  WalkScenario w = designed_walk(d.sc, d.r);
  w.walk.sim.dt_s = dt;
  CtcParams fast;
  fast.kp = Vec4::Constant(2500.0);
  fast.kd = Vec4::Constant(100.0);
  w.controllers = {ControllerSpec::make("ctc", "ctc", fast)};
  w.walk.max_steps = steps;
  w.initial_phase_rate_per_s *= rate_scale;
  return run_walk(w).result;
}

TEST(Design, CtcWalksTheDesignedOrbitPeriodicAndAsPredicted) {
  const Designed& d = paper_design();
  ASSERT_TRUE(d.r.converged);
  const Model m(d.sc.spec.model);
  const WalkResult w = walk_designed(d, 20, 1.0, 2.5e-4);
  ASSERT_TRUE(w.ok()) << w.reason;
  const ZeroDynamics& z = d.r.summary.zd;
  double periodic = 0.0, zeta_err = 0.0, time_err = 0.0;
  for (std::size_t k = 1; k < w.steps.size(); ++k) {
    periodic = std::max(periodic, (w.steps[k].q_plus - w.steps[k - 1].q_plus).lpNorm<Eigen::Infinity>());
    periodic = std::max(periodic, (w.steps[k].dq_plus - w.steps[k - 1].dq_plus).lpNorm<Eigen::Infinity>());
    time_err = std::max(time_err, std::abs(w.steps[k].duration_s - z.step_time_s));
  }
  // zeta- of the simulation: the state just before each impact is the one mapped to q_plus; zeta
  // is kept by the impact up to delta^2: zeta+ = delta^2 zeta-.
  for (const StepStats& s : w.steps)
    zeta_err = std::max(zeta_err, std::abs(zeta_of(m, s.q_plus, s.dq_plus) / z.slope - z.zeta_minus) / z.zeta_minus);
  // The last two steps: the closed loop's own orbit, the start's transient decayed.
  const std::size_t n = w.steps.size();
  const double last = std::max((w.steps[n - 1].q_plus - w.steps[n - 2].q_plus).lpNorm<Eigen::Infinity>(),
                               (w.steps[n - 1].dq_plus - w.steps[n - 2].dq_plus).lpNorm<Eigen::Infinity>());
  EXPECT_LT(periodic, 1e-8);
  EXPECT_LT(last, 1e-10);
  RecordProperty("impact_periodicity_last_step", sci(last));
  EXPECT_LT(zeta_err, 1e-8);
  EXPECT_LT(time_err, 1e-8);
  RecordProperty("impact_periodicity", sci(periodic));
  RecordProperty("zeta_relative_error", sci(zeta_err));
  RecordProperty("step_time_error_s", sci(time_err));
}

TEST(Design, RestrictedMapPredictsTheSimulatedReturnMap) {
  const Designed& d = paper_design();
  ASSERT_TRUE(d.r.converged);
  const Model m(d.sc.spec.model);
  const ZeroDynamics& z = d.r.summary.zd;
  // Start at 1.3 zeta*: s_dot+ scaled by sqrt(1.3). zeta- of step k from q_plus (zeta+ / delta^2).
  const WalkResult w = walk_designed(d, 6, std::sqrt(1.3), 2.5e-4);
  ASSERT_TRUE(w.ok()) << w.reason;
  std::vector<double> zm;
  for (const StepStats& s : w.steps) zm.push_back(zeta_of(m, s.q_plus, s.dq_plus) / z.slope);
  ASSERT_GE(zm.size(), 4u);
  double worst = 0.0;
  for (std::size_t k = 1; k < zm.size(); ++k)
    worst = std::max(worst, std::abs(zm[k] - restricted_map(z, zm[k - 1])) / z.zeta_minus);
  EXPECT_LT(worst, 1e-8);
  // The simulated map's slope and fixed point from two of its steps (it is affine in zeta-).
  const double slope = (zm[2] - zm[1]) / (zm[1] - zm[0]);
  const double fixed = (zm[1] - slope * zm[0]) / (1.0 - slope);
  EXPECT_NEAR(slope, z.slope, 1e-8);
  EXPECT_NEAR(fixed, z.zeta_minus, 1e-8 * z.zeta_minus);
  RecordProperty("restricted_map_worst_relative_error", sci(worst));
  RecordProperty("simulated_slope_minus_predicted", sci(slope - z.slope));
}

TEST(Design, EveryConstraintHoldsAtEveryRk4Sample) {
  const Designed& d = paper_design();
  ASSERT_TRUE(d.r.converged);
  const DesignSpec& sp = d.sc.spec;
  const BezierGait g(d.r.gait);
  const WalkResult w = walk_designed(d, 3);
  ASSERT_TRUE(w.ok()) << w.reason;
  ASSERT_GT(w.rows.size(), 100u);
  double normal = 1e300, ratio = 0.0, clear = 1e300, torque = 0.0, joint = -1e300;
  for (const WalkRow& r : w.rows) {
    normal = std::min(normal, r.grf[1]);
    ratio = std::max(ratio, std::abs(r.grf[0]) / r.grf[1]);
    const double s = g.phase_of(r.q, r.dq).s;
    const double bump = 4.0 * s * (1.0 - s);
    clear = std::min(clear, r.swing_foot[1] - sp.clearance_m * bump * bump);
    for (int j = 0; j < 4; ++j) {
      torque = std::max(torque, std::abs(r.u[j]) / sp.torque_limit_Nm[j]);
      joint = std::max({joint, sp.joint_lower_rad[j] - r.q[j + 1], r.q[j + 1] - sp.joint_upper_rad[j]});
    }
  }
  EXPECT_GE(normal, sp.min_normal_force_N - 1e-3);
  EXPECT_LE(ratio, sp.mu + 1e-6);
  EXPECT_GE(clear, -1e-6);
  EXPECT_LE(torque, 1.0 + 1e-6);
  EXPECT_LE(joint, 1e-6);
  EXPECT_TRUE(w.contact().valid);
  RecordProperty("min_normal_force_N", sci(normal));
  RecordProperty("min_clearance_margin_m", sci(clear));
  RecordProperty("joint_limit_margin_rad", sci(-joint));
}

TEST(Design, DoublingTheNodesChangesTheCostLittle) {
  const Designed& d = paper_design();
  ASSERT_TRUE(d.r.converged);
  const DesignResult r2 = design_gait(paper_spec(40));
  ASSERT_TRUE(r2.converged) << r2.status << " " << r2.worst;
  const double rel = std::abs(r2.summary.cost - d.r.summary.cost) / d.r.summary.cost;
  EXPECT_LT(rel, 1e-3);
  RecordProperty("cost_change_doubling_nodes", sci(rel));
}

}  // namespace
}  // namespace biped
