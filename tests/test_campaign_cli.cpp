// `biped mc` / `biped mc-merge` as a user meets them (docs/MONTE_CARLO.md):
// a real SIGINT / SIGTERM at a random moment, then --resume, gives samples.csv
// and statistics byte-identical to an uninterrupted run; a second SIGINT exits
// at once leaving only complete files under final names (and resume copes with
// a cut last line); option values get our own one-line messages; the output
// folder is checked first and a new campaign never mixes with another's files;
// thread creation failure; mc-merge's checks. Campaigns are short (0.05-0.3 s
// of simulated time per sample), so the file runs in about 10 s.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "biped/campaign/campaign.hpp"

// Under AddressSanitizer (the asan preset) an address-space limit cannot be set.
#if defined(__SANITIZE_ADDRESS__)
#define BIPED_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BIPED_TEST_ASAN 1
#endif
#endif

namespace fs = std::filesystem;
using namespace std::chrono_literals;

extern char** environ;

namespace {

// Under AddressSanitizer every sample takes ~10x longer: fewer samples give the
// signals the same window and keep the sanitizer stage of CI short.
#if defined(__SANITIZE_ADDRESS__)
#define BIPED_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BIPED_TEST_SANITIZED 1
#endif
#endif
#ifdef BIPED_TEST_SANITIZED
#define BIPED_SHORT_RUNS "120"
constexpr unsigned kShortRuns = 120;
#define BIPED_SLOW_DURATION "0.2"
#else
#define BIPED_SHORT_RUNS "2000"
constexpr unsigned kShortRuns = 2000;
#define BIPED_SLOW_DURATION "0.6"
#endif

// 2000 samples (120 under ASan): ~0.3 s on 2 threads in lanes, long enough for a
// signal sent up to 0.1 s after the first row to find the campaign running, short for CI.
const char* kShort = R"(
name: short
campaign: {runs: )" BIPED_SHORT_RUNS R"(, seed: 3}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
  torso_mass_amplitude: {uniform: [0, 0.4]}
sim: {duration_s: 0.3}
)";
// 8 samples of ~0.3 s each (h = 10 us), two groups of four where the samples
// run in lanes (sim/batch.hpp): a signal sent as a sample (or a group) starts
// arrives long before it can end.
const char* kSlow = R"(
name: slow
campaign: {runs: 8, seed: 5}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
sim: {dt_s: 0.00001, record_every: 100, duration_s: )" BIPED_SLOW_DURATION R"(}
)";
// 6 samples of 0.05 s, for the option and merge checks.
const char* kTiny = R"(
name: tiny
campaign: {runs: 6, seed: 11}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
sim: {duration_s: 0.05}
)";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::size_t lines_of(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// The CLI as a child process, its stdout and stderr in files beside `log`.
class Cli {
 public:
  Cli(const std::vector<std::string>& args, const fs::path& log, const std::vector<std::pair<int, rlim_t>>& limits = {})
      : out_(log.string() + ".out"), err_(log.string() + ".err") {
    std::vector<std::string> argv = {BIPED_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {  // the child: limits, redirections, exec (async-signal-safe calls only)
      for (const auto& [res, v] : limits) {
        const rlimit lim{v, v};
        ::setrlimit(res, &lim);
      }
      const int o = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o >= 0 && e >= 0 && ::dup2(o, 1) >= 0 && ::dup2(e, 2) >= 0) ::execve(cargv[0], cargv.data(), environ);
      ::_exit(127);
    }
  }
  ~Cli() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  // The exit code (128 + signal when killed by one); -1 after 60 s.
  int wait() {
    for (int i = 0; i < 6000; ++i) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        reaped_ = true;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  std::string err() const { return slurp(err_); }
  std::string out() const { return slurp(out_); }

 private:
  std::string out_, err_;
  pid_t pid_ = -1;
  bool reaped_ = false;
};

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::vector<std::string>& args, const fs::path& log) {
  Cli p(args, log);
  const int code = p.wait();
  return {code, p.out(), p.err()};
}

// Waits until `pred` holds (polling every millisecond), at most 30 s.
bool wait_for(const std::function<bool()>& pred) {
  for (int i = 0; i < 30000; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

nlohmann::json summary_of(const fs::path& dir) { return nlohmann::json::parse(slurp(dir / "summary.json")); }

// What a stopped campaign's summary says (its rows are those on disk).
void set_status_interrupted(const fs::path& dir) {
  auto j = nlohmann::ordered_json::parse(slurp(dir / "summary.json"));
  j["campaign"]["status"] = "interrupted";
  write(dir / "summary.json", j.dump(2) + "\n");
}

// The files of a folder, by name (to check that nothing but complete outputs is left).
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

class CampaignCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("biped_test_campaign_cli_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    write(root_ / "short.yaml", kShort);
    write(root_ / "slow.yaml", kSlow);
    write(root_ / "tiny.yaml", kTiny);
  }
  // The uninterrupted run of `name` ("short", "slow") that interrupted runs are
  // compared with, made on first use (ctest runs each test in its own process).
  static fs::path reference(const std::string& name) {
    const fs::path ref = root_ / (name + "_ref");
    if (!fs::exists(ref / "summary.json")) {
      EXPECT_EQ(
          run({"mc", file(name), "--threads", "2", "--no-plots", "--out", ref.string()}, root_ / (name + "_ref")).code,
          0);
    }
    return ref;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static std::string file(const std::string& name) { return (root_ / (name + ".yaml")).string(); }
  static std::string dir(const std::string& name) { return (root_ / name).string(); }

  // Interrupts `biped mc short.yaml` with `sig` a random 0-100 ms after its
  // first row is on disk; returns the exit code.
  static int interrupted_short_run(const std::string& out, int sig, const std::string& threads) {
    Cli p({"mc", file("short"), "--threads", threads, "--no-plots", "--out", out},
          root_ / (fs::path(out).filename().string() + "_log"));
    const fs::path partial = fs::path(out) / "samples.partial.csv";
    EXPECT_TRUE(wait_for([&] { return lines_of(partial) >= 2; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 100)(rng_)));
    p.signal(sig);
    return p.wait();
  }

  // After a graceful stop: samples.csv is a prefix of the reference, the summary says so.
  static void expect_interrupted_prefix(const fs::path& out) {
    EXPECT_EQ(names_in(out),
              (std::vector<std::string>{".biped-outputs.json", "resume.json", "samples.csv", "summary.json"}));
    const auto s = summary_of(out);
    EXPECT_EQ(s["campaign"]["status"], "interrupted");
    const std::uint64_t done = s["campaign"]["samples_done"];
    EXPECT_LT(done, kShortRuns);
    EXPECT_EQ(s["campaign"]["samples_total"], kShortRuns);
    EXPECT_EQ(s["statistics"]["samples"], done);
    EXPECT_EQ(lines_of(out / "samples.csv"), done + 1);
    const std::string ref = slurp(reference("short") / "samples.csv"), got = slurp(out / "samples.csv");
    EXPECT_EQ(ref.compare(0, got.size(), got), 0) << "not a prefix of the uninterrupted samples.csv";
  }

  static void expect_equal_to_reference(const fs::path& out, const std::string& name) {
    const fs::path ref = reference(name);
    EXPECT_EQ(slurp(out / "samples.csv"), slurp(ref / "samples.csv"));
    const auto s = summary_of(out), r = summary_of(ref);
    EXPECT_EQ(s["campaign"]["status"], "complete");
    EXPECT_EQ(s["statistics"].dump(), r["statistics"].dump());
    EXPECT_FALSE(fs::exists(out / "samples.partial.csv"));
  }

  static fs::path root_;
  static std::mt19937 rng_;
};
fs::path CampaignCli::root_;
std::mt19937 CampaignCli::rng_{std::random_device{}()};

}  // namespace

TEST_F(CampaignCli, SigintThenResumeEqualsAnUninterruptedRun) {
  const std::string out = dir("int");
  ASSERT_EQ(interrupted_short_run(out, SIGINT, "2"), 130);
  expect_interrupted_prefix(out);
  // A new campaign into this folder would lose the work: refused, with the way on.
  const Result again = run({"mc", file("short"), "--no-plots", "--out", out}, root_ / "again");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("holds an unfinished Monte Carlo campaign (status interrupted) written by biped mc: "
                           "continue it with `biped mc --resume " +
                           out),
            std::string::npos)
      << again.err;
  // Resumed on another thread count: the same bytes and the same statistics.
  const Result r = run({"mc", "--resume", out, "--threads", "1", "--no-plots"}, root_ / "resume");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_equal_to_reference(out, "short");
  const Result done = run({"mc", "--resume", out}, root_ / "done");
  EXPECT_EQ(done.code, 0);
  EXPECT_NE(done.out.find(fmt::format("the campaign is complete ({} samples): nothing to resume", kShortRuns)),
            std::string::npos)
      << done.out;
}

TEST_F(CampaignCli, SigtermExits143AndResumes) {
  const std::string out = dir("term");
  ASSERT_EQ(interrupted_short_run(out, SIGTERM, "1"), 143);
  expect_interrupted_prefix(out);
  ASSERT_EQ(run({"mc", "--resume", out, "--threads", "2", "--no-plots"}, root_ / "tresume").code, 0);
  expect_equal_to_reference(out, "short");
}

TEST_F(CampaignCli, SecondSigintExitsAtOnceAndResumeDropsACutLine) {
  const fs::path out = dir("hard");
  const fs::path partial = out / "samples.partial.csv";
  std::size_t rows_at_signal = 0;
  {
    Cli p({"mc", file("slow"), "--threads", "1", "--no-plots", "--out", out.string()}, root_ / "hard");
    // The first row (or group of rows) is on disk: the next sample (or group) has just started and needs ~0.3 s.
    ASSERT_TRUE(wait_for([&] { return lines_of(partial) >= 2; }));
    // A group's rows reach the file one write each: the count is taken once no
    // row has come for 0.1 s (the next group needs at least ~0.3 s).
    rows_at_signal = lines_of(partial);
    for (int i = 0; i < 100; ++i) {
      std::this_thread::sleep_for(100ms);
      const std::size_t now = lines_of(partial);
      if (now == rows_at_signal) break;
      rows_at_signal = now;
    }
    p.signal(SIGINT);
    ASSERT_TRUE(wait_for([&] { return p.err().find("stopping:") != std::string::npos; })) << p.err();
    p.signal(SIGINT);
    EXPECT_EQ(p.wait(), 130);
  }
  // It did not wait for sample 1 to end (a graceful stop would have written
  // samples.csv and summary.json), and left only complete files under final
  // names: the rows stay in the in-progress file.
  EXPECT_EQ(names_in(out), (std::vector<std::string>{".biped-outputs.json", "resume.json", "samples.partial.csv"}));
  EXPECT_EQ(lines_of(partial), rows_at_signal);
  EXPECT_LT(rows_at_signal, 9u);
  // A process killed while writing leaves half a line: resume drops it and redoes that sample.
  const std::string ref = slurp(reference("slow") / "samples.csv");
  const std::size_t second_row = ref.find('\n', ref.find('\n') + 1) + 1;
  write(partial, ref.substr(0, second_row + 40));
  const Result r = run({"mc", "--resume", out.string(), "--no-plots"}, root_ / "hresume");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_equal_to_reference(out, "slow");
}

TEST_F(CampaignCli, ResumeRefusesAChangedCampaignFile) {
  const fs::path f = root_ / "changing.yaml";
  write(f, kTiny);
  const std::string out = dir("changing");
  ASSERT_EQ(run({"mc", f.string(), "--no-plots", "--out", out}, root_ / "chg").code, 0);
  write(f, std::string(kTiny) + "# edited\n");
  const Result r = run({"mc", "--resume", out}, root_ / "chg2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(fs::canonical(f).string() + ": changed since the campaign in " + out + " started (sha256 "),
            std::string::npos)
      << r.err;
  const Result bad = run({"mc", "--resume", out, "--runs", "5"}, root_ / "chg3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--resume: --runs cannot be given"), std::string::npos) << bad.err;
}

// Robots that fail are a campaign's data: exit 0 once it ran to its end, 1 only
// with --fail-on-failed-sample (a walking campaign whose robots slipped exited 1).
TEST_F(CampaignCli, FailedRobotsAreDataNotAnExitCode) {
  const fs::path f = root_ / "failing.yaml";
  write(f, std::string(kTiny) + "controllers:\n  - {name: st, kind: super_twisting, super_twisting: {k1: 1e300}}\n");
  const Result r = run({"mc", f.string(), "--no-plots", "--out", dir("failing")}, root_ / "fail1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(summary_of(dir("failing"))["statistics"]["controllers"]["st"]["failures"], 6);
  const Result strict =
      run({"mc", f.string(), "--no-plots", "--fail-on-failed-sample", "--out", dir("failing2")}, root_ / "fail2");
  EXPECT_EQ(strict.code, 1) << strict.err;
}

// The rows to resume from are a regular file: a device under their name is refused
// at once, naming it (/dev/zero gave "filesystem error", exit 1).
TEST_F(CampaignCli, ResumeRefusesADeviceUnderTheRowsName) {
  const std::string out = dir("device");
  ASSERT_EQ(run({"mc", file("tiny"), "--no-plots", "--out", out}, root_ / "dev").code, 0);
  set_status_interrupted(out);
  for (const char* rows : {"samples.partial.csv", "samples.csv"}) {
    fs::remove(fs::path(out) / "samples.csv");
    fs::remove(fs::path(out) / "samples.partial.csv");
    fs::create_symlink("/dev/zero", fs::path(out) / rows);
    const Result r = run({"mc", "--resume", out}, root_ / "dev2");
    EXPECT_EQ(r.code, 2) << rows << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(rows) + ": is not a regular file"), std::string::npos) << r.err;
  }
}

TEST_F(CampaignCli, OptionValuesGetOneClearLine) {
  const std::string out = dir("opts");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--runs", "0"}, "--runs: must be an integer in 1..1000000000 (digits only), got '0'"},
      {{"--runs", "1000000001"}, "--runs: must be an integer in 1..1000000000 (digits only), got '1000000001'"},
      {{"--runs", "-5"}, "--runs: must be an integer in 1..1000000000 (digits only), got '-5'"},
      {{"--runs", "1e3"}, "--runs: must be an integer in 1..1000000000 (digits only), got '1e3'"},
      {{"--threads", "0"}, "--threads: must be an integer in 1..256 (digits only), got '0'"},
      {{"--threads", "1000"}, "--threads: must be an integer in 1..256 (digits only), got '1000'"},
      {{"--seed", " -1"}, "--seed: must be an integer in 0..18446744073709551615 (digits only), got ' -1'"},
      {{"--seed", "-1"}, "--seed: must be an integer in 0..18446744073709551615 (digits only), got '-1'"},
      {{"--seed", "7 "}, "--seed: must be an integer in 0..18446744073709551615 (digits only), got '7 '"},
      {{"--seed", "+7"}, "--seed: must be an integer in 0..18446744073709551615 (digits only), got '+7'"},
      {{"--seed", "18446744073709551616"},
       "--seed: must be an integer in 0..18446744073709551615 (digits only), got '18446744073709551616'"},
      {{"--sample", "6"}, "--sample: must be an integer in 0..5 (digits only), got '6'"},
      {{"--shard", "7/10"}, "--shard 7/10: holds no sample of a campaign of 6 runs (i must be < runs)"},
      {{"--shard", "2/2"}, "--shard: must be i/N with 0 <= i < N (digits only), got '2/2'"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> a = {"mc", file("tiny"), "--no-plots", "--out", out};
    a.insert(a.end(), args.begin(), args.end());
    const Result r = run(a, root_ / "opt");
    EXPECT_EQ(r.code, 2) << args[0] << " " << args[1];
    EXPECT_EQ(r.err, "biped: " + message + "\n");
    EXPECT_FALSE(fs::exists(out)) << "nothing is written for bad input";
  }
  const Result max_seed = run(
      {"mc", file("tiny"), "--seed", "18446744073709551615", "--runs", "2", "--no-plots", "--out", out}, root_ / "opt");
  EXPECT_EQ(max_seed.code, 0) << max_seed.err;
  EXPECT_EQ(summary_of(out)["campaign"]["seed"], 18446744073709551615ull);
}

TEST_F(CampaignCli, OutputFolderIsCheckedFirstAndOldOutputsCleared) {
  // A file where the folder should be: exit 3 before any sample runs.
  const fs::path blocker = root_ / "blocker";
  write(blocker, "x");
  const Result r = run({"mc", file("short"), "--no-plots", "--out", blocker.string()}, root_ / "blk");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "biped: error: " + blocker.string() + ": exists and is not a directory\n");

  // A finished campaign's outputs are replaced, nothing else in the folder is touched.
  const fs::path out = root_ / "reuse";
  ASSERT_EQ(run({"mc", file("tiny"), "--no-plots", "--out", out.string()}, root_ / "reuse1").code, 0);
  fs::create_directories(out / "figures");
  write(out / "figures" / "max_abs_error_0.png", "an old figure");
  write(out / "notes.txt", "mine");
  ASSERT_EQ(run({"mc", file("tiny"), "--runs", "2", "--no-plots", "--out", out.string()}, root_ / "reuse2").code, 0);
  EXPECT_FALSE(fs::exists(out / "figures" / "max_abs_error_0.png"));
  EXPECT_EQ(slurp(out / "notes.txt"), "mine");
  EXPECT_EQ(lines_of(out / "samples.csv"), 3u);
  // Another command's folder (a run's summary.json) is refused, and nothing in it is touched.
  const fs::path runlike = root_ / "runlike";
  fs::create_directories(runlike);
  write(runlike / "summary.json", "{\"scenario\": \"paper\"}\n");
  const Result refused =
      run({"mc", file("tiny"), "--runs", "2", "--no-plots", "--out", runlike.string()}, root_ / "runlike");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("holds a run's outputs; biped mc writes a Monte Carlo campaign"), std::string::npos)
      << refused.err;
  EXPECT_EQ(slurp(runlike / "summary.json"), "{\"scenario\": \"paper\"}\n");
}

TEST_F(CampaignCli, OneCompletedRunHasNoSpread) {
  const fs::path out = root_ / "one";
  const Result r = run({"mc", file("tiny"), "--runs", "1", "--no-plots", "--out", out.string()}, root_ / "one");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(1 completed run: std and the 95% interval need at least 2; shown as -)"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  const auto m = summary_of(out)["statistics"]["controllers"]["ctc"]["metrics"]["max_abs_error[0]"];
  EXPECT_TRUE(m["std"].is_null());
  EXPECT_TRUE(m["ci95"].is_null());
  EXPECT_TRUE(m["mean"].is_number());
}

TEST_F(CampaignCli, ThreadCreationFailureRunsOnFewerThreads) {
#if defined(BIPED_TEST_ASAN)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: no address-space limit here";
#endif
  // Each thread's stack is RLIMIT_STACK (256 MB) of a 1.5 GB address space: a
  // few threads start, the rest cannot. The campaign runs on those, same rows.
  const fs::path out = root_ / "threads";
  Cli p({"mc", file("short"), "--runs", "300", "--threads", "256", "--no-plots", "--out", out.string()}, root_ / "thr",
        {{RLIMIT_STACK, 256u << 20}, {RLIMIT_AS, 1500ull << 20}});
  ASSERT_EQ(p.wait(), 0) << p.err();
  EXPECT_NE(p.err().find("biped mc: warning: could start only "), std::string::npos) << p.err();
  const std::string ref = slurp(reference("short") / "samples.csv");
  const std::string got = slurp(out / "samples.csv");
  EXPECT_EQ(ref.compare(0, got.size(), got), 0);
  EXPECT_EQ(lines_of(out / "samples.csv"), 301u);
}

TEST_F(CampaignCli, MergeChecksItsInputs) {
  const fs::path a = root_ / "ma", b = root_ / "mb";
  ASSERT_EQ(run({"mc", file("tiny"), "--shard", "0/2", "--no-plots", "--out", a.string()}, root_ / "ma").code, 0);
  ASSERT_EQ(run({"mc", file("tiny"), "--shard", "1/2", "--no-plots", "--out", b.string()}, root_ / "mb").code, 0);
  auto merge = [&](const std::vector<fs::path>& dirs, const fs::path& out) {
    std::vector<std::string> args = {"mc-merge", "--no-plots", "--out", out.string()};
    for (const auto& d : dirs) args.push_back(d.string());
    return run(args, root_ / "merge");
  };
  const fs::path m = root_ / "merged";
  ASSERT_EQ(merge({a, b}, m).code, 0);
  EXPECT_EQ(summary_of(m)["campaign"]["status"], "complete");

  auto copy_of = [&](const fs::path& from, const std::string& name) {
    const fs::path to = root_ / name;
    fs::remove_all(to);
    fs::copy(from, to, fs::copy_options::recursive);
    return to;
  };
  auto expect_refused = [&](const std::vector<fs::path>& dirs, const std::string& message) {
    const Result r = merge(dirs, root_ / "mout");
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  };
  // --out is an input, under another spelling: it would be overwritten.
  {
    const Result r = merge({a, b}, a / ".");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("is the input shard " + a.string()), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(a / "samples.csv"));
  }
  // Every shard needs its summary.json.
  const fs::path nosum = copy_of(b, "nosum");
  fs::remove(nosum / "summary.json");
  expect_refused({a, nosum}, (nosum / "summary.json").string() + ": cannot open the file (No such file or directory)");
  // A shard of a different campaign file (another gain: another hash).
  const fs::path other = root_ / "other.yaml";
  write(other, std::string(kTiny) + "controllers:\n  - {name: ctc, kind: ctc, ctc: {kp: 900, kd: 500}}\n");
  const fs::path ob = root_ / "ob";
  ASSERT_EQ(run({"mc", other.string(), "--shard", "1/2", "--no-plots", "--out", ob.string()}, root_ / "ob").code, 0);
  expect_refused({a, ob}, "campaign.file_sha256 (the campaign file's content)");
  // Non-finite metrics of a completed run, and an overflowing number.
  const fs::path nan = copy_of(b, "nan");
  std::string text = slurp(nan / "samples.csv");
  const std::size_t row = text.find('\n') + 1;
  const std::size_t status = text.find(",completed,", row) + 11;
  write(nan / "samples.csv", text.substr(0, status) + "nan" + text.substr(text.find(',', status)));
  expect_refused({a, nan}, (nan / "samples.csv").string() + ":2: column ");
  expect_refused({a, nan}, "a completed run's metric must be a finite number, got 'nan'");
  write(nan / "samples.csv", text.substr(0, status) + "1e999" + text.substr(text.find(',', status)));
  expect_refused({a, nan}, "out of the range of a double: '1e999'");
  // A summary that is not JSON: file, line and column.
  const fs::path badjson = copy_of(b, "badjson");
  write(badjson / "summary.json", "{\n  \"campaign\": ,\n}\n");
  expect_refused({a, badjson}, (badjson / "summary.json").string() + ":2:15: not valid JSON: ");
  // An interrupted shard, an empty one, the same shard twice.
  const fs::path intr = copy_of(b, "intr");
  std::string sj = slurp(intr / "summary.json");
  sj.replace(sj.find("\"complete\""), 10, "\"interrupted\"");
  write(intr / "summary.json", sj);
  expect_refused({a, intr}, "campaign.status is 'interrupted', not 'complete'");
  const fs::path empty = copy_of(b, "empty");
  write(empty / "samples.csv", text.substr(0, row));
  expect_refused({a, empty}, (empty / "samples.csv").string() + ": no samples");
  expect_refused({a, copy_of(a, "a2")}, "are both shard 0/2");
  // A merged result is not a shard.
  expect_refused({m}, "campaign.shard: must be i/N");
}
