// `biped compare`: every controller of the given scenarios under the same
// metrics, as benchmark.md / benchmark.json / figures; the numbers are the
// runs' own (summary.json of `biped run`, `biped walk` and `biped mc` on the
// same file and seed), and a bad combination is named before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;
using biped::test_support::slurp;

TEST(CliCompare, TableJsonAndFigureAgreeWithTheRuns) {
  const fs::path dir = fresh_test_dir("compare");
  const std::string paper = std::string(BIPED_SOURCE_DIR) + "/scenarios/paper.yaml";
  const std::string sampled = std::string(BIPED_SOURCE_DIR) + "/scenarios/sampled.yaml";
  const auto r = run_cli({"compare", paper, sampled, "--out", (dir / "cmp").string()});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(slurp(dir / "cmp" / "benchmark.json"));
  ASSERT_EQ(j["rows"].size(), 6u);
  EXPECT_TRUE(fs::exists(dir / "cmp" / "error_vs_chattering.png"));
  const std::string md = slurp(dir / "cmp" / "benchmark.md");
  EXPECT_NE(md.find("| paper | smc | continuous | completed | 7.491e-05 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| sampled | smc | sampled | completed | 7.471e-05 |"), std::string::npos) << md;
  // The same numbers as biped run's summary.json.
  ASSERT_EQ(run_cli({"run", paper, "--no-plots", "--out", (dir / "run").string()}).code, 0);
  const auto s = nlohmann::json::parse(slurp(dir / "run" / "summary.json"));
  for (const auto& row : j["rows"]) {
    if (row["scenario"] != "paper") continue;
    const auto& c = s["controllers"][row["controller"].get<std::string>()];
    double worst = 0;
    for (const auto& e : c["max_abs_error"]) worst = std::max(worst, e.get<double>());
    EXPECT_EQ(row["max_abs_error_rad"].get<double>(), worst);
    EXPECT_EQ(row["ise_rad2s"].get<double>(), c["ise_rad2s"].get<double>());
    EXPECT_EQ(row["energy_J"].get<double>(), c["energy_J"].get<double>());
    EXPECT_EQ(row["contact_valid"].get<bool>(), c["contact"]["valid"].get<bool>());
  }
  fs::remove_all(dir);
}

namespace {
// scenarios/walk_uncertain.yaml cut to 3 steps, with classical SMC beside the hybrid WNN-SMC.
std::string short_two_controller_walk() {
  std::string y = slurp(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_uncertain.yaml");
  const auto at = y.find("  steps: 50");
  EXPECT_NE(at, std::string::npos);
  y.replace(at, 11, "  steps: 3");
  const auto c = y.find("controllers:\n");
  y.insert(c + 13, "  - name: smc\n    kind: smc\n    smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}\n");
  return y;
}
}  // namespace

TEST(CliCompare, WalkingRowsAreTheWalksOwnSummary) {
  const fs::path dir = fresh_test_dir("compare_walk");
  const fs::path walk = dir / "walk3.yaml";
  std::ofstream(walk) << short_two_controller_walk();
  const auto r = run_cli({"compare", walk.string(), "--out", (dir / "cmp").string()});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(slurp(dir / "cmp" / "benchmark.json"));
  EXPECT_TRUE(j["rows"].empty());
  ASSERT_EQ(j["walking_rows"].size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "cmp" / "error_vs_chattering.png"));
  const std::string md = slurp(dir / "cmp" / "benchmark.md");
  EXPECT_NE(md.find("## Walking"), std::string::npos) << md;
  EXPECT_NE(md.find("| walk_uncertain | smc | paper | completed | 3 / 3 |"), std::string::npos) << md;
  // biped walk on the same file: DIR/<controller>/summary.json each.
  ASSERT_EQ(run_cli({"walk", walk.string(), "--quiet", "--out", (dir / "walk").string()}).code, 0);
  for (const auto& row : j["walking_rows"]) {
    const std::string name = row["controller"];
    const auto s = nlohmann::json::parse(slurp(dir / "walk" / name / "summary.json"));
    EXPECT_EQ(row["status"], s["status"]) << name;
    EXPECT_EQ(row["steps"], s["steps"]) << name;
    EXPECT_EQ(row["steps_requested"], 3) << name;
    for (const char* k : {"distance_m", "mean_speed_mps", "end_time_s", "max_abs_y_late_rad"})
      EXPECT_EQ(row[k].get<double>(), s[k].get<double>()) << name << " " << k;
    for (const char* k : {"min_normal_force_N", "max_friction_ratio"})
      EXPECT_EQ(row[k].get<double>(), s["contact"][k].get<double>()) << name << " " << k;
    EXPECT_EQ(row["contact_valid"], s["contact"]["contact_valid"]) << name;
    EXPECT_EQ(row["max_energy_lost_J"].get<double>(), s["impacts"]["max_energy_lost_J"].get<double>()) << name;
    // The trajectory columns are defined and positive (the torque moves, the output error is not zero).
    for (const char* k : {"max_abs_y_rad", "rms_y_rad", "peak_torque_Nm", "chattering_Nm", "energy_J"})
      EXPECT_GT(row[k].get<double>(), 0.0) << name << " " << k;
    EXPECT_GE(row["max_abs_y_rad"].get<double>(), row["max_abs_y_late_rad"].get<double>()) << name;
  }
  fs::remove_all(dir);
}

TEST(CliCompare, CampaignRowsAreTheCampaignsOwnStatistics) {
  const fs::path dir = fresh_test_dir("compare_mc");
  const std::string mc = std::string(BIPED_SOURCE_DIR) + "/scenarios/paper_mc.yaml";
  const std::string paper = std::string(BIPED_SOURCE_DIR) + "/scenarios/paper.yaml";
  const auto r =
      run_cli({"compare", paper, mc, "--runs", "3", "--seed", "7", "--threads", "2", "--out", (dir / "cmp").string()});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(slurp(dir / "cmp" / "benchmark.json"));
  EXPECT_EQ(j["rows"].size(), 3u);
  ASSERT_EQ(j["campaign_rows"].size(), 3u);
  for (const char* f :
       {"error_vs_chattering.png", "campaign_success.png", "paper_mc_mc/samples.csv", "paper_mc_mc/summary.json"})
    EXPECT_TRUE(fs::exists(dir / "cmp" / f)) << f;
  const std::string md = slurp(dir / "cmp" / "benchmark.md");
  EXPECT_NE(md.find("## Single step"), std::string::npos) << md;
  EXPECT_NE(md.find("| paper_mc | smc | 3 (7) | 3 | 3 | 100.0 % | [43.9 %, 100.0 %] |"), std::string::npos) << md;
  // biped mc with the same runs and seed (one thread: the statistics do not depend on it).
  ASSERT_EQ(
      run_cli({"mc", mc, "--runs", "3", "--seed", "7", "--threads", "1", "--no-plots", "--out", (dir / "mc").string()})
          .code,
      0);
  const auto s = nlohmann::json::parse(slurp(dir / "mc" / "summary.json"));
  EXPECT_EQ(slurp(dir / "mc" / "samples.csv"), slurp(dir / "cmp" / "paper_mc_mc" / "samples.csv"));
  for (const auto& row : j["campaign_rows"]) {
    const std::string name = row["controller"];
    const auto& c = s["statistics"]["controllers"][name];
    EXPECT_EQ(row["runs"], 3) << name;
    EXPECT_EQ(row["seed"], 7) << name;
    EXPECT_EQ(row["completed"], c["completed"]) << name;
    EXPECT_EQ(row["success"]["count"], c["success"]["count"]) << name;
    EXPECT_EQ(row["success"]["fraction"], c["success"]["fraction"]) << name;
    EXPECT_EQ(row["success"]["wilson95"], c["success"]["wilson95"]) << name;
    EXPECT_EQ(row["metrics"], c["metrics"]) << name;  // every statistic of every metric, to the bit
    const auto& e1 = row["metrics"]["max_abs_error[0]"];
    EXPECT_LE(e1["p50"].get<double>(), e1["max"].get<double>()) << name;
    EXPECT_LE(e1["min"].get<double>(), e1["p50"].get<double>()) << name;
  }
  fs::remove_all(dir);
}

TEST(CliCompare, BadCombinationsAreNamed) {
  const fs::path dir = fresh_test_dir("compare_bad");
  const std::string paper = std::string(BIPED_SOURCE_DIR) + "/scenarios/paper.yaml";
  const std::string walk = std::string(BIPED_SOURCE_DIR) + "/scenarios/walk.yaml";
  // --runs without a campaign: the files are named, nothing runs or is written.
  auto bad = run_cli({"compare", paper, walk, "--runs", "5", "--out", (dir / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--runs"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("walk.yaml"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  // Two files of the same name: both named.
  fs::create_directories(dir);
  fs::copy_file(paper, dir / "again.yaml");
  bad = run_cli({"compare", paper, (dir / "again.yaml").string(), "--out", (dir / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("again.yaml"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("scenarios/paper.yaml"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  // A bad --runs for a campaign, and a broken walking file: named.
  bad = run_cli({"compare", std::string(BIPED_SOURCE_DIR) + "/scenarios/paper_mc.yaml", "--runs", "0", "--out",
                 (dir / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--runs"), std::string::npos) << bad.err;
  std::ofstream(dir / "broken_walk.yaml") << "name: w\nwalk: {steps: 0}\n";
  bad = run_cli({"compare", (dir / "broken_walk.yaml").string(), "--out", (dir / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("broken_walk.yaml"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  fs::remove_all(dir);
}

// A controller whose run goes non-finite in its first step has no metrics to
// compare: its row says when it ended and why, with "—" (null) where a completed
// run has numbers, and it is no point of the error-vs-chattering figure (it once
// showed max error 0, chattering 0, contact valid and swing foot clear).
TEST(CliCompare, ARunThatFailedHasNoMetricsInTheTable) {
  const fs::path dir = fresh_test_dir("compare_failed");
  std::ofstream(dir / "blowup.yaml") << "name: blowup\nsim: {duration_s: 0.05}\ncontrollers:\n"
                                        "  - {name: ctc, kind: ctc}\n"
                                        "  - {name: st, kind: super_twisting, super_twisting: {k1: 1e300}}\n";
  const auto r = run_cli({"compare", (dir / "blowup.yaml").string(), "--out", (dir / "cmp").string(), "--no-plots"});
  EXPECT_EQ(r.code, 1) << r.err << r.out;  // a run failed
  const std::string md = slurp(dir / "cmp" / "benchmark.md");
  EXPECT_NE(md.find("| blowup | st | continuous | non_finite at t = "), std::string::npos) << md;
  EXPECT_NE(md.find("| — | — | — | — | — | — | — | — | — | — |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| blowup | ctc | continuous | completed | "), std::string::npos) << md;
  const auto j = nlohmann::json::parse(slurp(dir / "cmp" / "benchmark.json"));
  ASSERT_EQ(j["rows"].size(), 2u);
  const auto& st = j["rows"][1];
  EXPECT_EQ(st["status"], "non_finite");
  EXPECT_FALSE(st["reason"].get<std::string>().empty());
  for (const char* k :
       {"max_abs_error_rad", "chattering_Nm", "peak_torque_Nm", "energy_J", "contact_valid", "swing_foot_clear"})
    EXPECT_TRUE(st[k].is_null()) << k << " = " << st[k];
  EXPECT_TRUE(j["rows"][0]["max_abs_error_rad"].is_number());
  fs::remove_all(dir);
}
