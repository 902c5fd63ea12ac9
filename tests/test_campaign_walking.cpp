// Monte Carlo over walking (docs/MONTE_CARLO.md, "Walking campaigns"): a walking
// scenario with distributions is a campaign whose samples walk every controller
// on the same sampled robot; its samples.csv carries the walking metrics, its
// summary the success rate with Wilson's interval, and everything a campaign
// promises (thread-count independence, shards, --sample K, resume) holds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "biped/campaign/campaign.hpp"
#include "biped/scenario/walk_output.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::campaign;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;
using biped::test_support::slurp;

namespace {

const char* kWalkCampaign = R"(
name: walk_mc_test
campaign: {runs: 4, seed: 3}
uncertainty:
  base: paper
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
  length_factor: {normal: {mean: 1.1, std: 0.03}}
  torso_mass_amplitude: {uniform: [0, 0.4]}
gait: {kind: phase}
controllers: [{kind: ctc}, {kind: hybrid_smc}]
walk: {steps: 2, max_time_s: 5, post_impact_blend_tau: 0.4}
)";

std::vector<SampleRow> rows_of(const Campaign& c, unsigned threads) {
  std::vector<SampleRow> rows;
  RunOptions o;
  o.threads = threads;
  o.on_row = [&](const SampleRow& r) { rows.push_back(r); };
  (void)run_campaign(c, o);
  return rows;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(CampaignWalking, AWalkingFileWithDistributionsIsAWalkingCampaign) {
  const Campaign c = campaign_from_yaml(YAML::Load(kWalkCampaign), "w.yaml");
  EXPECT_TRUE(c.walking);
  EXPECT_EQ(c.metrics().kind, MetricSetKind::Walking);
  EXPECT_EQ(c.controllers, (std::vector<std::string>{"ctc", "hybrid_smc"}));
  // One distribution sets all five length factors (a vec5 given as one number).
  const std::vector<std::string> paths = value_paths(c);
  EXPECT_NE(std::find(paths.begin(), paths.end(), "uncertainty.length_factor"), paths.end());
  std::vector<SampledValue> values;
  const WalkScenario s1 = sample_walk_scenario(c, 1, &values);
  for (int i = 1; i < 5; ++i) EXPECT_EQ(s1.uncertainty.length_factor[i], s1.uncertainty.length_factor[0]);
  EXPECT_NE(s1.uncertainty.mass_factor[0], sample_walk_scenario(c, 2).uncertainty.mass_factor[0]);
  EXPECT_THROW((void)sample_scenario(c, 0), std::logic_error);
}

// Each row is what run_walk gives on that sample's robot, bit for bit, and the
// rows do not depend on the thread count.
TEST(CampaignWalking, RowsAreTheWalksOfEachSampleOnAnyThreadCount) {
  const Campaign c = campaign_from_yaml(YAML::Load(kWalkCampaign), "w.yaml");
  const auto r1 = rows_of(c, 1), r2 = rows_of(c, 2);
  ASSERT_EQ(r1.size(), 4u);
  const auto& set = c.metrics();
  EXPECT_EQ(samples_csv(value_paths(c), c.controllers, r1, set), samples_csv(value_paths(c), c.controllers, r2, set));
  for (const SampleRow& row : r1) {
    WalkScenario sc = sample_walk_scenario(c, row.index);
    for (std::size_t k = 0; k < c.controllers.size(); ++k) {
      const WalkResult w = run_walk(sc, k).result;
      const ControllerRow& cr = row.controllers[k];
      ASSERT_EQ(cr.metrics.size(), set.size());
      EXPECT_EQ(cr.status, to_string(w.status));
      EXPECT_TRUE(same_bits(cr.metrics[0], static_cast<double>(w.steps.size())));
      EXPECT_TRUE(same_bits(cr.metrics[2], w.mean_speed_mps()));
      EXPECT_TRUE(same_bits(cr.metrics[3], w.contact().min_normal_force_N));
      EXPECT_EQ(cr.contact_valid, w.contact().valid);
    }
  }
  // The in-memory statistics equal those of the file, and the file says its metric set.
  const fs::path d = fresh_test_dir("walk-mc-stats");
  std::ofstream(d / "samples.csv") << samples_csv(value_paths(c), c.controllers, r1, set);
  EXPECT_EQ(summary_statistics_csv(d / "samples.csv").dump(), summary_statistics(c.controllers, r1, set).dump());
  EXPECT_EQ(read_samples_csv(d / "samples.csv").metrics, &set);
  fs::remove_all(d);
}

TEST(CampaignWalking, WilsonIntervalMatchesTheClosedForm) {
  // 0 of n: [0, z^2 / (n + z^2)]; n of n: [n / (n + z^2), 1].
  const double z2 = 1.959963984540054 * 1.959963984540054;
  EXPECT_NEAR(wilson_interval_95(0, 20).first, 0.0, 1e-15);
  EXPECT_NEAR(wilson_interval_95(0, 20).second, z2 / (20 + z2), 1e-12);
  EXPECT_NEAR(wilson_interval_95(20, 20).first, 20 / (20 + z2), 1e-12);
  EXPECT_NEAR(wilson_interval_95(20, 20).second, 1.0, 1e-15);
  // 37 of 40: p = 0.925, centre (p + z^2/80) / (1 + z^2/40), half-width from the formula.
  const auto [lo, hi] = wilson_interval_95(37, 40);
  EXPECT_NEAR(lo, 0.80136, 5e-5);
  EXPECT_NEAR(hi, 0.97416, 5e-5);
  EXPECT_EQ(wilson_interval_95(0, 0), (std::pair<double, double>{0.0, 1.0}));
}

// The CLI end to end: the summary's success rate and interval, --sample K
// reproducing row K, and a shard merge equal to the whole.
TEST(CampaignWalking, CliSummarySampleAndMerge) {
  const fs::path d = fresh_test_dir("walk-mc-cli");
  const fs::path f = d / "w.yaml";
  std::ofstream(f) << kWalkCampaign;
  const auto all = run_cli({"mc", f.string(), "--threads", "2", "--no-plots", "--out", (d / "all").string()});
  ASSERT_TRUE(all.code == 0 || all.code == 1) << all.err;
  EXPECT_NE(all.out.find("success (completed, contact valid): "), std::string::npos) << all.out;
  const auto s = nlohmann::json::parse(slurp(d / "all" / "summary.json"));
  EXPECT_EQ(s["statistics"]["metric_set"], "walking");
  for (const char* name : {"ctc", "hybrid_smc"}) {
    const auto& e = s["statistics"]["controllers"][name];
    ASSERT_TRUE(e["success"]["wilson95"].is_array()) << e.dump();
    const double p = e["success"]["fraction"].get<double>();
    EXPECT_LE(e["success"]["wilson95"][0].get<double>(), p);
    EXPECT_GE(e["success"]["wilson95"][1].get<double>(), p);
    EXPECT_TRUE(e["metrics"].contains("mean_speed_mps"));
    EXPECT_TRUE(e["metrics"]["min_normal_force_N"].contains("p5"));
  }
  ASSERT_LE(
      run_cli({"mc", f.string(), "--threads", "1", "--no-plots", "--shard", "0/2", "--out", (d / "a").string()}).code,
      1);
  ASSERT_LE(
      run_cli({"mc", f.string(), "--threads", "1", "--no-plots", "--shard", "1/2", "--out", (d / "b").string()}).code,
      1);
  ASSERT_EQ(
      run_cli({"mc-merge", (d / "a").string(), (d / "b").string(), "--no-plots", "--out", (d / "m").string()}).code, 0);
  EXPECT_EQ(slurp(d / "all" / "samples.csv"), slurp(d / "m" / "samples.csv"));
  // Sample 2 as a normal walk of each controller: its steps match row 2.
  const auto k = run_cli({"mc", f.string(), "--sample", "2", "--out", (d / "k").string()});
  ASSERT_LE(k.code, 1) << k.err;
  const SamplesTable t = read_samples_csv(d / "all" / "samples.csv");
  for (std::size_t ci = 0; ci < t.controllers.size(); ++ci) {
    const auto j = nlohmann::json::parse(slurp(d / "k" / t.controllers[ci] / "summary.json"));
    EXPECT_EQ(j["status"].get<std::string>(), t.rows[2].controllers[ci].status);
    EXPECT_TRUE(same_bits(j["mean_speed_mps"].get<double>(), t.rows[2].controllers[ci].metrics[2]));
  }
  EXPECT_TRUE(fs::exists(d / "k" / "steps_by_controller.png")) << "the walks' comparison figure";
  // --no-plots draws nothing (it ran gnuplot and wrote the comparison figure).
  const auto quiet = run_cli({"mc", f.string(), "--sample", "2", "--no-plots", "--out", (d / "q").string()});
  ASSERT_LE(quiet.code, 1) << quiet.err;
  for (const auto& e : fs::recursive_directory_iterator(d / "q"))
    for (const char* ext : {".png", ".svg", ".gp", ".gif"}) EXPECT_NE(e.path().extension(), ext) << e.path();
  fs::remove_all(d);
}

// The shipped walking campaign loads, and its sample 0 is the paper's walk made uncertain.
TEST(CampaignWalking, ShippedWalkMcLoads) {
  const Campaign c = load_campaign_file(fs::path(BIPED_SOURCE_DIR) / "scenarios/walk_mc.yaml");
  EXPECT_TRUE(c.walking);
  EXPECT_EQ(c.controllers, (std::vector<std::string>{"ctc", "smc", "hybrid_smc"}));
  const WalkScenario s0 = sample_walk_scenario(c, 0);
  EXPECT_EQ(s0.walk.max_steps, 20);
  EXPECT_EQ(s0.walk.post_impact_blend_tau, 0.4);
}

// A walking campaign's sweep (campaign.hpp, Sweep): sample i is robot i / V at value
// i % V, so each value walks the same robots (their draws and their terrain) as the
// campaign without the sweep whose file holds that value; the rows are identical on
// any thread count, and summary.json's sweep has every value's success rate.
TEST(CampaignWalking, ASweepWalksTheSameRobotsAtEveryValue) {
  const char* kTerrain = R"(
name: walk_sweep_test
campaign: {runs: 3, seed: 5, sweep: {key: environment.terrain.height_std_m, values: [0.002, 0.02]}}
uncertainty:
  base: none
  mass_factor: [{uniform: [0.9, 1.1]}, 1, 1, 1, 1]
gait: {kind: phase, hip_height_m: 0.58, clearance_m: 0.08}
controllers: [{kind: hybrid_smc}]
walk: {steps: 3, max_time_s: 5, post_impact_blend_tau: 0.4}
environment: {terrain: {height_std_m: 0.01, seed: 2}}
)";
  const Campaign c = campaign_from_yaml(YAML::Load(kTerrain), "s.yaml");
  ASSERT_TRUE(c.walking);
  ASSERT_EQ(sample_count(c, c.runs), 6u);
  ASSERT_EQ(value_paths(c).front(), "environment.terrain.height_std_m");
  const auto r1 = rows_of(c, 1), r2 = rows_of(c, 2);
  ASSERT_EQ(r1.size(), 6u);
  const auto& set = c.metrics();
  EXPECT_EQ(samples_csv(value_paths(c), c.controllers, r1, set), samples_csv(value_paths(c), c.controllers, r2, set));
  for (std::size_t v = 0; v < 2; ++v) {
    // The campaign without the sweep, its file holding value v.
    YAML::Node plain = YAML::Load(kTerrain);
    plain["campaign"].remove("sweep");
    plain["environment"]["terrain"]["height_std_m"] = c.sweep.values[v];
    const Campaign cp = campaign_from_yaml(plain, "p.yaml");
    for (std::uint64_t k = 0; k < c.runs; ++k) {
      const WalkScenario a = sample_walk_scenario(c, k * 2 + v), b = sample_walk_scenario(cp, k);
      EXPECT_EQ(a.walk.environment.terrain_seed, b.walk.environment.terrain_seed) << k;
      EXPECT_EQ(a.walk.environment.terrain_height_std_m, c.sweep.values[v]);
      EXPECT_TRUE(same_bits(a.uncertainty.mass_factor[0], b.uncertainty.mass_factor[0])) << k;
      const WalkResult wa = run_walk(a, 0).result, wb = run_walk(b, 0).result;
      EXPECT_EQ(wa.steps.size(), wb.steps.size());
      EXPECT_TRUE(same_bits(wa.end_time_s, wb.end_time_s)) << k << " " << v;
    }
  }
  // The rougher ground: the robots' terrains differ from each other, each the same at both values.
  EXPECT_NE(sample_walk_scenario(c, 0).walk.environment.terrain_seed,
            sample_walk_scenario(c, 2).walk.environment.terrain_seed);
  EXPECT_EQ(sample_walk_scenario(c, 0).walk.environment.terrain_seed,
            sample_walk_scenario(c, 1).walk.environment.terrain_seed);
  const fs::path d = fresh_test_dir("walk-sweep-stats");
  std::ofstream(d / "samples.csv") << samples_csv(value_paths(c), c.controllers, r1, set);
  const auto sw = sweep_statistics_csv(d / "samples.csv", c.sweep);
  ASSERT_EQ(sw["controllers"]["hybrid_smc"]["per_value"].size(), 2u);
  EXPECT_EQ(sw["controllers"]["hybrid_smc"]["per_value"][0]["runs"].get<int>(), 3);
  fs::remove_all(d);
}
