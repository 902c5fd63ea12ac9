// `biped design FILE --out DIR` (apps/biped/cmd_design.cpp): the shipped RABBIT
// design converges, its walk.yaml walks 50 steps with every controller it lists
// (contact valid, swing foot clear), and a bad design file is named key by key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace biped::test_support;

namespace {

TEST(CliDesign, RabbitDesignConvergesAndItsWalkWalks50StepsWithEveryController) {
  const fs::path root = fresh_test_dir("biped-design");
  const std::string file = std::string(BIPED_SOURCE_DIR) + "/scenarios/design_rabbit.yaml";
  const auto d = run_cli({"design", file, "--out", "d"}, in_folder(root));
  ASSERT_EQ(d.code, 0) << d.out << d.err;
  for (const char* f : {"gait.yaml", "walk.yaml", "summary.json"}) EXPECT_TRUE(fs::exists(root / "d" / f)) << f;
  const auto j = nlohmann::json::parse(slurp(root / "d/summary.json"));
  EXPECT_TRUE(j["design"]["converged"].get<bool>());
  const double slope = j["restricted_poincare_map"]["slope"].get<double>();
  EXPECT_GT(slope, 0.0);
  EXPECT_LT(slope, 1.0);
  EXPECT_NEAR(j["orbit"]["step_length_m"].get<double>(), 0.38, 1e-9);
  EXPECT_LE(j["orbit"]["max_friction_ratio"].get<double>(), 0.5 + 1e-6);
  EXPECT_LT(j["design"]["time_s"].get<double>(), 30.0);  // the benchmark's <= 2 s is measured in docs/DESIGN.md

  const auto w = run_cli({"run", "d/walk.yaml", "--no-plots", "--out", "w"}, in_folder(root));
  EXPECT_EQ(w.code, 0) << w.out << w.err;
  for (const char* c : {"[ctc /", "[smc /", "[hybrid_smc /", "[super_twisting /"}) {
    const auto at = w.out.find(c);
    ASSERT_NE(at, std::string::npos) << c << "\n" << w.out;
    const std::string line = w.out.substr(at, w.out.find('\n', at) - at);
    EXPECT_NE(line.find("completed after 50 step(s)"), std::string::npos) << line;
    EXPECT_NE(line.find("scuffs 0"), std::string::npos) << line;
    const std::string contact = w.out.substr(w.out.find('\n', at) + 1, 40);
    EXPECT_NE(contact.find("stance contact: valid"), std::string::npos) << contact;
  }
  // The folder is a design's: biped walk does not write over it.
  const auto refused = run_cli({"walk", "d/walk.yaml", "--out", "d"}, in_folder(root));
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("holds a gait design written by biped design"), std::string::npos) << refused.err;
  fs::remove_all(root);
}

// A normal force the robot's weight cannot give: exit 1, the worst violated constraint and
// its phase named, and the files written (what the solver reached).
TEST(CliDesign, AnInfeasibleDesignNamesTheWorstConstraintAndWhere) {
  const fs::path root = fresh_test_dir("biped-design-infeasible");
  std::ofstream(root / "f.yaml")
      << "name: infeasible\nmodel: paper\ndesign:\n  constraints: {min_normal_force_N: 5000}\n"
         "  solver: {max_iterations: 30}\n  start: {hip_height_m: 0.58, clearance_m: 0.08}\n";
  const auto r = run_cli({"design", "f.yaml", "--out", "o"}, in_folder(root));
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("NOT CONVERGED: worst violated constraint normal_force at s = "), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(root / "o/summary.json"));
  EXPECT_FALSE(j["design"]["converged"].get<bool>());
  EXPECT_NE(j["design"]["worst_violated_constraint"].get<std::string>().find("normal_force at s = "),
            std::string::npos);
  fs::remove_all(root);
}

TEST(CliDesign, BadDesignFileNamesEveryKey) {
  const fs::path root = fresh_test_dir("biped-design-bad");
  std::ofstream(root / "bad.yaml")
      << "name: bad\nmodel: rabbit\ndesign:\n  degree: 2\n  step_length: 0.3\n"
         "  constraints: {mu: -1, joint_lower_rad: [0, 0, 0, 3], joint_upper_rad: [1, 1, 1, 1]}\n"
         "walk: {mu: 0.4}\n";
  const auto r = run_cli({"design", "bad.yaml", "--out", "o"}, in_folder(root));
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* key :
       {"design.degree", "design.step_length", "design.constraints.mu", "design.constraints.joint_upper_rad"})
    EXPECT_NE(r.err.find(key), std::string::npos) << key << "\n" << r.err;
  EXPECT_FALSE(fs::exists(root / "o" / "summary.json"));
  fs::remove_all(root);
}

// A sweep: one design per value, each from the previous one's solution (unknowns and
// multipliers); its folders, sweep.csv and summary.json; --cold starts each from the fitted
// start and reaches the same gaits here (the same local optimum: costs equal to 1e-6
// relative; not so everywhere, docs/DESIGN.md §10) in more iterations.
TEST(CliDesign, ASweepDesignsEveryValueFromThePreviousOneAndWritesAFolderPerValue) {
  const fs::path root = fresh_test_dir("biped-design-sweep");
  std::string text = slurp(std::string(BIPED_SOURCE_DIR) + "/scenarios/design_rabbit.yaml");
  text += "sweep: {key: step_length_m, values: [0.36, 0.38, 0.40]}\n";
  std::ofstream(root / "s.yaml") << text;
  const auto warm = run_cli({"design", "s.yaml", "--out", "w"}, in_folder(root));
  ASSERT_EQ(warm.code, 0) << warm.out << warm.err;
  const auto cold = run_cli({"design", "s.yaml", "--out", "c", "--cold"}, in_folder(root));
  ASSERT_EQ(cold.code, 0) << cold.out << cold.err;
  const auto jw = nlohmann::json::parse(slurp(root / "w/summary.json"));
  const auto jc = nlohmann::json::parse(slurp(root / "c/summary.json"));
  EXPECT_EQ(jw["sweep"]["key"], "design.step_length_m");
  ASSERT_EQ(jw["designs"].size(), 3u);
  const double values[] = {0.36, 0.38, 0.40};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& w = jw["designs"][i];
    const auto& c = jc["designs"][i];
    EXPECT_TRUE(w["converged"].get<bool>()) << i;
    EXPECT_EQ(w["warm_started"].get<bool>(), i > 0) << i;
    EXPECT_FALSE(c["warm_started"].get<bool>()) << i;
    EXPECT_NEAR(w["step_length_m"].get<double>(), values[i], 1e-9) << i;
    EXPECT_NEAR(w["cost"].get<double>(), c["cost"].get<double>(), 1e-6 * c["cost"].get<double>()) << i;
    const fs::path folder = root / "w" / w["folder"].get<std::string>();
    for (const char* f : {"gait.yaml", "walk.yaml", "summary.json"}) EXPECT_TRUE(fs::exists(folder / f)) << folder / f;
    const auto one = nlohmann::json::parse(slurp(folder / "summary.json"));
    EXPECT_NEAR(one["orbit"]["step_length_m"].get<double>(), values[i], 1e-9);
    EXPECT_EQ(one["design"]["ipopt_iterations"], w["ipopt_iterations"]);
  }
  EXPECT_EQ(jw["designs"][0]["ipopt_iterations"], jc["designs"][0]["ipopt_iterations"]);  // both from the start
  EXPECT_LT(jw["sweep"]["ipopt_iterations"].get<int>(), jc["sweep"]["ipopt_iterations"].get<int>());
  EXPECT_EQ(lines_of(slurp(root / "w/sweep.csv")).size(), 4u);
  EXPECT_TRUE(fs::exists(root / "w/figures/sweep.png"));
  // A value's walk.yaml is a ready walk.
  const auto run = run_cli(
      {"run", "w/step_length_m_0.38/walk.yaml", "--no-plots", "--out", "r", "--set", "walk.steps=4"}, in_folder(root));
  EXPECT_EQ(run.code, 0) << run.out << run.err;
  fs::remove_all(root);
}

TEST(CliDesign, ABadSweepIsNamedValueByValueAndColdNeedsASweep) {
  const fs::path root = fresh_test_dir("biped-design-sweep-bad");
  std::string text = slurp(std::string(BIPED_SOURCE_DIR) + "/scenarios/design_rabbit.yaml");
  std::ofstream(root / "bad.yaml") << text + "sweep: {key: step_length_m, values: [0.3, 3.5, 0.3]}\n";
  const auto r = run_cli({"design", "bad.yaml", "--out", "o"}, in_folder(root));
  EXPECT_EQ(r.code, 2) << r.out;
  for (const char* m : {"sweep.values[1]: must lie in (0, 2] m, got 3.5", "sweep.values[2]: duplicate value 0.3"})
    EXPECT_NE(r.err.find(m), std::string::npos) << m << "\n" << r.err;
  std::ofstream(root / "extra.yaml") << text + "sweep: {key: step_length_m, values: [0.3], extra: 1}\n";
  const auto e = run_cli({"design", "extra.yaml", "--out", "o"}, in_folder(root));
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("sweep.extra: unknown key; known keys here: key, values"), std::string::npos) << e.err;
  std::ofstream(root / "key.yaml") << text + "sweep: {key: hip_height_m, values: [0.3]}\n";
  const auto k = run_cli({"design", "key.yaml", "--out", "o"}, in_folder(root));
  EXPECT_EQ(k.code, 2);
  EXPECT_NE(k.err.find("sweep.key: must be"), std::string::npos) << k.err;
  const auto c =
      run_cli({"design", std::string(BIPED_SOURCE_DIR) + "/scenarios/design_rabbit.yaml", "--out", "o", "--cold"},
              in_folder(root));
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("--cold: applies to a design file with a sweep: section"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(root / "o"));
  fs::remove_all(root);
}

}  // namespace
