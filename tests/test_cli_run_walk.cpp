// `biped run` runs any scenario: a walking file (a `walk:` section) gives what
// `biped walk FILE --out DIR` gives, file for file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;
using biped::test_support::slurp;

TEST(CliRunWalk, RunOnAWalkingFileIsBipedWalk) {
  const fs::path dir = fresh_test_dir("run-walk");
  const fs::path file = dir / "w.yaml";
  std::ofstream(file) << "name: w\nuncertainty: paper\ngait: {kind: phase}\n"
                         "controllers: [{kind: hybrid_smc}]\nwalk: {steps: 3, max_time_s: 10}\n";
  const auto run = run_cli({"run", file.string(), "--out", (dir / "run").string()});
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  const auto walk = run_cli({"walk", file.string(), "--out", (dir / "walk").string()});
  ASSERT_EQ(walk.code, 0) << walk.err;
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(dir / "walk")) {
    const fs::path other = dir / "run" / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    if (e.path().extension() == ".csv" || e.path().extension() == ".yaml") {
      EXPECT_EQ(slurp(e.path()), slurp(other)) << e.path().filename();
      ++compared;
    }
  }
  EXPECT_GE(compared, 3u);  // run.csv, steps.csv, scenario.resolved.yaml
  // The unified disturbance row: the resolved dump writes (and reads back) amplitude_Nm.
  EXPECT_NE(slurp(dir / "run" / "scenario.resolved.yaml").find("amplitude_Nm: 0.4"), std::string::npos);
  fs::remove_all(dir);
}

// Several controllers: each walks the same robot, into DIR/<name>/, and each
// folder's resolved scenario holds that controller alone and reruns the same walk.
TEST(CliRunWalk, SeveralControllersWalkIntoAFolderEach) {
  const fs::path dir = fresh_test_dir("run-walk-many");
  const fs::path file = dir / "w.yaml";
  std::ofstream(file) << "name: w\nuncertainty: paper\ngait: {kind: phase}\n"
                         "controllers: [{kind: ctc}, {kind: smc}]\nwalk: {steps: 2, max_time_s: 10}\n";
  const auto run = run_cli({"run", file.string(), "--out", (dir / "o").string()});
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  for (const char* name : {"ctc", "smc"}) {
    const fs::path sub = dir / "o" / name;
    ASSERT_TRUE(fs::exists(sub / "summary.json")) << sub;
    EXPECT_NE(slurp(sub / "summary.json").find(std::string("\"controller_name\": \"") + name + "\""),
              std::string::npos);
    const std::string resolved = slurp(sub / "scenario.resolved.yaml");
    EXPECT_NE(resolved.find(std::string("kind: ") + name), std::string::npos) << resolved;
    EXPECT_EQ(resolved.find(std::string("kind: ") + (std::string(name) == "ctc" ? "smc" : "ctc")), std::string::npos);
    const auto again = run_cli({"walk", (sub / "scenario.resolved.yaml").string(), "--out", (dir / "again").string()});
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(slurp(dir / "again" / "steps.csv"), slurp(sub / "steps.csv")) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "o" / "run.csv"));
  // One of them: --controller picks the listed entry of that kind, files in DIR.
  const auto one = run_cli({"walk", file.string(), "--controller", "smc", "--out", (dir / "one").string()});
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(slurp(dir / "one" / "steps.csv"), slurp(dir / "o" / "smc" / "steps.csv"));
  // A study of one controller asks which.
  const auto ga = run_cli({"gait-analysis", file.string(), "--max-iter", "1"});
  EXPECT_EQ(ga.code, 2);
  EXPECT_NE(ga.err.find("lists 2 controllers; gait-analysis studies one: pick it with --controller KIND"),
            std::string::npos)
      << ga.err;
  const auto cb = run_cli({"walk", file.string(), "--compare-blend", "0.4", "--out", (dir / "cb").string()});
  EXPECT_EQ(cb.code, 2);
  EXPECT_NE(cb.err.find("--compare-blend: compares one controller"), std::string::npos) << cb.err;
  fs::remove_all(dir);
}

// --set works on a walking file as on a single-step one: the same paths, the
// walking defaults for a list the file left out, the resolved dump records it.
TEST(CliRunWalk, SetAppliesToAWalkingFile) {
  const fs::path dir = fresh_test_dir("run-walk-set");
  const fs::path file = dir / "w.yaml";
  std::ofstream(file) << "walk: {steps: 1}\n";
  const auto r = run_cli({"run", file.string(), "--set", "walk.steps=2", "--set", "controllers[0].smc.phi=0.05",
                          "--out", (dir / "o").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string resolved = slurp(dir / "o" / "scenario.resolved.yaml");
  EXPECT_NE(resolved.find("steps: 2"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("kind: hybrid_smc"), std::string::npos)
      << resolved;  // the walking default, not the paper's ctc
  EXPECT_NE(resolved.find("phi: 0.05"), std::string::npos) << resolved;
  EXPECT_NE(slurp(dir / "o" / "summary.json").find("\"steps\": 2"), std::string::npos);
  // A bad path is named, nothing is written.
  const auto bad = run_cli({"walk", file.string(), "--set", "walk.stepz=2", "--out", (dir / "bad").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("walk.stepz: unknown key"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad"));
  const auto v = run_cli({"validate", file.string(), "--set", "gait.kind=clock"});
  EXPECT_EQ(v.code, 0) << v.err;
  fs::remove_all(dir);
}

}  // namespace
