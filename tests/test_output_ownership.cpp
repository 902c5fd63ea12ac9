// Each command owns its outputs: a rerun into a folder removes what the previous
// run of a biped command left there and does not rewrite (the manifest
// DIR/.biped-outputs.json), never a file biped did not write, and the figures
// are drawn from the current run's files only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/io/output.hpp"

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;

const char* kOneController = R"(name: one
sim: {duration_s: 0.05}
controllers:
  - {name: ctc, kind: ctc}
)";

class OutputOwnership : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fresh_test_dir("biped-owner");
    std::ofstream(root_ / "one.yaml") << kOneController;
  }
  void TearDown() override { fs::remove_all(root_); }
  CliResult cli(const std::vector<std::string>& args) { return run_cli(args, in_folder(root_)); }
  bool exists(const fs::path& rel) const { return fs::exists(root_ / rel); }
  fs::path root_;
};

TEST_F(OutputOwnership, ARerunWithFewerControllersLeavesNoneOfTheOld) {
  const std::string three = (kSource / "scenarios/paper.yaml").string();
  ASSERT_EQ(cli({"run", three, "--out", "dir", "--set", "sim.duration_s=0.05"}).code, 0);
  for (const char* f :
       {"dir/smc.csv", "dir/hybrid_smc.csv", "dir/figures/fig6_abs_error_hybrid.png", "dir/figures/sliding.png"})
    ASSERT_TRUE(exists(f)) << f;
  std::ofstream(root_ / "dir/notes.txt") << "mine\n";
  std::ofstream(root_ / "dir/figures/my_figure.png") << "mine\n";

  const auto r = cli({"run", "one.yaml", "--out", "dir"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"dir/smc.csv", "dir/hybrid_smc.csv", "dir/figures/fig6_abs_error_hybrid.png",
                        "dir/figures/fig6_abs_error_hybrid.gp", "dir/figures/sliding.svg", "dir/figures/observer.png",
                        "dir/figures/wnn_weights.png"})
    EXPECT_FALSE(exists(f)) << f << " of the previous run is still there";
  for (const char* f : {"dir/ctc.csv", "dir/summary.json", "dir/scenario.resolved.yaml",
                        "dir/figures/fig5_tracking.png", "dir/notes.txt", "dir/figures/my_figure.png"})
    EXPECT_TRUE(exists(f)) << f;

  // plot draws from the current summary only: the CTC figures, nothing of the old run.
  ASSERT_EQ(cli({"plot", "dir", "--format", "png"}).code, 0);
  std::vector<std::string> figures;
  for (const auto& e : fs::directory_iterator(root_ / "dir/figures"))
    if (e.path().extension() == ".png") figures.push_back(e.path().stem().string());
  std::sort(figures.begin(), figures.end());
  EXPECT_EQ(figures,
            (std::vector<std::string>{"errors_all", "fig4_stick_diagram", "fig5_tracking", "fig7_abs_error_ctc",
                                      "fig7_paper_form", "ground_reaction", "my_figure", "torques"}));
}

TEST_F(OutputOwnership, AnotherCommandInTheSameFolderReplacesTheRun) {
  const std::string walk = (kSource / "scenarios/walk.yaml").string();
  ASSERT_EQ(cli({"walk", walk, "--steps", "2", "--quiet", "--compare-blend", "0.4", "--out", "dir"}).code, 0);
  ASSERT_TRUE(exists("dir/before/run.csv"));
  ASSERT_TRUE(exists("dir/contact_before_after.png"));
  std::ofstream(root_ / "dir/after/mine.txt") << "mine\n";

  ASSERT_EQ(cli({"walk", walk, "--steps", "2", "--quiet", "--out", "dir"}).code, 0);
  ASSERT_EQ(cli({"animate", "dir"}).code, 0);
  ASSERT_EQ(cli({"view", "dir"}).code, 0);
  EXPECT_FALSE(exists("dir/before")) << "before/ held only biped's files";
  EXPECT_FALSE(exists("dir/after/run.csv"));
  EXPECT_TRUE(exists("dir/after/mine.txt"));
  EXPECT_FALSE(exists("dir/contact_before_after.png"));
  EXPECT_TRUE(exists("dir/walk.gif"));

  // A single-support run there: the walk's files and animate's drawings go.
  ASSERT_EQ(cli({"run", "one.yaml", "--no-plots", "--out", "dir"}).code, 0);
  for (const char* f :
       {"dir/run.csv", "dir/steps.csv", "dir/walk.gif", "dir/anim_frames.dat", "dir/limit_cycle.png", "dir/view.html"})
    EXPECT_FALSE(exists(f)) << f;
  EXPECT_TRUE(exists("dir/ctc.csv"));
  EXPECT_TRUE(exists("dir/after/mine.txt"));
}

TEST_F(OutputOwnership, ARunDoesNotReplaceACampaign) {
  std::ofstream(root_ / "mc.yaml") << "name: mc\ncampaign: {runs: 2, seed: 1}\n"
                                      "uncertainty:\n  torso_mass_amplitude: {uniform: [0.0, 0.4]}\n"
                                      "sim: {duration_s: 0.05}\ncontrollers:\n  - {name: ctc, kind: ctc}\n";
  ASSERT_EQ(cli({"mc", "mc.yaml", "--runs", "2", "--threads", "1", "--out", "dir"}).code, 0);
  ASSERT_TRUE(exists("dir/figures/max_abs_error_0.png"));
  const auto r = cli({"run", "one.yaml", "--out", "dir"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out dir: holds a Monte Carlo campaign written by biped mc"), std::string::npos) << r.err;
  EXPECT_TRUE(exists("dir/figures/max_abs_error_0.png"));
  EXPECT_TRUE(exists("dir/samples.csv"));
  EXPECT_FALSE(exists("dir/ctc.csv"));
}

TEST_F(OutputOwnership, OnlyFilesInsideTheFolderAreEverRemoved) {
  // A manifest is read from disk: entries outside the folder, or folders without
  // a manifest of their own, are not biped's to remove.
  fs::create_directories(root_ / "dir/data");
  std::ofstream(root_ / "outside.txt") << "x\n";
  std::ofstream(root_ / "dir/data/keep.csv") << "x\n";
  std::ofstream(root_ / "dir/old.csv") << "x\n";
  nlohmann::json m;
  m["files"] = {"../outside.txt", (root_ / "outside.txt").string(), "data", "data/../../outside.txt", "old.csv"};
  std::ofstream(root_ / "dir" / biped::io::kManifestName) << m.dump();
  ASSERT_EQ(cli({"run", "one.yaml", "--no-plots", "--out", "dir"}).code, 0);
  EXPECT_TRUE(exists("outside.txt"));
  EXPECT_TRUE(exists("dir/data/keep.csv"));
  EXPECT_FALSE(exists("dir/old.csv"));
}

TEST_F(OutputOwnership, WithoutAManifestNothingIsRemoved) {
  fs::create_directories(root_ / "dir");
  std::ofstream(root_ / "dir/smc.csv") << "t\n";
  std::ofstream(root_ / "dir/summary.json") << "{}\n";
  ASSERT_EQ(cli({"run", "one.yaml", "--no-plots", "--out", "dir"}).code, 0);
  EXPECT_TRUE(exists("dir/smc.csv"));
  // the summary is rewritten: it names the current run's controllers only, so plot ignores smc.csv
  const auto s = nlohmann::json::parse(slurp(root_ / "dir/summary.json"));
  EXPECT_EQ(s["controllers"].size(), 1u);
}

}  // namespace
