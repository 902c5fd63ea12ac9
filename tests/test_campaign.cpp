// Monte Carlo campaigns (docs/MONTE_CARLO.md): portable sampling, distribution
// errors with their paths, thread-count independence, shard/merge equivalence,
// and `biped mc --sample K` reproducing row K of the campaign. Small and short
// (0.05 s of simulated time) so the whole file runs in a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "biped/campaign/campaign.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::campaign;

namespace {

const std::string kCli = BIPED_CLI;

const char* kCampaign = R"(
name: mc_test
campaign: {runs: 7, seed: 42}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, {normal: {mean: 2, std: 0.1}}, 2]
  torso_mass_amplitude: {uniform: [0, 0.4]}
  disturbance:
    - {amplitude_Nm: {uniform: [0.2, 0.6]}, omega_radps: {uniform: [5, 15]}, phase_rad: 0}
    - {amplitude_Nm: 0.1, omega_radps: 10, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: 0.2, omega_radps: 10, phase_rad: 0}
    - {amplitude_Nm: 0.2, omega_radps: 10, phase_rad: 1.5707963267948966}
    - {amplitude_Nm: 0.3, omega_radps: 10, phase_rad: 0}
sim: {duration_s: 0.05}
)";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int run_cli(const std::string& args) {
  const std::string cmd = kCli + " " + args + " >/dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("biped_test_campaign_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> problems_of(const std::string& yaml) {
  try {
    campaign_from_yaml(YAML::Load(yaml), "t.yaml");
  } catch (const CampaignError& e) {
    return e.problems();
  }
  return {};
}

bool any_contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x.find(s) != std::string::npos) return true;
  return false;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The rows of a campaign, as run_campaign delivers them (in index order).
std::vector<SampleRow> run_rows(const Campaign& c, RunOptions o) {
  std::vector<SampleRow> rows;
  o.on_row = [&](const SampleRow& r) { rows.push_back(r); };
  const CampaignRun run = run_campaign(c, o);
  EXPECT_EQ(run.done, rows.size());
  EXPECT_FALSE(run.interrupted());
  return rows;
}

}  // namespace

TEST(Campaign, FindsDistributionsWithPaths) {
  const Campaign c = campaign_from_yaml(YAML::Load(kCampaign), "t.yaml");
  EXPECT_EQ(c.runs, 7u);
  EXPECT_EQ(c.seed, 42u);
  const std::vector<std::string> want = {"uncertainty.mass_factor[0]", "uncertainty.mass_factor[3]",
                                         "uncertainty.torso_mass_amplitude", "uncertainty.disturbance[0].amplitude_Nm",
                                         "uncertainty.disturbance[0].omega_radps"};
  EXPECT_EQ(value_paths(c), want);
  EXPECT_EQ(c.controllers, (std::vector<std::string>{"ctc", "smc", "hybrid_smc"}));
  // The sampled scenario carries the drawn values, and the draw depends on (seed, index) alone.
  std::vector<SampledValue> v1, v2;
  const Scenario s = sample_scenario(c, 3, &v1);
  sample_scenario(c, 3, &v2);
  ASSERT_EQ(v1.size(), 5u);
  for (std::size_t i = 0; i < v1.size(); ++i) EXPECT_TRUE(same_bits(v1[i].value, v2[i].value));
  EXPECT_EQ(s.uncertainty.mass_factor[0], v1[0].value);
  EXPECT_GE(v1[0].value, 1.5);
  EXPECT_LT(v1[0].value, 2.5);
  std::vector<SampledValue> v4;
  sample_scenario(c, 4, &v4);
  EXPECT_NE(v1[0].value, v4[0].value);
}

TEST(Campaign, DistributionErrorsNameThePath) {
  auto pr = problems_of("campaign: {runs: 2, seed: 1}\nuncertainty: {torso_mass_amplitude: {uniform: [0.3, 0.1]}}\n");
  EXPECT_TRUE(any_contains(pr, "uncertainty.torso_mass_amplitude.uniform: needs a <= b"))
      << ::testing::PrintToString(pr);
  pr = problems_of(
      "campaign: {runs: 2, seed: 1}\nuncertainty: {mass_factor: [2, 2, 1, {normal: {mean: 2, std: -1}}, 2]}\n");
  EXPECT_TRUE(any_contains(pr, "uncertainty.mass_factor[3].normal.std: must be >= 0")) << ::testing::PrintToString(pr);
  pr = problems_of("campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {gaussian: {mean: 0.3, std: 0.01}}}\n");
  EXPECT_TRUE(any_contains(pr, "gait.step_length_m: unknown distribution 'gaussian'")) << ::testing::PrintToString(pr);
  pr = problems_of(
      "campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {uniform: [0.2, 0.3], normal: {mean: 1, std: 1}}}\n");
  EXPECT_TRUE(any_contains(pr, "gait.step_length_m: a distribution has exactly one key"))
      << ::testing::PrintToString(pr);
  pr = problems_of("campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {uniform: [0.2, 0.3], spread: 2}}\n");
  EXPECT_TRUE(any_contains(pr, "gait.step_length_m: unknown distribution key 'spread'"))
      << ::testing::PrintToString(pr);
  pr = problems_of("campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {uniform: [a, 0.3]}}\n");
  EXPECT_TRUE(any_contains(pr, "gait.step_length_m.uniform[0]: must be a number, got 'a'"))
      << ::testing::PrintToString(pr);
  pr = problems_of("campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {normal: {mean: 0.3, sd: 0.1}}}\n");
  EXPECT_TRUE(any_contains(pr, "gait.step_length_m.normal.sd: unknown key")) << ::testing::PrintToString(pr);
  pr = problems_of("campaign: {runs: -2, seed: 1, thread: 2}\n");
  EXPECT_TRUE(any_contains(pr, "campaign.runs:")) << ::testing::PrintToString(pr);
  EXPECT_TRUE(any_contains(pr, "campaign.thread: unknown key")) << ::testing::PrintToString(pr);
  // A sampled value the scenario rejects is found before anything runs (sample 0).
  pr = problems_of("campaign: {runs: 2, seed: 1}\nsim: {dtt_s: {uniform: [0.001, 0.002]}}\n");
  EXPECT_TRUE(any_contains(pr, "sample 0: sim.dtt_s: unknown key")) << ::testing::PrintToString(pr);

  // The CLI: exit 2, nothing written.
  const fs::path d = temp_dir("bad");
  std::ofstream(d / "bad.yaml")
      << "campaign: {runs: 2, seed: 1}\nuncertainty: {torso_mass_amplitude: {uniform: [0.3, 0.1]}}\n";
  EXPECT_EQ(run_cli("mc " + (d / "bad.yaml").string() + " --out " + (d / "out").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST(Campaign, SamplerMomentsAndPortability) {
  SampleRng a(1, 0), b(1, 0), c(1, 1);
  EXPECT_TRUE(same_bits(a.uniform01(), b.uniform01()));
  EXPECT_NE(SampleRng(1, 0).uniform01(), c.uniform01());
  const int n = 100000;
  SampleRng r(7, 3);
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  double umin = 1e9, umax = -1e9;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform(2.0, 5.0);
    su += u;
    su2 += u * u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    const double z = r.normal(-1.0, 0.5);
    sn += z;
    sn2 += z * z;
  }
  const double mu = su / n, vu = su2 / n - mu * mu, mn = sn / n, vn = sn2 / n - mn * mn;
  EXPECT_NEAR(mu, 3.5, 0.02);
  EXPECT_NEAR(vu, 9.0 / 12.0, 0.02);
  EXPECT_GE(umin, 2.0);
  EXPECT_LT(umax, 5.0);
  EXPECT_NEAR(mn, -1.0, 0.01);
  EXPECT_NEAR(std::sqrt(vn), 0.5, 0.01);
  // A fixed value: mt19937_64 and our transforms are fully specified, so this
  // draw is the same on every platform and standard library.
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFull);
}

TEST(Campaign, ThreadCountIndependenceAndShardMerge) {
  const Campaign c = campaign_from_yaml(YAML::Load(kCampaign), "t.yaml");
  RunOptions o1;
  o1.threads = 1;
  RunOptions o2;
  o2.threads = 2;
  const std::vector<SampleRow> r1 = run_rows(c, o1), r2 = run_rows(c, o2);
  ASSERT_EQ(r1.size(), 7u);
  const auto s1 = summary_statistics(c.controllers, r1).dump();
  const auto s2 = summary_statistics(c.controllers, r2).dump();
  EXPECT_EQ(s1, s2);
  const auto paths = value_paths(c);
  EXPECT_EQ(samples_csv(paths, c.controllers, r1), samples_csv(paths, c.controllers, r2));

  // Shards 0/3, 1/3, 2/3 through the CSV round trip, merged in any order.
  std::vector<SampleRow> merged;
  const fs::path d = temp_dir("shard");
  for (std::uint64_t i : {2u, 0u, 1u}) {
    RunOptions o;
    o.threads = 2;
    o.shard = {i, 3};
    const std::vector<SampleRow> r = run_rows(c, o);
    for (const auto& row : r) EXPECT_EQ(row.index % 3, i);
    const fs::path f = d / ("s" + std::to_string(i) + ".csv");
    std::ofstream(f) << samples_csv(paths, c.controllers, r);
    const SamplesTable t = read_samples_csv(f);
    EXPECT_EQ(t.value_paths, paths);
    EXPECT_EQ(t.controllers, c.controllers);
    merged.insert(merged.end(), t.rows.begin(), t.rows.end());
  }
  std::sort(merged.begin(), merged.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  EXPECT_EQ(summary_statistics(c.controllers, merged).dump(), s1);
  EXPECT_EQ(samples_csv(paths, c.controllers, merged), samples_csv(paths, c.controllers, r1));
  fs::remove_all(d);
}

TEST(Campaign, CliShardMergeAndSampleReproduction) {
  const fs::path d = temp_dir("cli");
  const fs::path f = d / "mc.yaml";
  std::ofstream(f) << kCampaign;
  const std::string file = f.string();
  ASSERT_EQ(run_cli("mc " + file + " --threads 2 --no-plots --out " + (d / "all").string()), 0);
  ASSERT_EQ(run_cli("mc " + file + " --threads 1 --no-plots --shard 0/2 --out " + (d / "a").string()), 0);
  ASSERT_EQ(run_cli("mc " + file + " --threads 2 --no-plots --shard 1/2 --out " + (d / "b").string()), 0);
  ASSERT_EQ(
      run_cli("mc-merge " + (d / "b").string() + " " + (d / "a").string() + " --no-plots --out " + (d / "m").string()),
      0);
  const auto all = nlohmann::json::parse(slurp(d / "all" / "summary.json"));
  const auto m = nlohmann::json::parse(slurp(d / "m" / "summary.json"));
  EXPECT_EQ(all["statistics"], m["statistics"]);
  EXPECT_EQ(all["campaign"]["runs"], 7);
  EXPECT_EQ(all["campaign"]["seed"], 42);
  EXPECT_EQ(slurp(d / "all" / "samples.csv"), slurp(d / "m" / "samples.csv"));

  // Sample 5 as a normal run: its summary.json metrics equal row 5 of samples.csv, bit for bit.
  ASSERT_EQ(run_cli("mc " + file + " --sample 5 --out " + (d / "k").string()), 0);
  EXPECT_TRUE(fs::exists(d / "k" / "ctc.csv"));
  const auto k = nlohmann::json::parse(slurp(d / "k" / "summary.json"));
  const SamplesTable t = read_samples_csv(d / "all" / "samples.csv");
  ASSERT_EQ(t.rows.size(), 7u);
  const SampleRow& row = t.rows[5];
  ASSERT_EQ(row.index, 5u);
  EXPECT_EQ(k["sampled_values"].size(), t.value_paths.size());
  for (std::size_t i = 0; i < t.value_paths.size(); ++i)
    EXPECT_TRUE(same_bits(k["sampled_values"][t.value_paths[i]].get<double>(), row.values[i])) << t.value_paths[i];
  for (std::size_t ci = 0; ci < t.controllers.size(); ++ci) {
    const auto& j = k["controllers"][t.controllers[ci]];
    const ControllerRow& cr = row.controllers[ci];
    EXPECT_EQ(j["status"].get<std::string>(), cr.status);
    for (int q = 0; q < 4; ++q) {
      EXPECT_TRUE(same_bits(j["max_abs_error"][q].get<double>(), cr.metrics[q]));
      EXPECT_TRUE(same_bits(j["rms_error"][q].get<double>(), cr.metrics[4 + q]));
      EXPECT_TRUE(same_bits(j["max_abs_torque"][q].get<double>(), cr.metrics[8 + q]));
    }
    EXPECT_TRUE(same_bits(j["ankle_drift"].get<double>(), cr.metrics[12]));
    EXPECT_EQ(j["contact"]["valid"].get<bool>(), cr.contact_valid);
  }
  fs::remove_all(d);
}
