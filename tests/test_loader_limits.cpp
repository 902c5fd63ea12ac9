// The bounds every input file and every run is held to, end to end through the
// CLI: what once ran for minutes or grew to gigabytes now fails at once with
// one clear line and exit 2, and nothing is written.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "biped/io/process.hpp"
#include "biped/scenario/scenario_yaml.hpp"

namespace fs = std::filesystem;
using namespace biped;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;

class LoaderLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("biped_limits_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  // Runs the CLI in dir_; the time it took in seconds in `seconds`.
  io::ProcessResult cli(std::vector<std::string> args, double* seconds = nullptr) {
    args.insert(args.begin(), BIPED_CLI);
    const auto t0 = std::chrono::steady_clock::now();
    io::ProcessResult r = io::run_process(args, dir_);
    if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }
  void expect_rejected(const io::ProcessResult& r, const std::string& message) {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
  fs::path dir_;
};

// Billion laughs: 10 levels of 10 aliases (~400 bytes) stand for 1e10 nodes.
std::string alias_bomb(const std::string& first_line) {
  std::string s = first_line + "\nl0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    s += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += (k ? ", *l" : "*l") + std::to_string(i - 1);
    s += "]\n";
  }
  return s;
}

}  // namespace

TEST_F(LoaderLimits, AliasBombIsRejectedAtOnceByEveryCommand) {
  const std::string bomb = alias_bomb("campaign: {runs: 2, seed: 1}");
  ASSERT_LT(bomb.size(), 600u);
  const fs::path f = write("bomb.yaml", bomb);
  const fs::path s = write("bomb_scenario.yaml", alias_bomb("name: bomb"));
  for (const auto& args : std::vector<std::vector<std::string>>{{"mc", f.string(), "--out", (dir_ / "o").string()},
                                                                {"validate", f.string()},
                                                                {"run", s.string(), "--no-plots"},
                                                                {"walk", s.string()}}) {
    SCOPED_TRACE(args[0]);
    double t = 0;
    const auto r = cli(args, &t);
    expect_rejected(r, "more than 100000 YAML nodes with every alias expanded");
    EXPECT_LT(t, 10.0);  // mc used to run past 60 s
  }
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  // Anchors within the bound stay usable (one set of gains for two controllers).
  const fs::path ok = write("anchors.yaml",
                            "controllers:\n  - {name: a, kind: smc, smc: &g {phi: 0.05, k: 150}}\n"
                            "  - {name: b, kind: hybrid_smc, smc: *g}\n");
  EXPECT_EQ(cli({"validate", ok.string()}).exit_code, 0);
}

TEST_F(LoaderLimits, OnlyRegularFilesOfAtMostOneMebibyte) {
  double t = 0;
  expect_rejected(cli({"validate", "/dev/zero"}, &t), "/dev/zero: is not a regular file");
  EXPECT_LT(t, 10.0);  // it used to read until 1.7 GB
  expect_rejected(cli({"validate", dir_.string()}), dir_.string() + ": is a directory, not a file");
  expect_rejected(cli({"walk", dir_.string()}), "is a directory, not a file");
  expect_rejected(cli({"mc", dir_.string()}), "is a directory, not a file");
  const fs::path big = write("big.yaml", "description: \"" + std::string(io::kMaxInputFileBytes, 'x') + "\"\n");
  expect_rejected(cli({"validate", big.string()}), "an input file may have at most 1048576 bytes (1 MiB)");
  expect_rejected(cli({"validate", (dir_ / "missing.yaml").string()}),
                  "missing.yaml: cannot open the file (No such file or directory)");
}

TEST_F(LoaderLimits, DeepNestingNamesTheLimit) {
  for (const int depth : {100, 5000}) {  // within yaml-cpp's own limit, and beyond it ("bad file")
    const fs::path f = write("deep.yaml", "description: " + std::string(static_cast<std::size_t>(depth), '[') +
                                              std::string(static_cast<std::size_t>(depth), ']') + "\n");
    expect_rejected(cli({"validate", f.string()}), "nested more than 64 levels deep");
  }
}

TEST_F(LoaderLimits, AMillionUnknownKeysPrintFiftyLines) {
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "k" + std::to_string(i) + ": 1\n";
  const auto r = cli({"validate", write("keys.yaml", text).string()});
  expect_rejected(r, "(20000 problems)");
  EXPECT_NE(r.output.find("  ... and 19950 more"), std::string::npos);
  EXPECT_LE(std::count(r.output.begin(), r.output.end(), '\n'), 53) << r.output.substr(0, 300);
}

TEST_F(LoaderLimits, WalkStepsAreBoundedBeforeAnythingRuns) {
  double t = 0;
  expect_rejected(cli({"walk", write("w.yaml", "walk: {dt_s: 1e-12}\n").string(), "--out", "o"}, &t),
                  "walk.dt_s: must lie in [1e-06, 0.1], got 1e-12");
  EXPECT_LT(t, 10.0);
  expect_rejected(cli({"walk", write("w2.yaml", "walk: {dt_s: 1e-6}\n").string(), "--out", "o"}),
                  "walk.dt_s: at most 1e+07 integration steps per walk");
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(LoaderLimits, TrialsTimesStepsIsBounded) {
  expect_rejected(cli({"run", write("t.yaml", "trials: 100000\n").string(), "--no-plots"}),
                  "trials: at most 1e+07 integration steps per controller");
}

TEST_F(LoaderLimits, DurationPastThePeriodIsAValidationError) {
  expect_rejected(cli({"run", write("d.yaml", "sim: {duration_s: 0.9}\n").string(), "--no-plots"}),
                  "sim.duration_s: must be <= gait.period_s = 0.6 s");
}

TEST_F(LoaderLimits, NonUtf8PathAndSetValue) {
  const fs::path odd = dir_ / "caf\xe9.yaml";
  fs::copy_file(kSource / "scenarios/paper.yaml", odd);
  auto r = cli({"validate", odd.string()});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("caf\\xe9.yaml\": ok"), std::string::npos) << r.output;  // shown escaped
  const fs::path odd_bad = dir_ / "bad\xff.yaml";
  std::ofstream(odd_bad) << "sim: {dt_s: -1}\n";
  expect_rejected(cli({"validate", odd_bad.string()}), "bad\\xff.yaml");
  // A --set value that is not UTF-8: rejected where it must be a name, kept as text where it is free text.
  expect_rejected(cli({"validate", odd.string(), "--set", "name=a\xff"}), "got 'a\\xff'");
  r = cli({"run", odd.string(), "--set", "description=x\xffy", "--no-plots", "--out", "o"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir_ / "o/summary.json");
  const auto j = nlohmann::json::parse(in);  // valid JSON: the byte became U+FFFD
  EXPECT_EQ(j["overrides"][0].get<std::string>(), "description=x\xef\xbf\xbdy");
}

// yaml-cpp never returns from some malformed streams (a lone ',', issue #1040;
// NUL bytes): such files are rejected before or without that path.
TEST_F(LoaderLimits, StreamsYamlCppLoopsOnAreRejected) {
  double t = 0;
  expect_rejected(cli({"validate", write("comma.yaml", ",").string()}, &t), "must hold exactly one YAML document");
  EXPECT_LT(t, 10.0);
  expect_rejected(cli({"validate", write("nul.yaml", std::string("name: a\n\0b: 1\n", 14)).string()}, &t),
                  "nul.yaml:2:1: control character 0x00 (YAML allows only tab, line feed and carriage return)");
  expect_rejected(cli({"validate", (kSource / "scenarios/paper.yaml").string(), "--set", std::string("name=a\x01", 7)}),
                  "name: value:1:2: control character 0x01");
}
