// The super-twisting SMC (control/super_twisting.hpp): Levant's gain rule, its
// keys, and on the paper's uncertain plant what the algorithm promises once its
// integrator has reached the uncertainty: the surface held at zero (tracking
// error far below the boundary-layer SMC's) and v = -Upsilon (its integrator
// estimates the uncertainty), in continuous and in 1 kHz sampled mode.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "biped/control/registry.hpp"
#include "biped/control/super_twisting.hpp"
#include "biped/model/relative.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/sim/scenario.hpp"

namespace {

using namespace biped;

Scenario scenario_of(const std::string& text) {
  return io::scenario_from_yaml(io::parse_yaml_text(text, "<st>"), "<st>");
}

std::string error_of(const std::string& text) {
  try {
    (void)scenario_of(text);
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

// The paper's plant (the default uncertainty) with the classical SMC and the super-twisting SMC.
std::string paper_with(const std::string& mode, const std::string& st) {
  return "sim: {mode: " + mode +
         ", dt_s: 0.001}\ncontrollers:\n"
         "  - {name: smc, kind: smc}\n"
         "  - {name: st, kind: super_twisting" +
         st + "}\n";
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= static_cast<double>(a.size()), mb /= static_cast<double>(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

TEST(SuperTwisting, GainsFollowLevantsRuleUnlessGiven) {
  SuperTwistingParams p;
  p.lipschitz = Vec4(500, 2000, 1, 100);
  const Vec4 k1 = p.k1_used(), k2 = p.k2_used();
  for (int l = 0; l < 4; ++l) {
    EXPECT_DOUBLE_EQ(k1[l], 1.5 * std::sqrt(p.lipschitz[l]));
    EXPECT_DOUBLE_EQ(k2[l], 1.1 * p.lipschitz[l]);
  }
  p.k1 = Vec4(7, 0, 0, 0);
  p.k2 = Vec4(0, 9, 0, 0);
  EXPECT_EQ(p.k1_used()[0], 7.0);
  EXPECT_EQ(p.k1_used()[1], 1.5 * std::sqrt(2000.0));
  EXPECT_EQ(p.k2_used()[1], 9.0);
  EXPECT_EQ(p.k2_used()[0], 1.1 * 500.0);
}

TEST(SuperTwisting, KeysAndTheirChecks) {
  const Scenario sc =
      scenario_of(paper_with("continuous", ", super_twisting: {lipschitz: [1000, 2000, 3000, 4000], k1: 50}"));
  const auto& p = sc.controllers[1].params_as<SuperTwistingParams>();
  EXPECT_EQ(p.lipschitz[3], 4000.0);
  EXPECT_EQ(p.k1_used()[2], 50.0);
  EXPECT_EQ(p.k2_used()[2], 1.1 * 3000.0);
  EXPECT_NE(error_of(paper_with("continuous", ", super_twisting: {lipschitz: 0}"))
                .find("controllers[1].super_twisting.lipschitz: must be > 0, got 0"),
            std::string::npos)
      << error_of(paper_with("continuous", ", super_twisting: {lipschitz: 0}"));
  EXPECT_NE(error_of(paper_with("continuous", ", smc: {k: 1}")).find("controllers[1].smc"), std::string::npos);
  // The resolved dump writes its keys and reads back to the same gains.
  const Scenario back = scenario_of(io::scenario_to_yaml_text(sc));
  EXPECT_EQ(back.controllers[1].params_as<SuperTwistingParams>().k1_used(), p.k1_used());
  EXPECT_NE(find_controller_type("super_twisting"), nullptr);
}

// After the reaching phase (v has to grow from 0 to -Upsilon(0), about 43 rad/s^2
// on joint 1, at k2 = 550 rad/s^3: ~0.1 s) the surface stays at zero: the error
// is an order of magnitude below the boundary-layer SMC's over the same window,
// and the integrator v is the uncertainty (upsilon_hat = -v), in both modes.
TEST(SuperTwisting, OnThePaperPlantTheIntegratorBecomesTheUncertainty) {
  for (const std::string mode : {"continuous", "sampled"}) {
    const ScenarioResult r = run_scenario(scenario_of(paper_with(mode, "")));
    ASSERT_EQ(r.runs.size(), 2u);
    for (const auto& run : r.runs)
      ASSERT_TRUE(run.result.ok()) << mode << " " << run.spec.name << ": " << run.result.reason;
    const auto& smc = r.runs[0].result.trajectory.samples;
    const auto& st = r.runs[1].result.trajectory.samples;
    for (int l = 0; l < 4; ++l) {
      double e_smc = 0, e_st = 0;
      std::vector<double> ups, hat;
      for (std::size_t i = 0; i < st.size(); ++i) {
        if (st[i].t < 0.2) continue;
        e_st = std::max(e_st, std::abs(st[i].q[l + 1] - st[i].qd[l + 1]));
        e_smc = std::max(e_smc, std::abs(smc[i].q[l + 1] - smc[i].qd[l + 1]));
        ups.push_back(st[i].upsilon[l + 1]);
        hat.push_back(st[i].upsilon_hat[l]);
      }
      EXPECT_LT(e_st, 2e-5) << mode << " joint " << l + 1;
      EXPECT_LT(e_st, 0.25 * e_smc) << mode << " joint " << l + 1;
      EXPECT_GT(correlation(ups, hat), 0.99) << mode << " joint " << l + 1;
    }
    // The reaching phase is what it costs: the largest error is early and larger than the SMC's.
    EXPECT_GT(r.runs[1].metrics.max_abs_error[0], r.runs[0].metrics.max_abs_error[0]) << mode;
  }
}

// The impact reset clears the integral of e and keeps v (the estimate of Upsilon).
TEST(SuperTwisting, ImpactClearsTheIntegralOnly) {
  const SuperTwistingController c(SuperTwistingParams{}, "st");
  std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8};
  c.reset_at_impact(x);
  EXPECT_EQ(x, (std::vector<double>{0, 0, 0, 0, 5, 6, 7, 8}));
}

namespace {

// The generalized algorithm's law, written out for one joint (header formula),
// against what the controller computes: u and dv/dt at a few surface values.
TEST(SuperTwisting, GeneralizedLawIsMorenoOsoriosWithLevantAtK3Zero) {
  const Scenario sc = scenario_of(paper_with("continuous", ", super_twisting: {k3: [0, 20, 20, 20]}"));
  EXPECT_NE(error_of(paper_with("continuous", ", super_twisting: {k3: -1}"))
                .find("controllers[1].super_twisting.k3: must be >= 0, got -1"),
            std::string::npos)
      << error_of(paper_with("continuous", ", super_twisting: {k3: -1}"));
  const auto& p = sc.controllers[1].params_as<SuperTwistingParams>();
  const SuperTwistingController c(p, "gst");
  const Model nominal(ModelParams::paper());
  GaitSample ref{};
  ref.q.setZero();
  ref.dq.setZero();
  ref.ddq.setZero();
  for (const double s : {-0.3, -1e-4, 0.0, 2e-6, 0.5}) {
    // de = s with e = 0 and int e = 0 gives the surface s on every joint.
    Vec5 q = Vec5::Zero(), dq = Vec5::Zero();
    dq.tail<4>().setConstant(s);
    std::vector<double> x{0, 0, 0, 0, 0.1, 0.2, 0.3, 0.4}, dx(8);
    const RelativeDynamics rd = relative_dynamics(nominal, q, dq);
    ControlContext ctx{};
    ctx.nominal = &rd;
    ctx.ref = &ref;
    ctx.q = &q;
    ctx.dq = &dq;
    ControlOutput out{};
    c.compute(ctx, x, out, dx);
    for (int l = 0; l < 4; ++l) {
      const double k1 = p.k1_used()[l], k2 = p.k2_used()[l], k3 = p.k3[l];
      const double sg = s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0), root = std::sqrt(std::abs(s)) * sg;
      const double phi1 = root + k3 * s;
      const double dphi1 = k3 == 0.0 ? 0.0 : 0.5 / std::max(std::sqrt(std::abs(s)), 1e-300) + k3;
      const double v = x[4 + static_cast<std::size_t>(l)];
      const double dv = k3 == 0.0 ? -k2 * sg : (s == 0.0 ? 0.0 : -2.0 * k2 * dphi1 * phi1);
      EXPECT_NEAR(out.s[l], s, 1e-15);
      EXPECT_NEAR(out.U[l + 1], -p.lambda1[l] * s - k1 * phi1 + v, 1e-9 * (1 + std::abs(k1 * phi1))) << s << " " << l;
      EXPECT_NEAR(dx[4 + static_cast<std::size_t>(l)], dv, 1e-9 * (1 + std::abs(dv))) << "s = " << s << " joint " << l;
    }
  }
}

// At 1 kHz on the paper's plant (docs/RESULTS.md §5) the generalized law at
// k3 = 20, L = 100 chatters at most a fifth of the paper's SMC with a lower RMS
// error over the step, and after the reaching phase its error is 10x below the
// SMC's; Levant's law alone (k3 = 0, L = 100) never reaches the surface.
TEST(SuperTwisting, GeneralizedLawAt1kHzChattersLessThanTheSmcAtLowerRmsError) {
  const ScenarioResult r =
      run_scenario(scenario_of("sim: {mode: sampled, dt_s: 0.001}\ncontrollers:\n  - {name: smc, kind: smc}\n"
                               "  - {name: gst, kind: super_twisting, super_twisting: {k3: 20, lipschitz: 100}}\n"
                               "  - {name: st, kind: super_twisting, super_twisting: {lipschitz: 100}}\n"));
  for (const auto& run : r.runs) ASSERT_TRUE(run.result.ok()) << run.spec.name << ": " << run.result.reason;
  const RunMetrics& smc = r.runs[0].metrics;
  const RunMetrics& gst = r.runs[1].metrics;
  EXPECT_LT(gst.chattering.maxCoeff(), 0.2 * smc.chattering.maxCoeff());
  EXPECT_LT(gst.rms_error.maxCoeff(), smc.rms_error.maxCoeff());
  EXPECT_GT(r.runs[2].metrics.max_abs_error.maxCoeff(), 10 * gst.max_abs_error.maxCoeff());
  const auto& a = r.runs[0].result.trajectory.samples;
  const auto& b = r.runs[1].result.trajectory.samples;
  double late_smc = 0, late_gst = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b[i].t >= 0.2)
      for (int l = 1; l < 5; ++l) {
        late_gst = std::max(late_gst, std::abs(b[i].q[l] - b[i].qd[l]));
        late_smc = std::max(late_smc, std::abs(a[i].q[l] - a[i].qd[l]));
      }
  EXPECT_LT(late_gst, 0.1 * late_smc);
}

}  // namespace
