// The x86-64-v3 (AVX2) and baseline (SSE2) builds of the vectorised kernels give
// bit-identical results (numerics/fast_math.hpp, VectorPath), so a sample rerun on
// another machine reproduces to the bit: the kernels over random inputs, a whole
// closed-loop run in this process, and the CLI's outputs (reproduce CSVs, a Monte
// Carlo campaign's samples.csv) with the path forced by BIPED_VECTOR_PATH.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>
#include <sstream>
#include <vector>

#include "biped/io/process.hpp"
#include "biped/numerics/fast_math.hpp"
#include "biped/sim/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using biped::VectorPath;

bool have_both_paths() {
  const VectorPath before = biped::active_vector_path();
  const bool ok = biped::select_vector_path(VectorPath::X86_64_V3) && biped::select_vector_path(VectorPath::X86_64);
  biped::select_vector_path(before);
  return ok;
}

// Runs f under each path and returns its results (restores the active path).
template <typename F>
auto under_each_path(F f) {
  const VectorPath before = biped::active_vector_path();
  biped::select_vector_path(VectorPath::X86_64);
  auto base = f();
  biped::select_vector_path(VectorPath::X86_64_V3);
  auto v3 = f();
  biped::select_vector_path(before);
  return std::make_pair(base, v3);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

TEST(VectorPath, KernelsAreBitIdenticalOnBothPaths) {
  if (!have_both_paths()) GTEST_SKIP() << "this build or CPU has one vector path only (" << biped::vector_path() << ")";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-50.0, 50.0), arg(-745.0, 710.0), small(-3.0, 0.0);
  std::vector<double> x(4001), y(4001);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = angle(rng);
    y[i] = i % 2 ? arg(rng) : small(rng);
  }
  const auto [s_base, s_v3] = under_each_path([&] {
    std::vector<double> s(x.size()), c(x.size()), out;
    biped::sincos_in_place(x.data(), s.data(), c.data(), static_cast<int>(x.size()));
    for (std::size_t i = 0; i + 5 <= x.size(); i += 5)  // the 5-angle form used by Trig::of
      biped::sincos_in_place(x.data() + i, s.data() + i, c.data() + i, 5);
    out = s;
    out.insert(out.end(), c.begin(), c.end());
    return out;
  });
  EXPECT_TRUE(same_bits(s_base, s_v3));
  const auto [e_base, e_v3] = under_each_path([&] {
    std::vector<double> v = y;
    biped::exp_in_place(v.data(), static_cast<int>(v.size()));
    return v;
  });
  EXPECT_TRUE(same_bits(e_base, e_v3));
}

// The paper's experiment (CTC, SMC, hybrid WNN-SMC) in both modes: every
// recorded value of every controller, bit for bit.
TEST(VectorPath, ClosedLoopRunsAreBitIdenticalOnBothPaths) {
  if (!have_both_paths()) GTEST_SKIP() << "this build or CPU has one vector path only (" << biped::vector_path() << ")";
  for (const auto mode : {biped::SimMode::Continuous, biped::SimMode::Sampled}) {
    const auto [base, v3] = under_each_path([&] {
      biped::Scenario sc = biped::Scenario::paper();
      sc.sim.mode = mode;
      const biped::ScenarioResult r = biped::run_scenario(sc);
      std::vector<double> all;
      for (const auto& run : r.runs)
        for (const auto& s : run.result.trajectory.samples) {
          all.insert(all.end(), s.q.data(), s.q.data() + 5);
          all.insert(all.end(), s.dq.data(), s.dq.data() + 5);
          all.insert(all.end(), s.tau_q.data(), s.tau_q.data() + 5);
          all.insert(all.end(), s.upsilon_hat.data(), s.upsilon_hat.data() + 4);
          all.push_back(s.wnn_weight_norm);
        }
      return all;
    });
    EXPECT_GT(base.size(), 1000u);
    EXPECT_TRUE(same_bits(base, v3)) << "mode " << biped::to_string(mode);
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The CLI as a user runs it, with the path forced; returns the exit code.
int run_cli(const char* path, const std::vector<std::string>& args) {
  ::setenv("BIPED_VECTOR_PATH", path, 1);
  std::vector<std::string> argv{BIPED_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto r = biped::io::run_process(argv, biped::io::ProcessOptions{});
  ::unsetenv("BIPED_VECTOR_PATH");
  if (r.exit_code != 0) ADD_FAILURE() << "exit " << r.exit_code << ": " << r.output;
  return r.exit_code;
}

// The same with BIPED_BATCH=off: the one-robot path, the lanes' baseline.
int run_cli_one_robot(const std::vector<std::string>& args) {
  ::setenv("BIPED_BATCH", "off", 1);
  const int code = run_cli("x86-64-v3", args);
  ::unsetenv("BIPED_BATCH");
  return code;
}

TEST(VectorPath, CliOutputsAreByteIdenticalOnBothPathsAndRecordThePath) {
  if (!have_both_paths()) GTEST_SKIP() << "this build or CPU has one vector path only (" << biped::vector_path() << ")";
  const fs::path root = fs::temp_directory_path() / ("biped_vector_path_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string mc = std::string(BIPED_SOURCE_DIR) + "/scenarios/paper_mc.yaml";
  for (const char* path : {"x86-64", "x86-64-v3"}) {
    const fs::path d = root / path;
    ASSERT_EQ(run_cli(path, {"reproduce", "--no-plots", "--out", (d / "reproduce").string()}), 0);
    ASSERT_EQ(run_cli(path, {"mc", mc, "--runs", "24", "--threads", "2", "--no-plots", "--out", (d / "mc").string()}),
              0);
    EXPECT_NE(slurp(d / "reproduce" / "summary.json").find(std::string("\"vector_path\": \"") + path + "\""),
              std::string::npos);
    EXPECT_NE(slurp(d / "mc" / "summary.json").find(std::string("\"vector_path\": \"") + path + "\""),
              std::string::npos);
  }
  for (const char* f : {"reproduce/ctc.csv", "reproduce/smc.csv", "reproduce/hybrid_smc.csv", "mc/samples.csv"}) {
    const std::string a = slurp(root / "x86-64" / f), b = slurp(root / "x86-64-v3" / f);
    EXPECT_GT(a.size(), 100u) << f;
    EXPECT_TRUE(a == b) << f << " differs between the vector paths";
  }
  fs::remove_all(root);
}

// The 8-lane engine of x86-64-v4 (AVX-512): a campaign's rows equal the 4-lane
// and the one-robot path's, for a run count that is not a multiple of 8, every
// kind that declares a law in lanes, and the summary names the engine.
TEST(VectorPath, EightLanesGiveTheRowsOfFourAndOfOneRobot) {
  if (!biped::select_vector_path(VectorPath::X86_64_V4)) GTEST_SKIP() << "no x86-64-v4 on this build or CPU";
  biped::select_vector_path(VectorPath::X86_64_V3);
  const fs::path root = fs::temp_directory_path() / ("biped_lanes8_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  std::string yaml = slurp(std::string(BIPED_SOURCE_DIR) + "/scenarios/paper_mc.yaml");
  yaml = yaml.substr(0, yaml.find("controllers:")) +
         "controllers:\n  - {name: ctc, kind: ctc, ctc: {ki: 5}}\n  - {name: smc, kind: smc}\n"
         "  - {name: hybrid_smc, kind: hybrid_smc}\n  - {name: st, kind: super_twisting}\n"
         "  - {name: asmc, kind: adaptive_smc}\n";
  std::ofstream(root / "all.yaml") << yaml;
  const std::vector<std::string> args = {
      "mc", (root / "all.yaml").string(), "--runs", "21", "--threads", "2", "--no-plots", "--out"};
  for (const char* path : {"x86-64-v4", "x86-64-v3"}) {
    auto a = args;
    a.push_back((root / path).string());
    ASSERT_EQ(run_cli(path, a), 0);
  }
  auto a = args;
  a.push_back((root / "one").string());
  ASSERT_EQ(run_cli_one_robot(a), 0);
  EXPECT_NE(slurp(root / "x86-64-v4" / "summary.json").find("\"engine\": \"lanes8\""), std::string::npos);
  EXPECT_NE(slurp(root / "x86-64-v3" / "summary.json").find("\"engine\": \"lanes4\""), std::string::npos);
  EXPECT_NE(slurp(root / "one" / "summary.json").find("\"engine\": \"one_robot\""), std::string::npos);
  const std::string eight = slurp(root / "x86-64-v4" / "samples.csv");
  EXPECT_GT(eight.size(), 1000u);
  EXPECT_TRUE(eight == slurp(root / "x86-64-v3" / "samples.csv")) << "8 lanes differ from 4";
  EXPECT_TRUE(eight == slurp(root / "one" / "samples.csv")) << "8 lanes differ from one robot at a time";
  fs::remove_all(root);
}

// biped tune's candidates run their robots in lanes (the fair tuning's sampled
// mode included): history.csv, best.yaml and summary.json's cost equal the
// one-robot path's, at 4 lanes and at 8 where the CPU has AVX-512.
TEST(VectorPath, TuneHistoryIsTheSameInLanesAndOneRobotAtATime) {
  const fs::path root = fs::temp_directory_path() / ("biped_tune_lanes_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string file = std::string(BIPED_SOURCE_DIR) + "/scenarios/tune_fair_smc.yaml";
  const std::vector<std::string> args = {"tune", file, "--budget", "32", "--threads", "2", "--out"};
  std::vector<const char*> paths = {"x86-64-v3"};
  if (biped::select_vector_path(VectorPath::X86_64_V4)) paths.push_back("x86-64-v4");
  biped::select_vector_path(VectorPath::X86_64_V3);
  for (const char* path : paths) {
    auto a = args;
    a.push_back((root / path).string());
    ASSERT_EQ(run_cli(path, a), 0);
  }
  auto a = args;
  a.push_back((root / "one").string());
  ASSERT_EQ(run_cli_one_robot(a), 0);
  const std::string one = slurp(root / "one" / "history.csv");
  EXPECT_GT(one.size(), 1000u);
  EXPECT_NE(slurp(root / "one" / "summary.json").find("\"engine\": \"one_robot\""), std::string::npos);
  EXPECT_NE(slurp(root / "one" / "summary.json").find("\"lanes\": 1"), std::string::npos);
  EXPECT_NE(slurp(root / "x86-64-v3" / "summary.json").find("\"engine\": \"lanes4\""), std::string::npos);
  EXPECT_NE(slurp(root / "x86-64-v3" / "summary.json").find("\"lanes\": 4"), std::string::npos);
  for (const char* path : paths) {
    EXPECT_TRUE(slurp(root / path / "history.csv") == one) << path << ": history.csv differs from one robot at a time";
    EXPECT_TRUE(slurp(root / path / "best.yaml") == slurp(root / "one" / "best.yaml")) << path;
  }
  fs::remove_all(root);
}

}  // namespace
