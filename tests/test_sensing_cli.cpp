// The sensing:, actuation: and campaign.sweep: keys as a user meets them:
// every bad value named with exit 2 and nothing written; noisy campaigns
// identical for every thread count and sharding (mc-merge); a sweep's
// per-value statistics, margins and fragility figure in summary.json and
// figures/; a resumed sweep equal to an uninterrupted one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "biped/io/gnuplot.hpp"
#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::expect_samples_identical_across_threads_and_shards;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;
using biped::test_support::slurp;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// 12 robots, 50 ms each at 1 kHz sampled, noise on q, dq and the torque.
const char* kNoisy = R"(name: noisy
campaign: {runs: 12, seed: 4}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
sim: {mode: sampled, duration_s: 0.05}
sensing: {q_noise_std_rad: 1e-4, dq_noise_std_radps: 1e-2, counts_per_rev: 4096}
actuation: {torque_noise_std_Nm: 0.5, time_constant_s: 0.001}
controllers: [{kind: ctc}, {kind: smc}]
)";

// 6 robots at three delays (18 samples).
const char* kSweep = R"(name: sweep
campaign:
  runs: 6
  seed: 2
  sweep: {key: sensing.delay_s, values: [0, 0.001, 0.003]}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
sim: {mode: sampled, duration_s: 0.05}
controllers: [{kind: smc}, {name: ctc_matched, kind: ctc, ctc: {kp: 1000010, kd: 2500, ki: 20000}}]
)";

TEST(SensingCli, EveryBadValueIsNamedWithExit2) {
  const fs::path d = fresh_test_dir("sensing-cli");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sensing: {count_per_rev: 10}", "sensing.count_per_rev: unknown key"},
      {"sensing: {counts_per_rev: -1}", "sensing.counts_per_rev"},
      {"sensing: {delay_s: 0.0015}", "sensing.delay_s: must be a whole multiple of the sample time"},
      {"sensing: {delay_s: .nan}", "sensing.delay_s"},
      {"sensing: {q_noise_std_rad: [0, 0, .nan, 0, 0]}", "sensing.q_noise_std_rad[2]"},
      {"sensing: {dq_source: estimated}", "sensing.dq_source"},
      {"sensing: {dq_cutoff_hz: 0}", "sensing.dq_cutoff_hz"},
      {"actuation: {rate_limit_Nmps: -5}", "actuation.rate_limit_Nmps"},
      {"actuation: {time_constant_s: .nan}", "actuation.time_constant_s"},
      {"actuation: {coulomb_Nm: [1, 2, 3]}", "actuation.coulomb_Nm"},
      {"actuation: {torque_noise_std_Nm: -1}", "actuation.torque_noise_std_Nm"},
      {"actuation: {bandwidth_hz: 10}", "actuation.bandwidth_hz: unknown key"},
  };
  for (const auto& [yaml, want] : cases) {
    const fs::path f = d / "bad.yaml";
    write(f, "sim: {mode: sampled}\n" + yaml + "\n");
    const auto r = run_cli({"run", f.string(), "--out", (d / "out").string()});
    EXPECT_EQ(r.code, 2) << yaml << "\n" << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << yaml << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << yaml;
  }
  write(d / "cont.yaml", "sensing: {delay_s: 0.001}\n");  // continuous mode
  const auto r = run_cli({"validate", (d / "cont.yaml").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE((r.out + r.err).find("sensing: needs sim.mode: sampled"), std::string::npos) << r.out << r.err;
}

TEST(SensingCli, SweepBadValuesAreNamedWithExit2) {
  const fs::path d = fresh_test_dir("sensing-cli");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sweep: {key: sensing.delay_s, values: [0, 0.0015]}", "campaign.sweep.values[1]: sensing.delay_s"},
      {"sweep: {key: sensing.delay_s, values: []}", "campaign.sweep.values: required"},
      {"sweep: {key: sensing.delay_s, values: [0, 0]}", "campaign.sweep.values[1]: duplicate"},
      {"sweep: {key: sensing.delay_s, values: [.nan]}", "campaign.sweep.values[0]: must be a finite number"},
      {"sweep: {key: sensing.nothing, values: [1]}",
       "campaign.sweep (sensing.nothing = 1): sensing.nothing: not a number key"},
      {"sweep: {key: sim.dt_s, values: [0.001, -1]}",
       "campaign.sweep.values[1]: campaign.sweep (sim.dt_s = -1): sim.dt_s: must be > 0"},
      {"sweep: {keys: sensing.delay_s, values: [1]}", "campaign.sweep.keys: unknown key"},
  };
  for (const auto& [yaml, want] : cases) {
    const fs::path f = d / "bad.yaml";
    write(f, "campaign: {runs: 2, seed: 1, " + yaml + "}\nsim: {mode: sampled}\n");
    const auto r = run_cli({"mc", f.string(), "--out", (d / "out").string()});
    EXPECT_EQ(r.code, 2) << yaml << "\n" << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << yaml << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "out" / "samples.csv")) << yaml;
  }
}

TEST(SensingCli, NoiseIsIdenticalForEveryThreadCountAndSharding) {
  const fs::path d = fresh_test_dir("sensing-cli");
  write(d / "noisy.yaml", kNoisy);
  const std::string f = (d / "noisy.yaml").string();
  std::string one;
  ASSERT_NO_FATAL_FAILURE(expect_samples_identical_across_threads_and_shards(d, f, one));
  // The noise changes the run: the same campaign without it gives other numbers.
  std::string quiet = kNoisy;
  quiet.replace(quiet.find("sensing:"), quiet.find("controllers:") - quiet.find("sensing:"), "");
  write(d / "quiet.yaml", quiet);
  ASSERT_EQ(run_cli({"mc", (d / "quiet.yaml").string(), "--no-plots", "--out", (d / "q").string()}).code, 0);
  EXPECT_NE(one, slurp(d / "q" / "samples.csv"));
}

TEST(SensingCli, SweepHasPerValueStatisticsMarginsAndAFragilityCurve) {
  const fs::path d = fresh_test_dir("sensing-cli");
  write(d / "sweep.yaml", kSweep);
  const auto r = run_cli({"mc", (d / "sweep.yaml").string(), "--threads", "2", "--out", (d / "o").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Sweep of sensing.delay_s"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(d / "o" / "summary.json"));
  EXPECT_EQ(j["campaign"]["samples_total"], 18);
  const auto& sw = j["sweep"];
  EXPECT_EQ(sw["key"], "sensing.delay_s");
  for (const char* c : {"smc", "ctc_matched"}) {
    const auto& pv = sw["controllers"][c]["per_value"];
    ASSERT_EQ(pv.size(), 3u);
    std::uint64_t runs = 0;
    for (const auto& e : pv) {
      runs += e["runs"].get<std::uint64_t>();
      EXPECT_LE(e["success_wilson95"][0].get<double>(), e["success_wilson95"][1].get<double>());
      EXPECT_TRUE(e["metrics"].contains("max_abs_error[0]"));
    }
    EXPECT_EQ(runs, 18u / 3u * 3u);
    EXPECT_TRUE(sw["controllers"][c].contains("margin"));
  }
  // samples.csv: the swept value is the first value column; sample i is robot i / 3 at value i % 3.
  const auto lines = biped::test_support::lines_of(slurp(d / "o" / "samples.csv"));
  ASSERT_EQ(lines.size(), 19u);
  EXPECT_EQ(lines[0].rfind("index,sensing.delay_s,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[2].rfind("1,0.001,", 0), 0u) << lines[2];
  // Common random numbers: robot 1's draw is the same at every value.
  auto field = [](const std::string& l, int k) {
    std::size_t p = 0;
    for (int i = 0; i < k; ++i) p = l.find(',', p) + 1;
    return l.substr(p, l.find(',', p) - p);
  };
  EXPECT_EQ(field(lines[4], 2), field(lines[5], 2));
  EXPECT_EQ(field(lines[4], 2), field(lines[6], 2));
  EXPECT_NE(field(lines[1], 2), field(lines[4], 2));
  if (biped::io::gnuplot::available()) {
    EXPECT_TRUE(fs::exists(d / "o" / "figures" / "fragility.png"));
    EXPECT_TRUE(fs::exists(d / "o" / "figures" / "max_abs_error_0.png"));  // beside the box plots
  }
  EXPECT_TRUE(fs::exists(d / "o" / "figures" / "fragility.gp") || !biped::io::gnuplot::available());
  // mc-merge of a sweep's shards gives the same rows and the same sweep block.
  ASSERT_EQ(
      run_cli({"mc", (d / "sweep.yaml").string(), "--no-plots", "--shard", "0/2", "--out", (d / "s0").string()}).code,
      0);
  ASSERT_EQ(
      run_cli({"mc", (d / "sweep.yaml").string(), "--no-plots", "--shard", "1/2", "--out", (d / "s1").string()}).code,
      0);
  const auto m =
      run_cli({"mc-merge", "--no-plots", "--out", (d / "m").string(), (d / "s0").string(), (d / "s1").string()});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(slurp(d / "o" / "samples.csv"), slurp(d / "m" / "samples.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "m" / "summary.json"))["sweep"], sw);
}

TEST(SensingCli, CompareTakesASweepsMargins) {
  const fs::path d = fresh_test_dir("sensing-cli");
  write(d / "sweep.yaml", kSweep);
  const auto r = run_cli({"compare", (d / "sweep.yaml").string(), "--no-plots", "--out", (d / "c").string()});
  ASSERT_EQ(r.code == 0 || r.code == 1, true) << r.err;  // 1: some sample failed (the campaign's data)
  const std::string md = slurp(d / "c" / "benchmark.md");
  EXPECT_NE(md.find("| sweep | smc | `sensing.delay_s` |"), std::string::npos) << md;
  const auto j = nlohmann::json::parse(slurp(d / "c" / "benchmark.json"));
  const auto mc = nlohmann::json::parse(slurp(d / "c" / "sweep_mc" / "summary.json"));
  for (const auto& row : j["campaign_rows"])
    EXPECT_EQ(row["sweep"]["margin"], mc["sweep"]["controllers"][row["controller"].get<std::string>()]["margin"]);
}

TEST(SensingCli, AResumedSweepEqualsAnUninterruptedOne) {
  const fs::path d = fresh_test_dir("sensing-cli");
  write(d / "sweep.yaml", kSweep);
  const std::string f = (d / "sweep.yaml").string();
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--out", (d / "full").string()}).code, 0);
  ASSERT_EQ(run_cli({"mc", f, "--no-plots", "--out", (d / "cut").string()}).code, 0);
  biped::test_support::simulate_hard_stop(d / "cut", 7);  // 7 rows and a cut eighth
  const auto r = run_cli({"mc", "--resume", (d / "cut").string(), "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(d / "full" / "samples.csv"), slurp(d / "cut" / "samples.csv"));
  const auto a = nlohmann::json::parse(slurp(d / "full" / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(d / "cut" / "summary.json"));
  EXPECT_EQ(a["sweep"], b["sweep"]);
  EXPECT_EQ(a["statistics"], b["statistics"]);
}

}  // namespace
