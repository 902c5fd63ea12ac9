// Output problems are one clear line (exit 3) naming the path and the cause,
// checked before any computing, and never leave a temporary file or a file
// that passes for complete: a folder that cannot be created, a file in the way,
// a read-only file system (EROFS, a read-only tmpfs), a full disk (a small
// tmpfs: ENOSPC) and a file-size limit (RLIMIT_FSIZE: EFBIG), a full stdout.
// Mounting needs root (CI runs as root); without it those tests are skipped.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/io/output.hpp"
#include "biped/io/process.hpp"

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;
using Args = std::vector<std::string>;

class OutputFailure : public ::testing::Test {
 protected:
  void SetUp() override { root_ = fresh_test_dir("biped-output"); }
  void TearDown() override {
    for (const auto& m : mounts_) ::umount2(m.c_str(), MNT_DETACH);
    fs::remove_all(root_);
  }
  CliResult cli(const Args& args, CliOptions o = {}) {
    o.cwd = root_;
    return run_cli(args, o);
  }
  // A tmpfs of `size` at root_/name; false (the test skips) when mounting is not permitted.
  bool mount_tmpfs(const std::string& name, const std::string& size, bool read_only = false) {
    const fs::path p = root_ / name;
    fs::create_directories(p);
    if (::mount("tmpfs", p.c_str(), "tmpfs", read_only ? MS_RDONLY : 0, ("size=" + size).c_str()) != 0) {
      skip_reason_ = "cannot mount a tmpfs (" + std::string(std::strerror(errno)) + "; needs root)";
      return false;
    }
    mounts_.push_back(p);
    return true;
  }
  // The temporary files write_file_atomic left under dir (there must be none).
  std::vector<std::string> temporaries(const fs::path& dir) const {
    std::vector<std::string> v;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); ++it) {
      const std::string n = it->path().filename().string();
      if (n.find(".tmp.") != std::string::npos || n.rfind(".biped-probe.", 0) == 0) v.push_back(n);
    }
    return v;
  }
  // Exit 3 and exactly one line on stderr holding every needle.
  static void expect_output_error(const CliResult& r, std::initializer_list<std::string> needles) {
    EXPECT_EQ(r.code, 3) << r.out << r.err;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
  }

  fs::path root_;
  std::vector<fs::path> mounts_;
  std::string skip_reason_;
};

TEST_F(OutputFailure, AFileInTheWay) {
  std::ofstream(root_ / "file") << "x\n";
  expect_output_error(cli({"reproduce", "--no-plots", "--out", "file"}),
                      {"biped: error: file: exists and is not a directory"});
  expect_output_error(cli({"reproduce", "--no-plots", "--out", "file/sub"}),
                      {"biped: error: file: is not a directory (in the output path file/sub)"});
  expect_output_error(cli({"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "1", "--out", "file"}),
                      {"file: exists and is not a directory"});
  expect_output_error(cli({"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "2", "--compare-blend", "0.4",
                           "--out", "file/sub"}),
                      {"file: is not a directory"});
  expect_output_error(cli({"run", (kSource / "scenarios/paper.yaml").string(), "--out", "file"}),
                      {"file: exists and is not a directory"});
}

TEST_F(OutputFailure, TheFolderIsCheckedBeforeComputing) {
  // A walk of 5000 steps takes about a minute (and stays within the loader's
  // 1e7-step bound): exit 3 within seconds means nothing was computed.
  std::ifstream in(kSource / "scenarios/walk.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("steps: 50"), 9, "steps: 5000");
  text.replace(text.find("max_time_s: 60"), 14, "max_time_s: 5000\n  record_every: 10");
  std::ofstream(root_ / "long.yaml") << text;
  std::ofstream(root_ / "file") << "x\n";
  CliOptions o;
  o.wrapper = {"timeout", "20"};
  expect_output_error(cli({"walk", "long.yaml", "--quiet", "--out", "file"}, o),
                      {"file: exists and is not a directory"});
}

TEST_F(OutputFailure, ReadOnlyFileSystem) {
  if (!mount_tmpfs("ro", "64k", true)) GTEST_SKIP() << skip_reason_;
  expect_output_error(cli({"reproduce", "--no-plots", "--out", "ro"}),
                      {"biped: error: ro: cannot write to the output directory (Read-only file system)"});
  expect_output_error(cli({"reproduce", "--no-plots", "--out", "ro/new"}),
                      {"ro/new: cannot create the output directory (Read-only file system)"});
  EXPECT_TRUE(fs::is_empty(root_ / "ro"));
}

TEST_F(OutputFailure, PlotIntoAReadOnlyRun) {
  ASSERT_EQ(cli({"reproduce", "--no-plots", "--out", "run"}).code, 0);
  if (!mount_tmpfs("run/figures", "64k", true)) GTEST_SKIP() << skip_reason_;
  expect_output_error(cli({"plot", "run"}), {"run/figures", "Read-only file system"});
}

TEST_F(OutputFailure, FullDisk) {
  // 1 MB: ctc.csv (~0.5 MB) fits, smc.csv does not.
  if (!mount_tmpfs("disk", "1m")) GTEST_SKIP() << skip_reason_;
  const auto r = cli({"reproduce", "--no-plots", "--out", "disk/run"});
  expect_output_error(r, {"biped: error: disk/run/smc.csv: cannot write (No space left on device)"});
  EXPECT_EQ(temporaries(root_ / "disk"), std::vector<std::string>{});
  // What is there is complete; the summary (written last) is not, so the folder is no finished run.
  const std::string ctc = slurp(root_ / "disk/run/ctc.csv");
  EXPECT_EQ(std::count(ctc.begin(), ctc.end(), '\n'), 602) << "ctc.csv is not complete";
  EXPECT_FALSE(fs::exists(root_ / "disk/run/smc.csv"));
  EXPECT_FALSE(fs::exists(root_ / "disk/run/summary.json"));
  const auto p = cli({"plot", "disk/run"});
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_NE(p.err.find("disk/run/summary.json: not found"), std::string::npos) << p.err;
}

TEST_F(OutputFailure, FullDiskForTheFigures) {
  ASSERT_EQ(cli({"reproduce", "--no-plots", "--out", "run"}).code, 0);
  if (!mount_tmpfs("run/figures", "16k")) GTEST_SKIP() << skip_reason_;
  expect_output_error(cli({"plot", "run"}), {"biped: error: run/figures/", "(No space left on device)"});
  EXPECT_EQ(temporaries(root_ / "run"), std::vector<std::string>{});
}

TEST_F(OutputFailure, FileSizeLimit) {
  if (biped::io::find_executable("prlimit").empty()) GTEST_SKIP() << "prlimit (util-linux) not on PATH";
  CliOptions o;
  o.wrapper = {"prlimit", "--fsize=100000", "--"};  // set in the child before biped runs
  for (const Args& args : {Args{"reproduce", "--no-plots", "--out", "run"},
                           Args{"run", (kSource / "scenarios/paper.yaml").string(), "--no-plots", "--out", "run"},
                           Args{"walk", (kSource / "scenarios/walk.yaml").string(), "--steps", "3", "--out", "run"}}) {
    SCOPED_TRACE(args[0]);
    const auto r = cli(args, o);
    expect_output_error(r, {"biped: error: run/", ": cannot write (File too large)"});
    EXPECT_EQ(temporaries(root_ / "run"), std::vector<std::string>{});
    EXPECT_FALSE(fs::exists(root_ / "run/summary.json"));
  }
}

TEST_F(OutputFailure, ARerunThatFailsLeavesNoSummary) {
  // A complete run, then a rerun into the same folder that cannot write its CSVs:
  // the old summary must not describe the new, half-written folder.
  ASSERT_EQ(cli({"reproduce", "--no-plots", "--out", "run"}).code, 0);
  ASSERT_TRUE(fs::exists(root_ / "run/summary.json"));
  CliOptions o;
  o.wrapper = {"prlimit", "--fsize=100000", "--"};
  if (biped::io::find_executable("prlimit").empty()) GTEST_SKIP() << "prlimit (util-linux) not on PATH";
  expect_output_error(cli({"reproduce", "--no-plots", "--out", "run"}, o), {"File too large"});
  EXPECT_FALSE(fs::exists(root_ / "run/summary.json"));
  EXPECT_EQ(cli({"plot", "run"}).code, 2);
}

TEST_F(OutputFailure, FullStdout) {
  CliOptions o;
  o.stdout_path = "/dev/full";
  for (const Args& args :
       {Args{"model", "--theta", "0,0,0,0,0"}, Args{"gait", "--t", "0.3"},
        Args{"validate", "--resolved", (kSource / "scenarios/paper.yaml").string()},
        Args{"reproduce", "--json", "--no-plots", "--out", "run"},
        Args{"run", (kSource / "scenarios/no_uncertainty.yaml").string(), "--json", "--no-plots", "--out", "run2"},
        Args{"--version"}}) {
    SCOPED_TRACE(args[0]);
    expect_output_error(cli(args, o), {"biped: error: stdout: cannot write (No space left on device)"});
  }
}

}  // namespace
