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

}  // namespace
