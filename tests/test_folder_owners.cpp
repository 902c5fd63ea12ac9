// A second command in the first one's folder (io/output_folder.hpp): for every
// command that writes a folder (run, walk, reproduce, mc --sample, mc, an
// interrupted mc, mc-merge, tune, an interrupted tune, compare, design) and every
// command run after it with --out that folder: a command of the same kind
// replaces its kind's files, one of another kind (or any command over an
// unfinished campaign or tuning) is refused with exit 2 before it computes
// anything, naming what the folder holds and which command wrote it, and leaves
// every file as it was. A file the user put there is never removed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

const char* kOne = "name: one\nsim: {duration_s: 0.05}\ncontrollers:\n  - {name: ctc, kind: ctc}\n";
const char* kCampaign =
    "name: mc\ncampaign: {runs: 2, seed: 1}\nuncertainty:\n  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]\n"
    "sim: {duration_s: 0.05}\ncontrollers:\n  - {name: ctc, kind: ctc}\n";
const char* kTune = R"(name: tune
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

struct Command {
  std::string name, kind;         // kind: io::FolderKind's name
  std::vector<std::string> args;  // before "--out DIR"
  std::string holds;              // what a refusal says the folder holds ("holds a tuning run written by biped tune")
};

// Every command that writes a folder, as the second command; %R is the test's root.
std::vector<Command> seconds() {
  const std::string walk = std::string(BIPED_SOURCE_DIR) + "/scenarios/walk.yaml";
  const std::string design = std::string(BIPED_SOURCE_DIR) + "/scenarios/design_rabbit.yaml";
  return {
      {"run", "run", {"run", "%R/one.yaml", "--no-plots"}, "holds a run's outputs written by biped run"},
      {"walk", "run", {"walk", walk, "--steps", "1", "--no-plots"}, "holds a run's outputs written by biped walk"},
      {"reproduce", "run", {"reproduce", "--no-plots"}, "holds a run's outputs written by biped reproduce"},
      {"mc_sample",
       "run",
       {"mc", "%R/mc.yaml", "--sample", "1", "--no-plots"},
       "holds a run's outputs written by biped mc --sample"},
      {"mc",
       "campaign",
       {"mc", "%R/mc.yaml", "--threads", "1", "--no-plots"},
       "holds a Monte Carlo campaign written by biped mc"},
      {"mc_merge",
       "campaign",
       {"mc-merge", "%R/shard0", "%R/shard1", "--no-plots"},
       "holds a Monte Carlo campaign written by biped mc-merge"},
      {"tune",
       "tune",
       {"tune", "%R/tune.yaml", "--threads", "1", "--no-plots"},
       "holds a tuning run written by biped tune"},
      {"compare", "compare", {"compare", "%R/one.yaml", "--no-plots"}, "holds a comparison written by biped compare"},
      {"design", "design", {"design", design}, "holds a gait design written by biped design"},
  };
}

// Every file under dir (relative path -> content).
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return m;
}

void set_status(const fs::path& summary, const char* section) {
  auto j = nlohmann::ordered_json::parse(slurp(summary));
  j[section]["status"] = "interrupted";  // what a stopped run writes (its rows are the ones on disk)
  std::ofstream(summary, std::ios::trunc) << j.dump(2) << "\n";
}

class FolderOwners : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    root_ = fresh_test_dir("biped-owners");
    std::ofstream(root_ / "one.yaml") << kOne;
    std::ofstream(root_ / "mc.yaml") << kCampaign;
    std::ofstream(root_ / "tune.yaml") << kTune;
    for (const char* s : {"0", "1"})
      ASSERT_EQ(
          cli({"mc", "mc.yaml", "--shard", std::string(s) + "/2", "--no-plots", "--out", std::string("shard") + s})
              .code,
          0);
  }
  void TearDown() override { fs::remove_all(root_); }
  CliResult cli(std::vector<std::string> args) {
    for (auto& a : args)
      if (a.rfind("%R/", 0) == 0) a = (root_ / a.substr(3)).string();
    return run_cli(args, in_folder(root_));
  }
  fs::path root_;
};

TEST_P(FolderOwners, ASecondCommandReplacesOnlyItsOwnKindAndNamesTheOwner) {
  const std::string first = GetParam();
  const bool interrupted = first.ends_with("_interrupted");
  const std::string base = interrupted ? first.substr(0, first.size() - 12) : first;
  Command writer;
  for (const auto& c : seconds())
    if (c.name == base) writer = c;
  ASSERT_FALSE(writer.name.empty()) << first;
  auto args = writer.args;
  args.insert(args.end(), {"--out", "template"});
  const auto made = cli(args);
  ASSERT_EQ(made.code, 0) << made.err << made.out;
  if (interrupted) set_status(root_ / "template/summary.json", base == "mc" ? "campaign" : "tune");
  std::ofstream(root_ / "template/notes.txt") << "the user's\n";
  const auto before = contents(root_ / "template");

  for (const Command& second : seconds()) {
    SCOPED_TRACE(first + " then " + second.name);
    const fs::path dir = root_ / ("after_" + second.name);
    fs::copy(root_ / "template", dir, fs::copy_options::recursive);
    auto a = second.args;
    a.insert(a.end(), {"--out", dir.string()});
    const auto r = cli(a);
    if (second.kind == writer.kind && !interrupted) {
      EXPECT_EQ(r.code, 0) << r.err;
      EXPECT_EQ(slurp(dir / "notes.txt"), "the user's\n");
    } else {
      EXPECT_EQ(r.code, 2) << r.err << r.out;
      std::string holds = writer.holds;
      if (interrupted)
        holds = base == "mc" ? "holds an unfinished Monte Carlo campaign (status interrupted) written by biped mc"
                             : "holds an unfinished tuning run (status interrupted) written by biped tune";
      EXPECT_NE(r.err.find(holds), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(dir.string()), std::string::npos) << r.err;
      EXPECT_EQ(contents(dir), before) << "the refused command changed the folder";
    }
    fs::remove_all(dir);
  }
}

INSTANTIATE_TEST_SUITE_P(Firsts, FolderOwners,
                         ::testing::Values("run", "walk", "reproduce", "mc_sample", "mc", "mc_interrupted", "mc_merge",
                                           "tune", "tune_interrupted", "compare", "design"));

// --resume on the other command's folder names what is there and the command that continues it.
TEST(FolderOwnersResume, ResumeOnAnotherCommandsFolderNamesItsOwner) {
  const fs::path root = fresh_test_dir("biped-owners-resume");
  std::ofstream(root / "mc.yaml") << kCampaign;
  std::ofstream(root / "tune.yaml") << kTune;
  ASSERT_EQ(run_cli({"mc", "mc.yaml", "--no-plots", "--out", "m"}, in_folder(root)).code, 0);
  ASSERT_EQ(run_cli({"tune", "tune.yaml", "--no-plots", "--out", "t"}, in_folder(root)).code, 0);
  const auto mc_on_tune = run_cli({"mc", "--resume", "t"}, in_folder(root));
  EXPECT_EQ(mc_on_tune.code, 2);
  EXPECT_NE(mc_on_tune.err.find("--resume t: holds a tuning run written by biped tune, not a Monte Carlo campaign: "
                                "continue it with `biped tune --resume t`"),
            std::string::npos)
      << mc_on_tune.err;
  const auto tune_on_mc = run_cli({"tune", "--resume", "m"}, in_folder(root));
  EXPECT_EQ(tune_on_mc.code, 2);
  EXPECT_NE(tune_on_mc.err.find("--resume m: holds a Monte Carlo campaign written by biped mc, not a tuning run: "
                                "continue it with `biped mc --resume m`"),
            std::string::npos)
      << tune_on_mc.err;
  // plot and animate read a run's folder: another command's is named, not misread (plot said "no 'controllers' object", exit 1).
  for (const char* cmd : {"plot", "animate"}) {
    const auto r = run_cli({cmd, "t"}, in_folder(root));
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_NE(r.err.find(std::string(cmd) +
                         ": t: holds a tuning run written by biped tune, not a run's outputs: nothing "
                         "there for `biped " +
                         cmd + "`"),
              std::string::npos)
        << r.err;
  }
  // A tune file given to mc or compare names the command it belongs to.
  for (const auto& args : {std::vector<std::string>{"mc", "tune.yaml"}, {"compare", "tune.yaml", "--out", "c"}}) {
    const auto r = run_cli(args, in_folder(root));
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_NE(r.err.find("a tune file (it has tune:): tune it with `biped tune tune.yaml`"), std::string::npos)
        << r.err;
  }
  fs::remove_all(root);
}

}  // namespace
