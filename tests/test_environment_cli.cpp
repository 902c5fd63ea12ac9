// The environment: section as a user meets it: every bad value named with its
// key path and exit 2, nothing written; the resolved dump of a file without it
// unchanged; a walking campaign's random terrain identical for every thread
// count and sharding, and a function of the terrain seed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using biped::test_support::expect_samples_identical_across_threads_and_shards;
using biped::test_support::fresh_test_dir;
using biped::test_support::run_cli;
using biped::test_support::slurp;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

const std::string kWalk = std::string(BIPED_SOURCE_DIR) + "/scenarios/walk.yaml";

// 6 walking robots on random terrain, 4 steps each, two controllers.
const char* kTerrain = R"(name: terrain
campaign: {runs: 6, seed: 3}
uncertainty: {base: none, mass_factor: [{uniform: [0.9, 1.1]}, 1, 1, 1, 1]}
gait: {kind: phase, step_length_m: 0.30, hip_height_m: 0.58, clearance_m: 0.08, torso_angle_rad: -0.07}
controllers:
  - {name: hybrid_smc, kind: hybrid_smc, smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001}}
  - {name: ctc, kind: ctc, ctc: {kp: 1000, kd: 500}}
walk: {steps: 4, max_time_s: 10, mu: 0.7}
environment: {terrain: {height_std_m: 0.005, seed: 11}}
)";

TEST(EnvironmentCli, EveryBadSingleSupportValueIsNamedWithExit2) {
  const fs::path d = fresh_test_dir("environment-cli");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"environment: {push: []}", "environment.push: unknown key"},
      {"environment: {pushes: {magnitude_N: 10}}", "environment.pushes: must be a list of at most 16"},
      {"environment: {pushes: [{magnitude_N: -1}]}", "environment.pushes[0].magnitude_N"},
      {"environment: {pushes: [{magnitude_N: 10, duration_s: 0}]}", "environment.pushes[0].duration_s"},
      {"environment: {pushes: [{magnitude_N: 10, angle_rad: .nan}]}", "environment.pushes[0].angle_rad"},
      {"environment: {pushes: [{magnitude_N: 10, start_s: -0.1}]}", "environment.pushes[0].start_s"},
      {"environment: {pushes: [{magnitude_N: 10, step: 1}]}", "environment.pushes[0].step: unknown key"},
      {"environment: {pushes: [{magnitude_N: 10, force: 1}]}", "environment.pushes[0].force: unknown key"},
      {"environment: {slope_rad: 0.1}", "environment.slope_rad: unknown key"},
      {"environment: {pushes: [{impulse_Ns: 5, magnitude_N: 10}]}", "environment.pushes[0].impulse_Ns: an impulse"},
      {"environment: {pushes: [{impulse_Ns: -5}]}", "environment.pushes[0].impulse_Ns"},
      {"environment: {pushes: [{magnitude_N: 10}]}\nsim: {integrator: cvode_bdf}",
       "sim.integrator: environment.pushes needs rk4"},
  };
  for (const auto& [yaml, want] : cases) {
    const fs::path f = d / "bad.yaml";
    write(f, yaml + "\n");
    const auto r = run_cli({"run", f.string(), "--out", (d / "out").string()});
    EXPECT_EQ(r.code, 2) << yaml << "\n" << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << yaml << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << yaml;
  }
}

TEST(EnvironmentCli, EveryBadWalkingValueIsNamedWithExit2) {
  const fs::path d = fresh_test_dir("environment-cli");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"environment: {slope_rad: 0.5}", "environment.slope_rad"},
      {"environment: {slope: 0.1}", "environment.slope: unknown key"},
      {"environment: {step: {height_m: 0.05}}", "environment.step.at_m: must be > 0"},
      {"environment: {step: {at_m: 1, height_m: 0.5}}", "environment.step.height_m"},
      {"environment: {terrain: {height_std_m: -0.01}}", "environment.terrain.height_std_m"},
      {"environment: {terrain: {height_std: 0.01}}", "environment.terrain.height_std: unknown key"},
      {"environment: {pushes: [{magnitude_N: 10, phase: 0.5}]}", "environment.pushes[0].phase: needs step"},
      {"environment: {pushes: [{magnitude_N: 10, step: -2}]}", "environment.pushes[0].step"},
      {"environment: {slope_rad: 0.05}\ngait: {kind: phase, double_support_fraction: 0.1}",
       "environment: slope_rad, step and terrain need gait.double_support_fraction = 0"},
      {"environment: {pushes: [{impulse_Ns: 2}]}\ngait: {kind: phase, double_support_fraction: 0.1}",
       "environment.pushes[0].impulse_Ns: needs gait.double_support_fraction = 0"},
  };
  for (const auto& [yaml, want] : cases) {
    const fs::path f = d / "bad.yaml";
    write(f, "walk: {steps: 2}\n" + yaml + "\n");
    const auto r = run_cli({"walk", f.string(), "--out", (d / "out").string()});
    EXPECT_EQ(r.code, 2) << yaml << "\n" << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << yaml << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << yaml;
  }
}

TEST(EnvironmentCli, TerrainIsIdenticalForEveryThreadCountAndSharding) {
  const fs::path d = fresh_test_dir("environment-cli");
  write(d / "terrain.yaml", kTerrain);
  const std::string f = (d / "terrain.yaml").string();
  std::string one;
  ASSERT_NO_FATAL_FAILURE(expect_samples_identical_across_threads_and_shards(d, f, one));
  // The terrain changes the walks: another terrain seed gives other numbers.
  std::string other = kTerrain;
  other.replace(other.find("seed: 11"), 8, "seed: 12");
  write(d / "other.yaml", other);
  ASSERT_EQ(run_cli({"mc", (d / "other.yaml").string(), "--no-plots", "--out", (d / "o").string()}).code, 0);
  EXPECT_NE(one, slurp(d / "o" / "samples.csv"));
}

TEST(EnvironmentCli, APushedWalkRunsAndDumpsItsEnvironment) {
  const fs::path d = fresh_test_dir("environment-cli");
  write(d / "w.yaml", slurp(kWalk) +
                          "environment:\n  slope_rad: 0.02\n  pushes: [{magnitude_N: 40, angle_rad: 0, "
                          "step: 2, phase: 0.3, duration_s: 0.05}]\n");
  std::string yaml = slurp(d / "w.yaml");
  yaml.replace(yaml.find("steps: 50"), 9, "steps: 5");
  write(d / "w.yaml", yaml);
  const auto r = run_cli({"walk", (d / "w.yaml").string(), "--no-plots", "--out", (d / "o").string()});
  EXPECT_EQ(r.code, 0) << r.err;
  const auto v = run_cli({"validate", (d / "w.yaml").string(), "--resolved"});
  EXPECT_NE((v.out + v.err).find("slope_rad: 0.02"), std::string::npos) << v.out << v.err;
  // Without the section, the resolved dump has none.
  const auto plain = run_cli({"validate", kWalk, "--resolved"});
  EXPECT_EQ((plain.out + plain.err).find("environment"), std::string::npos) << plain.out;
}

}  // namespace
