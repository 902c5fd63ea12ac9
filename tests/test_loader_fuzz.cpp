// Every input that once broke a loader (fuzz/regressions/<target>/*) replayed
// through the fuzzers' own contract (fuzz/targets.hpp), in the normal suite:
// accepted (and round-tripping) or rejected with the loader's error, nothing
// else, and quickly.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../fuzz/targets.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kRegressions = fs::path(BIPED_SOURCE_DIR) / "fuzz/regressions";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(LoaderFuzz, EveryRegressionFolderNamesATarget) {
  ASSERT_TRUE(fs::is_directory(kRegressions)) << kRegressions;
  for (const auto& d : fs::directory_iterator(kRegressions)) {
    bool known = false;
    for (const auto& t : biped::fuzz::kTargets) known = known || d.path().filename() == t.name;
    EXPECT_TRUE(known && d.is_directory()) << d.path() << " is not a fuzz target's folder";
  }
}

TEST(LoaderFuzz, RegressionsReplay) {
  std::size_t replayed = 0;
  for (const auto& t : biped::fuzz::kTargets) {
    const fs::path dir = kRegressions / t.name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      SCOPED_TRACE(e.path().string());
      const std::string data = slurp(e.path());
      const auto t0 = std::chrono::steady_clock::now();
      std::string problem;
      try {
        problem = t.check(data);
      } catch (const std::exception& ex) {
        problem = std::string("unexpected exception: ") + ex.what();
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_EQ(problem, "");
      EXPECT_LT(s, 10.0) << "the fuzzers' timeout";
      ++replayed;
    }
  }
  EXPECT_GE(replayed, 5u) << "fuzz/regressions/ lost its cases";
}

// The shipped scenarios seed the fuzzers' corpora (fuzz/make_corpus.sh), so each must
// meet every target's contract too: a new campaign feature the fuzz contract does not
// know (a grid sweep's second value column) fails here, not first in CI's fuzzing.
TEST(LoaderFuzz, ShippedScenariosMeetEveryTargetsContract) {
  std::size_t checked = 0;
  for (const auto& e : fs::directory_iterator(fs::path(BIPED_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const std::string data = slurp(e.path());
    for (const auto& t : biped::fuzz::kTargets) {
      SCOPED_TRACE(e.path().filename().string() + " through " + t.name);
      std::string problem;
      try {
        problem = t.check(data);
      } catch (const std::exception& ex) {
        problem = std::string("unexpected exception: ") + ex.what();
      }
      EXPECT_EQ(problem, "");
      ++checked;
    }
  }
  EXPECT_GE(checked, 5u * 40u);
}
