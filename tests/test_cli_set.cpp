// `--set path=value` on the commands that read a campaign, a tune or design file or
// several files (`biped mc`, `biped tune`, `biped design`, `biped compare`), as
// `biped run` has it: a campaign with --set is
// the campaign of the edited file, row for row; the overrides are recorded
// (summary.json, resume.json, benchmark.json), a resume applies them again and
// refuses new ones, mc-merge refuses shards of different overrides, and a bad
// override is named with exit 2 before anything is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;
using biped::test_support::slurp;
using biped::test_support::write_text;

namespace {

const std::string kHead =
    "name: c\ncampaign: {runs: 8, seed: 3}\nuncertainty:\n  mass_factor: [{uniform: [1.5, "
    "2.5]}, 2, 1, 2, 2]\n  torso_mass_amplitude: {uniform: [0, 0.4]}\n";
const std::string kCampaign = kHead + "sim: {duration_s: 0.05}\ncontrollers: [{kind: ctc}, {kind: smc}]\n";
// The same file with the two values --set gives below.
const std::string kEdited =
    "name: c\ncampaign: {runs: 8, seed: 3}\nuncertainty:\n  mass_factor: [{uniform: [1.5, "
    "2.5]}, 2, 1, 2, 2]\n  torso_mass_amplitude: 0.1\n"
    "sim: {duration_s: 0.03}\ncontrollers: [{kind: ctc}, {kind: smc}]\n";
const std::vector<std::string> kSets = {"--set", "sim.duration_s=0.03", "--set",
                                        "uncertainty.torso_mass_amplitude=0.1"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(CliSet, AMonteCarloCampaignWithSetIsTheEditedFilesCampaign) {
  const fs::path d = fresh_test_dir("cli-set");
  write_text(d / "c.yaml", kCampaign);
  write_text(d / "e.yaml", kEdited);
  const auto r = run_cli(with({"mc", (d / "c.yaml").string(), "--no-plots", "--out", (d / "s").string()}, kSets));
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_cli({"mc", (d / "e.yaml").string(), "--no-plots", "--out", (d / "e").string()}).code, 0);
  EXPECT_EQ(slurp(d / "s" / "samples.csv"), slurp(d / "e" / "samples.csv"));
  const auto j = nlohmann::json::parse(slurp(d / "s" / "summary.json"));
  EXPECT_EQ(j["campaign"]["overrides"],
            nlohmann::json::array({"sim.duration_s=0.03", "uncertainty.torso_mass_amplitude=0.1"}));
  EXPECT_FALSE(nlohmann::json::parse(slurp(d / "e" / "summary.json"))["campaign"].contains("overrides"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "s" / "resume.json"))["overrides"], j["campaign"]["overrides"]);
  // --sample K reruns sample K of the campaign with its overrides.
  const auto k = run_cli(with({"mc", (d / "c.yaml").string(), "--sample", "2", "--out", (d / "k").string()}, kSets));
  ASSERT_EQ(k.code == 0 || k.code == 1, true) << k.err;
  const auto ke = run_cli({"mc", (d / "e.yaml").string(), "--sample", "2", "--out", (d / "ke").string()});
  ASSERT_TRUE(fs::exists(d / "k" / "ctc.csv"));
  EXPECT_EQ(slurp(d / "k" / "ctc.csv"), slurp(d / "ke" / "ctc.csv"));
  EXPECT_EQ(slurp(d / "k" / "scenario.resolved.yaml"), slurp(d / "ke" / "scenario.resolved.yaml"));
  fs::remove_all(d);
}

TEST(CliSet, AResumeAppliesTheOverridesAgainAndRefusesNewOnes) {
  const fs::path d = fresh_test_dir("cli-set");
  write_text(d / "c.yaml", kCampaign);
  const std::string f = (d / "c.yaml").string();
  ASSERT_EQ(run_cli(with({"mc", f, "--no-plots", "--out", (d / "full").string()}, kSets)).code, 0);
  ASSERT_EQ(run_cli(with({"mc", f, "--no-plots", "--out", (d / "cut").string()}, kSets)).code, 0);
  biped::test_support::simulate_hard_stop(d / "cut", 3);  // 3 rows and a cut fourth
  const auto bad = run_cli({"mc", "--resume", (d / "cut").string(), "--set", "sim.duration_s=0.04"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--resume: --set cannot be given"), std::string::npos) << bad.err;
  const auto r = run_cli({"mc", "--resume", (d / "cut").string(), "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(d / "full" / "samples.csv"), slurp(d / "cut" / "samples.csv"));
  fs::remove_all(d);
}

TEST(CliSet, MergeRefusesShardsOfDifferentOverrides) {
  const fs::path d = fresh_test_dir("cli-set");
  write_text(d / "c.yaml", kCampaign);
  const std::string f = (d / "c.yaml").string();
  ASSERT_EQ(run_cli(with({"mc", f, "--no-plots", "--shard", "0/2", "--out", (d / "a").string()}, kSets)).code, 0);
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--shard", "1/2", "--out", (d / "b").string()}).code, 0);
  const auto m =
      run_cli({"mc-merge", "--no-plots", "--out", (d / "m").string(), (d / "a").string(), (d / "b").string()});
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("campaign.overrides (--set)"), std::string::npos) << m.err;
  // The same overrides on both shards merge to the whole campaign.
  ASSERT_EQ(run_cli(with({"mc", f, "--no-plots", "--shard", "1/2", "--out", (d / "b2").string()}, kSets)).code, 0);
  ASSERT_EQ(
      run_cli({"mc-merge", "--no-plots", "--out", (d / "m2").string(), (d / "a").string(), (d / "b2").string()}).code,
      0);
  ASSERT_EQ(run_cli(with({"mc", f, "--no-plots", "--out", (d / "all").string()}, kSets)).code, 0);
  EXPECT_EQ(slurp(d / "m2" / "samples.csv"), slurp(d / "all" / "samples.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "m2" / "summary.json"))["campaign"]["overrides"].size(), 2u);
  fs::remove_all(d);
}

TEST(CliSet, CompareAppliesItToEveryFileAndABadOneIsNamed) {
  const fs::path d = fresh_test_dir("cli-set");
  write_text(d / "c.yaml", kCampaign);
  write_text(d / "one.yaml", "name: one\nsim: {duration_s: 0.05}\ncontrollers: [{kind: ctc}]\n");
  const auto r = run_cli({"compare", (d / "c.yaml").string(), (d / "one.yaml").string(), "--no-plots", "--out",
                          (d / "o").string(), "--set", "sim.duration_s=0.03"});
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.err;
  const auto j = nlohmann::json::parse(slurp(d / "o" / "benchmark.json"));
  EXPECT_EQ(j["overrides"], nlohmann::json::array({"sim.duration_s=0.03"}));
  const auto mc = nlohmann::json::parse(slurp(d / "o" / "c_mc" / "summary.json"));
  EXPECT_EQ(mc["campaign"]["overrides"], j["overrides"]);
  for (const auto& cmd : {"mc", "compare"}) {
    const auto bad = run_cli(
        {cmd, (d / "c.yaml").string(), "--out", (d / "bad").string(), "--set", "sim.dt_s=-1", "--set", "sim.nope=1"});
    EXPECT_EQ(bad.code, 2) << cmd << "\n" << bad.err;
    EXPECT_NE(bad.err.find("sim.nope"), std::string::npos) << cmd << "\n" << bad.err;
    EXPECT_FALSE(fs::exists(d / "bad")) << cmd;
  }
  fs::remove_all(d);
}

// A shipped file with one key changed, written beside the test.
fs::path edited_copy(const fs::path& d, const char* shipped, const char* section, const char* key, double value) {
  YAML::Node n = YAML::LoadFile(std::string(BIPED_SOURCE_DIR) + "/scenarios/" + shipped);
  n[section][key] = value;
  YAML::Emitter e;
  e << n;
  const fs::path f = d / (std::string("edited_") + shipped);
  write_text(f, std::string(e.c_str()) + "\n");
  return f;
}

TEST(CliSet, ATuningWithSetIsTheEditedFilesAndItsResumeKeepsIt) {
  const fs::path d = fresh_test_dir("cli-set");
  const std::string shipped = std::string(BIPED_SOURCE_DIR) + "/scenarios/tune_smc.yaml";
  const fs::path edited = edited_copy(d, "tune_smc.yaml", "sim", "dt_s", 0.0005);
  const auto r = run_cli(
      {"tune", shipped, "--budget", "32", "--threads", "1", "--set", "sim.dt_s=0.0005", "--out", (d / "s").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_cli({"tune", edited.string(), "--budget", "32", "--threads", "1", "--out", (d / "e").string()}).code,
            0);
  EXPECT_EQ(slurp(d / "s" / "history.csv"), slurp(d / "e" / "history.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "s" / "summary.json"))["tune"]["overrides"],
            nlohmann::json::array({"sim.dt_s=0.0005"}));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "s" / "resume.json"))["sets"], nlohmann::json::array({"sim.dt_s=0.0005"}));
  const auto bad = run_cli({"tune", "--resume", (d / "s").string(), "--set", "sim.dt_s=0.001"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--set cannot be given"), std::string::npos) << bad.err;
  fs::remove_all(d);
}

TEST(CliSet, ADesignWithSetIsTheEditedFilesDesign) {
  const fs::path d = fresh_test_dir("cli-set");
  const std::string shipped = std::string(BIPED_SOURCE_DIR) + "/scenarios/design_paper.yaml";
  const fs::path edited = edited_copy(d, "design_paper.yaml", "design", "step_length_m", 0.32);
  ASSERT_EQ(run_cli({"design", shipped, "--set", "design.step_length_m=0.32", "--out", (d / "s").string()}).code, 0);
  ASSERT_EQ(run_cli({"design", edited.string(), "--out", (d / "e").string()}).code, 0);
  const auto a = nlohmann::json::parse(slurp(d / "s" / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(d / "e" / "summary.json"));
  EXPECT_EQ(a["orbit"], b["orbit"]);
  EXPECT_DOUBLE_EQ(a["orbit"]["step_length_m"].get<double>(), 0.32);
  const auto bad = run_cli({"design", shipped, "--set", "design.nope=1", "--out", (d / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("design.nope: unknown key"), std::string::npos) << bad.err;
  fs::remove_all(d);
}

}  // namespace
