// Several starts of one gait design (design/multistart.hpp, `starts:`): the
// starts drawn as specified and the same for the same seed, the best chosen by
// the stated rule (lowest converged cost, ties within 1e-8 keep the earlier,
// none converged: start 0), and `biped design` writing every start and the best
// into summary.json; refused beside a sweep.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "biped/design/multistart.hpp"
#include "cli_support.hpp"

namespace biped {
namespace {

TEST(DesignStarts, StartKIsDrawnWithinTheSpreadsAndTheSameForTheSameSeed) {
  DesignSpec spec;
  DesignStarts st;
  st.count = 20;
  st.seed = 7;
  EXPECT_EQ(design_start(spec, st, 0).torso_angle_rad, spec.start.torso_angle_rad);
  EXPECT_EQ(design_start(spec, st, 0).hip_height_m, spec.start.hip_height_m);
  double lo = 1e9, hi = -1e9;
  for (int k = 1; k <= st.count; ++k) {
    const PhaseGaitParams a = design_start(spec, st, k), b = design_start(spec, st, k);
    EXPECT_EQ(a.torso_angle_rad, b.torso_angle_rad);
    EXPECT_EQ(a.hip_height_m, b.hip_height_m);
    EXPECT_LE(std::abs(a.torso_angle_rad - spec.start.torso_angle_rad), st.torso_angle_spread_rad);
    EXPECT_LE(std::abs(a.hip_height_m - spec.start.hip_height_m), st.hip_height_spread_m);
    EXPECT_EQ(a.clearance_m, spec.start.clearance_m);
    lo = std::min(lo, a.torso_angle_rad - spec.start.torso_angle_rad);
    hi = std::max(hi, a.torso_angle_rad - spec.start.torso_angle_rad);
  }
  EXPECT_LT(lo, -0.5 * st.torso_angle_spread_rad);  // the draws fill the interval
  EXPECT_GT(hi, 0.5 * st.torso_angle_spread_rad);
  DesignStarts other = st;
  other.seed = 8;
  EXPECT_NE(design_start(spec, other, 1).torso_angle_rad, design_start(spec, st, 1).torso_angle_rad);
}

StartOutcome outcome(bool converged, double cost) {
  StartOutcome o;
  o.solved = true;
  o.result.converged = converged;
  o.result.summary.cost = cost;
  return o;
}

TEST(DesignStarts, TheBestIsTheLowestConvergedCostTiesKeepTheEarlierStart) {
  EXPECT_EQ(best_start({outcome(true, 5), outcome(false, 1), outcome(true, 3)}), 2u);
  EXPECT_EQ(best_start({outcome(true, 5), outcome(true, 5 * (1 - 1e-10)), outcome(true, 6)}), 0u);
  EXPECT_EQ(best_start({outcome(false, 5), outcome(false, 1)}), 0u);
  StartOutcome refused;
  refused.problem = "legs";
  EXPECT_EQ(best_start({outcome(false, 9), refused, outcome(true, 8)}), 2u);
}

namespace fs = std::filesystem;
using test_support::fresh_test_dir;
using test_support::run_cli;
using test_support::slurp;
using test_support::write_text;

TEST(CliDesignStarts, EveryStartAndTheBestAreInTheSummaryAndASweepRefusesThem) {
  const fs::path d = fresh_test_dir("design-starts");
  const std::string base = slurp(fs::path(BIPED_SOURCE_DIR) / "scenarios/design_paper.yaml");
  write_text(d / "s.yaml", base + "starts: {count: 2, seed: 3, torso_angle_spread_rad: 0.1, hip_height_spread_m: 0}\n");
  const auto r = run_cli({"design", (d / "s.yaml").string(), "--out", (d / "o").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 starts (design.start and 2 drawn, seed 3)"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(d / "o" / "summary.json"));
  const auto& st = j["starts"];
  ASSERT_EQ(st["per_start"].size(), 3u);
  const auto best = st["best"].get<std::size_t>();
  EXPECT_EQ(st["per_start"][best]["cost"], j["orbit"]["cost"]);
  for (const auto& e : st["per_start"]) {
    ASSERT_TRUE(e["solved"].get<bool>());
    EXPECT_GE(e["cost"].get<double>(), j["orbit"]["cost"].get<double>() * (1 - 1e-8));
  }
  EXPECT_EQ(st["per_start"][0]["torso_angle_rad"].get<double>(), -0.07);
  // Without starts: no block.
  ASSERT_EQ(run_cli({"design", (fs::path(BIPED_SOURCE_DIR) / "scenarios/design_paper.yaml").string(), "--out",
                     (d / "one").string()})
                .code,
            0);
  EXPECT_FALSE(nlohmann::json::parse(slurp(d / "one" / "summary.json")).contains("starts"));
  write_text(d / "sw.yaml", base + "starts: {count: 2}\nsweep: {key: step_length_m, values: [0.3, 0.32]}\n");
  const auto bad = run_cli({"design", (d / "sw.yaml").string(), "--out", (d / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("starts.count: several starts apply to one design, not a sweep"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(d / "bad"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace biped
