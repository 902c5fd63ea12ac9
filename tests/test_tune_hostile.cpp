// biped tune against a hostile, careful user: every input is checked before the
// output folder is touched (the budget, pagmo's preconditions, integer
// parameters, every robot's draw), --resume trusts nothing it reads back
// (a smaller budget, an edited or endless history.csv), and a resumed run's
// files equal an uninterrupted run's.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

const char* kTune = R"(name: t
campaign: {seed: 3}
tune:
  controller: ctc
  robots: 2
  budget: 16
  population: 8
  parameters:
    ctc.kp: {min: 100, max: 100000, scale: log}
  objectives: [p95(max_abs_error)]
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
sim: {duration_s: 0.05}
controllers:
  - {name: ctc, kind: ctc, ctc: {kp: 1000, kd: 500}}
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return m;
}

class TuneHostile : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fresh_test_dir("biped-tune-hostile");
    write("t.yaml", kTune);
  }
  void TearDown() override { fs::remove_all(root_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(root_ / name) << text; }
  CliResult cli(const std::vector<std::string>& args) { return run_cli(args, in_folder(root_)); }
  CliResult tune(const std::string& out, std::vector<std::string> more = {}) {
    std::vector<std::string> a = {"tune", "t.yaml", "--out", out, "--no-plots", "--threads", "1"};
    a.insert(a.end(), more.begin(), more.end());
    return cli(a);
  }
  // The problem text of `biped validate` on text (exit 2 expected), "" when valid.
  std::string refusal(const std::string& text) {
    write("v.yaml", text);
    const auto r = cli({"validate", "v.yaml"});
    return r.code == 2 ? r.err : (r.code == 0 ? "" : "exit " + std::to_string(r.code) + ": " + r.err);
  }
  fs::path root_;
};

TEST_F(TuneHostile, ABudgetTooSmallIsRefusedBeforeTheFolderIsTouched) {
  ASSERT_EQ(tune("d").code, 0);
  const auto before = contents(root_ / "d");
  const auto r = tune("d", {"--budget", "15"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--budget: must be at least 2 x population = 16"), std::string::npos) << r.err;
  EXPECT_EQ(contents(root_ / "d"), before) << "best.yaml, summary.json or history.csv changed";
  // --resume with it: refused, and resume.json keeps the budget a plain --resume goes on to.
  const auto again = cli({"tune", "--resume", "d", "--budget", "15"});
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(contents(root_ / "d"), before);
  EXPECT_EQ(cli({"tune", "--resume", "d", "--no-plots"}).code, 0);
}

TEST_F(TuneHostile, ResumeBelowTheEvaluationsMadeIsRefused) {
  ASSERT_EQ(tune("d", {"--budget", "32"}).code, 0);
  const auto before = contents(root_ / "d");
  const auto r = cli({"tune", "--resume", "d", "--budget", "16", "--no-plots"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds 32 evaluations already, more than this budget buys (16): give a budget of at least 32"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(contents(root_ / "d"), before);
  const auto more = cli({"tune", "--resume", "d", "--budget", "48", "--no-plots"});
  ASSERT_EQ(more.code, 0) << more.err;
  EXPECT_NE(more.out.find("48 evaluations"), std::string::npos) << more.out;
  EXPECT_EQ(more.err.find("e+"), std::string::npos) << "a rate from an unsigned underflow: " << more.err;
}

TEST_F(TuneHostile, AnEditedHistoryIsRefusedNamingTheRow) {
  ASSERT_EQ(tune("d").code, 0);
  const std::string history = slurp(root_ / "d/history.csv");
  // The last row's cost lowered by hand: it would have become best_cost and best.yaml.
  const std::size_t last = history.rfind('\n', history.size() - 2) + 1;
  const std::size_t cost = history.find(',', history.find(',', last) + 1) + 1;
  std::string edited = history;
  edited.replace(cost, 1, edited[cost] == '1' ? "2" : "1");
  std::ofstream(root_ / "d/history.csv", std::ios::trunc) << edited;
  fs::remove(root_ / "d/summary.json");  // as a hard stop leaves it
  const auto r = cli({"tune", "--resume", "d", "--budget", "24"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("history.csv:17: the row is not what biped tune wrote"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "d/summary.json"));
}

TEST_F(TuneHostile, AHistoryThatIsADeviceOrAPipeIsRefusedAtOnce) {
  ASSERT_EQ(tune("d").code, 0);
  fs::remove(root_ / "d/history.csv");
  fs::create_symlink("/dev/zero", root_ / "d/history.csv");
  auto r = cli({"tune", "--resume", "d"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("history.csv: is not a regular file"), std::string::npos) << r.err;
  fs::remove(root_ / "d/history.csv");
  ASSERT_EQ(::mkfifo((root_ / "d/history.csv").c_str(), 0644), 0);
  r = cli({"tune", "--resume", "d"});  // would block forever on open
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("history.csv: is not a regular file"), std::string::npos) << r.err;
}

// A file given by a relative path, the run stopped hard after 9 evaluations and
// resumed: best.yaml and history.csv byte for byte those of the run never stopped.
TEST_F(TuneHostile, ResumedFilesEqualAnUninterruptedRunsByteForByte) {
  ASSERT_EQ(tune("whole").code, 0);
  const std::string full = slurp(root_ / "whole/history.csv");
  std::size_t cut = 0;
  for (int lines = 0; lines < 10; ++lines) cut = full.find('\n', cut) + 1;
  ASSERT_EQ(tune("part").code, 0);
  std::ofstream(root_ / "part/history.csv", std::ios::trunc) << full.substr(0, cut);
  fs::remove(root_ / "part/summary.json");
  fs::remove(root_ / "part/best.yaml");
  const auto r = cli({"tune", "--resume", "part", "--threads", "2", "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(root_ / "part/history.csv"), full);
  EXPECT_EQ(slurp(root_ / "part/best.yaml"), slurp(root_ / "whole/best.yaml"));
  EXPECT_EQ(slurp(root_ / "part/best.yaml").rfind("# Written by biped tune from t.yaml:", 0), 0u);
}

TEST_F(TuneHostile, PagmosPreconditionsAreCheckedUpFront) {
  const std::string one = kTune;
  EXPECT_NE(refusal(replaced(one, "population: 8", "population: 8\n  algorithm: nsga2"))
                .find("tune.objectives: nsga2 finds the Pareto front of 2 or 3 objectives"),
            std::string::npos);
  EXPECT_NE(refusal(replaced(one, "population: 8", "population: 6\n  algorithm: sade"))
                .find("tune.population: sade needs a population of at least 7, got 6"),
            std::string::npos);
  EXPECT_NE(refusal(replaced(one, "population: 8", "population: 4\n  algorithm: cmaes"))
                .find("tune.population: cmaes needs a population of at least 5, got 4"),
            std::string::npos);
  const std::string two =
      replaced(one, "objectives: [p95(max_abs_error)]", "objectives: [p95(max_abs_error), p95(chattering)]");
  EXPECT_NE(refusal(replaced(two, "population: 8", "population: 4\n  algorithm: nsga2"))
                .find("tune.population: nsga2 needs a population of at least 8, got 4"),
            std::string::npos);
  EXPECT_EQ(refusal(replaced(two, "population: 8", "population: 8\n  algorithm: nsga2")), "");
  // The same through --algorithm: refused before the folder exists.
  const auto r = tune("never", {"--algorithm", "nsga2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(root_ / "never"));
}

TEST_F(TuneHostile, IntegerParametersAreSearchedAsIntegers) {
  std::string t = replaced(kTune, "controller: ctc", "controller: h");
  t = replaced(t, "ctc.kp: {min: 100, max: 100000, scale: log}", "smc.wnn.nodes: {min: 2, max: 8}");
  write("t.yaml",
        replaced(t, "  - {name: ctc, kind: ctc, ctc: {kp: 1000, kd: 500}}", "  - {name: h, kind: hybrid_smc}"));
  const auto r = tune("d");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(slurp(root_ / "d/history.csv"));
  ASSERT_EQ(rows.size(), 17u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::string nodes =
        rows[i].substr(rows[i].find(',') + 1, rows[i].find(',', rows[i].find(',') + 1) - rows[i].find(',') - 1);
    EXPECT_EQ(nodes.find_first_not_of("0123456789"), std::string::npos) << rows[i];
    EXPECT_EQ(rows[i].find("must be an integer"), std::string::npos) << rows[i];
  }
  EXPECT_NE(refusal(replaced(slurp(root_ / "t.yaml"), "min: 2, max: 8", "min: 2.5, max: 8"))
                .find("smc.wnn.nodes is an integer: min and max must be integers, got min 2.5 and max 8"),
            std::string::npos);
}

TEST_F(TuneHostile, EveryRobotsDrawIsChecked) {
  const std::string bad =
      replaced(replaced(kTune, "robots: 2", "robots: 8"), "{uniform: [1.5, 2.5]}", "{normal: {mean: 0.3, std: 0.3}}");
  const std::string why = refusal(bad);
  EXPECT_NE(
      why.find("tune.robots: robot 4 (campaign sample 4): uncertainty.mass_factor[0]: must lie in (0, 100], got -0.2"),
      std::string::npos)
      << why;
}

TEST_F(TuneHostile, DocumentedObjectivesAndKeysAreAccepted) {
  EXPECT_EQ(refusal(replaced(kTune, "p95(max_abs_error)", "p95(energy_J)")), "");
  const std::string tune_smc = slurp(std::string(BIPED_SOURCE_DIR) + "/scenarios/tune_smc.yaml");
  EXPECT_EQ(refusal(replaced(tune_smc, "smc.k: {min", "smc.k[2]: {min")), "");
  const std::string huge = refusal(replaced(tune_smc, "smc.k: {min", "smc.k[99999999999999999999]: {min"));
  EXPECT_NE(huge.find("tune.parameters.smc.k[99999999999999999999]: index 99999999999999999999 out of range"),
            std::string::npos)
      << huge;
}

// The file's hash is taken after the file is checked as an input (a regular file of at most 1 MiB):
// `biped mc /dev/zero` and `biped tune /dev/zero` read forever before.
TEST_F(TuneHostile, ADeviceAsTheFileIsRefusedAtOnce) {
  for (const char* cmd : {"mc", "tune", "compare"}) {
    const auto r = cli({cmd, "/dev/zero", "--out", "d"});
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("/dev/zero: is not a regular file"), std::string::npos) << cmd << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(root_ / "d"));
}

// The history grows as it goes: a budget of 10^7 starts under a 700 MB address
// space (it reserved ~1 GB up front and failed with "out of memory").
TEST_F(TuneHostile, AHugeBudgetDoesNotReserveItsHistoryUpFront) {
  CliOptions o = in_folder(root_);
  o.wrapper = {"timeout", "--foreground", "--preserve-status", "-s", "INT", "2", "prlimit", "--as=734003200", "--"};
  const auto r = run_cli({"tune", "t.yaml", "--out", "d", "--no-plots", "--threads", "1", "--budget", "10000000"}, o);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted after"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("out of memory"), std::string::npos) << r.err;
}

}  // namespace
