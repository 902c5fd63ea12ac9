#pragma once
// Running the `biped` CLI from the tests: an argument vector through
// io::run_process (posix_spawn), never a shell, so a test's paths reach biped
// byte for byte and no test can itself run a command hidden in a name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "biped/io/process.hpp"

namespace biped::test_support {

struct CliResult {
  int code = -1;
  std::string out, err;  // stdout, stderr
};

struct CliOptions {
  std::filesystem::path cwd;          // empty: the test's
  std::filesystem::path stdout_path;  // e.g. /dev/full; empty: captured into CliResult::out
  std::vector<std::string> wrapper;   // run as wrapper... BIPED_CLI args... (e.g. prlimit --fsize=N --)
};
inline CliOptions in_folder(std::filesystem::path cwd) {
  CliOptions o;
  o.cwd = std::move(cwd);
  return o;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline CliResult run_cli(const std::vector<std::string>& args, const CliOptions& o = {}) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  std::vector<std::string> argv = o.wrapper;
  argv.push_back(BIPED_CLI);
  argv.insert(argv.end(), args.begin(), args.end());
  const fs::path out_file =
      o.stdout_path.empty() ? fs::temp_directory_path() /
                                  ("biped-test-stdout-" + std::to_string(::getpid()) + "-" + std::to_string(counter++))
                            : o.stdout_path;
  io::ProcessOptions po;
  po.cwd = o.cwd;
  po.stdout_path = out_file;
  const io::ProcessResult r = io::run_process(argv, po);
  CliResult c{r.exit_code, "", r.output};
  if (o.stdout_path.empty()) {
    c.out = slurp(out_file);
    fs::remove(out_file);
  }
  return c;
}

// A fresh, empty folder for the running test: TMP/<prefix>-<test name>-<pid>.
inline std::filesystem::path fresh_test_dir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto d =
      std::filesystem::temp_directory_path() / (prefix + "-" + info->name() + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Writes text to p, bytes as given (a test's input file).
inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Turns the complete campaign in dir into one stopped hard after `rows` rows: its
// samples.partial.csv (the header, the rows and 5 bytes of the next), no samples.csv
// or summary.json.
inline void simulate_hard_stop(const std::filesystem::path& dir, std::size_t rows);

// The lines of s (without the newlines); a last line without '\n' counts.
inline std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

// `biped mc FILE` at 1 and 2 threads and as two shards merged by mc-merge, into d/t1, d/t2,
// d/s0, d/s1 and d/m: every samples.csv the same (a campaign's random streams are per sample).
// `one` gets the 1-thread samples.csv. Fatal failures: call under ASSERT_NO_FATAL_FAILURE.
inline void simulate_hard_stop(const std::filesystem::path& dir, std::size_t rows) {
  const auto lines = lines_of(slurp(dir / "samples.csv"));
  std::string partial;
  for (std::size_t i = 0; i <= rows; ++i) partial += lines.at(i) + "\n";
  partial += lines.at(rows + 1).substr(0, 5);
  std::filesystem::remove(dir / "samples.csv");
  std::filesystem::remove(dir / "summary.json");
  write_text(dir / "samples.partial.csv", partial);
}

inline void expect_samples_identical_across_threads_and_shards(const std::filesystem::path& d, const std::string& f,
                                                               std::string& one) {
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--threads", "1", "--out", (d / "t1").string()}).code, 0);
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--threads", "2", "--out", (d / "t2").string()}).code, 0);
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--threads", "2", "--shard", "0/2", "--out", (d / "s0").string()}).code, 0);
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--threads", "1", "--shard", "1/2", "--out", (d / "s1").string()}).code, 0);
  ASSERT_EQ(
      run_cli({"mc-merge", "--no-plots", "--out", (d / "m").string(), (d / "s0").string(), (d / "s1").string()}).code,
      0);
  one = slurp(d / "t1" / "samples.csv");
  EXPECT_EQ(one, slurp(d / "t2" / "samples.csv"));
  EXPECT_EQ(one, slurp(d / "m" / "samples.csv"));
}

}  // namespace biped::test_support
