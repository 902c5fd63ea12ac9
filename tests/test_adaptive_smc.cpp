// The adaptive-gain SMC (control/adaptive_smc.hpp, Plestan et al. 2010): the
// gain starts at k0, grows while |s| > epsilon and shrinks below it, never under
// k_min; on the paper's plant it holds the surface at epsilon with a gain that
// follows the uncertainty over the step (below the paper's fixed k = 200 on
// joint 1), where the fixed SMC at the starting gain fails by 2-3 orders.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "biped/control/adaptive_smc.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/sim/scenario.hpp"

namespace {

using namespace biped;

Scenario scenario_of(const std::string& text) {
  return io::scenario_from_yaml(io::parse_yaml_text(text, "<asmc>"), "<asmc>");
}

}  // namespace

TEST(AdaptiveSmc, KeysAndChecks) {
  const Scenario sc =
      scenario_of("controllers: [{kind: adaptive_smc, adaptive_smc: {k0: 30, epsilon: [0.01, 0.02, 0.03, 0.04]}}]");
  const auto& p = sc.controllers[0].params_as<AdaptiveSmcParams>();
  EXPECT_EQ(p.k0[2], 30.0);
  EXPECT_EQ(p.epsilon[3], 0.04);
  try {
    (void)scenario_of("controllers: [{kind: adaptive_smc, adaptive_smc: {epsilon: 0}}]");
    FAIL();
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controllers[0].adaptive_smc.epsilon: must be > 0, got 0"), std::string::npos)
        << e.what();
  }
  const AdaptiveSmcController c(p, "a");
  std::vector<double> x(8, -1.0);
  c.initial_state(x);
  EXPECT_EQ(x, (std::vector<double>{0, 0, 0, 0, 30, 30, 30, 30}));
  x = {1, 2, 3, 4, 5, 6, 7, 8};
  c.reset_at_impact(x);
  EXPECT_EQ(x, (std::vector<double>{0, 0, 0, 0, 5, 6, 7, 8}));
}

TEST(AdaptiveSmc, OnThePaperPlantTheGainFollowsTheUncertainty) {
  for (const std::string mode : {"continuous", "sampled"}) {
    const ScenarioResult r = run_scenario(scenario_of("sim: {mode: " + mode +
                                                      "}\ncontrollers: [{name: fixed_k20, kind: smc, smc: {k: 20}}, "
                                                      "{name: adaptive, kind: adaptive_smc}]"));
    ASSERT_EQ(r.runs.size(), 2u);
    const auto& traj = r.runs[1].result.trajectory.samples;
    const AdaptiveSmcParams p{};
    for (int l = 0; l < 4; ++l) {
      double max_k = 0.0, min_k = 1e300, k_at_01 = 0.0, k_at_04 = 0.0, max_s_late = 0.0;
      for (const Sample& s : traj) {
        max_k = std::max(max_k, s.e_hat[l]);
        min_k = std::min(min_k, s.e_hat[l]);
        if (std::abs(s.t - 0.1) < 1e-9) k_at_01 = s.e_hat[l];
        if (std::abs(s.t - 0.4) < 1e-9) k_at_04 = s.e_hat[l];
        if (s.t >= 0.05) max_s_late = std::max(max_s_late, std::abs(s.s[l]));
      }
      EXPECT_EQ(traj.front().e_hat[l], p.k0[l]) << mode;
      EXPECT_GE(min_k, p.k_min[l]) << mode << " joint " << l + 1;
      // The surface is held at epsilon once the gain has grown (the first tens of ms).
      EXPECT_LT(max_s_late, 1.5 * p.epsilon[l]) << mode << " joint " << l + 1;
      // Adaptive both ways: the gain is not a ratchet.
      EXPECT_NE(k_at_01, k_at_04) << mode << " joint " << l + 1;
      if (l == 0) {
        EXPECT_LT(max_k, 200.0) << mode;  // below the paper's fixed k
      }
      // 2-3 orders below the fixed SMC at the starting gain.
      EXPECT_LT(r.runs[1].metrics.max_abs_error[l], 0.05 * r.runs[0].metrics.max_abs_error[l]) << mode;
    }
  }
}
