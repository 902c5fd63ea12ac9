// Learning while walking: the per-step metrics of a walk (the single-support
// metrics over each step's samples), their aggregate over the last steps, and
// the shipped scenarios/walk_learning.yaml (60 steps under the paper's
// uncertainty, one continuous clock, no resets).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "biped/scenario/walk_output.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "cli_support.hpp"

namespace biped {
namespace {

namespace fs = std::filesystem;

WalkScenario shipped_learning() {
  return load_walk_scenario(std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_learning.yaml");
}

// Each step's max |e| is the max over that step's recorded rows (record_every
// 1: every accepted state and the touchdown instant), y = q - reference; the
// walk's is the max over all rows; the RMS over a step is not below the
// rows' smallest |e| nor above the largest.
TEST(WalkTracking, PerStepMaximaAreThoseOfTheRecordedRows) {
  WalkScenario sc = shipped_learning().only(1);
  sc.walk.max_steps = 4;
  sc.walk.record = true;
  const WalkResult r = run_walk(sc).result;
  ASSERT_EQ(r.status, WalkStatus::Completed) << r.reason;
  Vec4 walk_max = Vec4::Zero();
  for (const StepStats& s : r.steps) {
    Vec4 mx = Vec4::Zero(), mn = Vec4::Constant(1e300);
    std::size_t rows = 0;
    for (const WalkRow& w : r.rows)
      if (w.step == s.index) {
        mx = mx.cwiseMax(w.y.cwiseAbs());
        mn = mn.cwiseMin(w.y.cwiseAbs());
        ++rows;
      }
    ASSERT_GT(rows, 100u) << "step " << s.index;
    for (int l = 0; l < 4; ++l) {
      EXPECT_EQ(s.tracking.max_abs_error[l], mx[l]) << "step " << s.index << " joint " << l + 1;
      EXPECT_GE(s.tracking.rms_error[l], mn[l]);
      EXPECT_LE(s.tracking.rms_error[l], mx[l]);
      EXPECT_GT(s.tracking.max_abs_upsilon[l], 0.0);
      EXPECT_LE(std::abs(s.tracking.observer_correlation[l]), 1.0);
    }
    EXPECT_GE(s.tracking.max_abs_error.maxCoeff(), s.max_abs_y);  // max_abs_y leaves out the touchdown instant
    walk_max = walk_max.cwiseMax(mx);
  }
  // The walk's metrics span every sample (the first sample of the step after the last impact too).
  for (int l = 0; l < 4; ++l) EXPECT_GE(r.tracking.max_abs_error[l], walk_max[l]);
  EXPECT_GT(r.tracking.energy_J, 0.0);
}

TEST(WalkTracking, LastStepsAggregateIsTheWorstAndTheTimeWeightedRms) {
  std::vector<StepStats> steps(3);
  for (int i = 0; i < 3; ++i) {
    steps[static_cast<std::size_t>(i)].index = i;
    steps[static_cast<std::size_t>(i)].duration_s = 1.0 + i;  // 1, 2, 3 s
    steps[static_cast<std::size_t>(i)].tracking.max_abs_error = Vec4::Constant(10.0 * (i + 1));
    steps[static_cast<std::size_t>(i)].tracking.rms_error = Vec4::Constant(i + 1.0);
    steps[static_cast<std::size_t>(i)].tracking.observer_correlation = Vec4::Constant(0.5 + 0.1 * i);
  }
  const auto j = last_steps_json(steps, 2, true);
  EXPECT_EQ(j["count"], 2);
  EXPECT_EQ(j["first_step"], 1);
  EXPECT_EQ(j["last_step"], 2);
  EXPECT_DOUBLE_EQ(j["max_abs_error"][0].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j["rms_error"][3].get<double>(), std::sqrt((4.0 * 2 + 9.0 * 3) / 5.0));
  EXPECT_DOUBLE_EQ(j["min_observer_correlation"][1].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["mean_observer_correlation"][2].get<double>(), 0.65);
  EXPECT_EQ(last_steps_json(steps, 10, false)["count"], 3);  // fewer steps than asked for
  EXPECT_FALSE(last_steps_json(steps, 10, false).contains("min_observer_correlation"));
  EXPECT_EQ(last_steps_json({}, 10, true)["count"], 0);
}

// The learning result of docs/WALKING.md, measured on the shipped file: both
// walk 60 steps with the contact valid throughout; over the last 10 steps the
// learning hybrid's error is below classical SMC's on every joint, and its
// observer correlates with the true uncertainty (mean per-step corr > 0.9 on
// every joint).
TEST(WalkTracking, ShippedLearningWalkLearnsAndBeatsClassicalSmc) {
  const WalkScenario sc = shipped_learning();
  ASSERT_EQ(sc.controllers.size(), 2u);
  ASSERT_GE(sc.walk.max_steps, 50);
  std::vector<nlohmann::ordered_json> last;
  for (std::size_t i = 0; i < 2; ++i) {
    WalkScenario one = sc.only(i);
    one.walk.record = false;
    const WalkResult r = run_walk(one).result;
    ASSERT_EQ(r.status, WalkStatus::Completed) << one.controllers.front().name << ": " << r.reason;
    ASSERT_EQ(static_cast<int>(r.steps.size()), sc.walk.max_steps);
    EXPECT_TRUE(r.contact().valid) << walk_contact_verdict(r, sc.walk.mu);
    last.push_back(last_steps_json(r.steps, kLastSteps, one.controllers.front().observer_seed().has_value()));
  }
  const auto& smc = last[0];
  const auto& hybrid = last[1];
  for (std::size_t l = 0; l < 4; ++l) {
    EXPECT_LT(hybrid["max_abs_error"][l].get<double>(), smc["max_abs_error"][l].get<double>()) << "joint " << l + 1;
    EXPECT_LT(hybrid["rms_error"][l].get<double>(), 0.2 * smc["rms_error"][l].get<double>()) << "joint " << l + 1;
    EXPECT_GT(hybrid["mean_observer_correlation"][l].get<double>(), 0.9) << "joint " << l + 1;
  }
}

TEST(WalkTracking, SeveralControllersGetTheStepsFigureAndTheSummaryHasTheTracking) {
  const fs::path dir = test_support::fresh_test_dir("walk-learning");
  const auto run = test_support::run_cli({"walk", std::string(BIPED_SOURCE_DIR) + "/scenarios/walk_learning.yaml",
                                          "--steps", "3", "--quiet", "--out", (dir / "o").string()});
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  EXPECT_NE(run.out.find("lowest per-step corr(Upsilon_hat, Upsilon)"), std::string::npos) << run.out;
  ASSERT_TRUE(fs::exists(dir / "o" / "steps_by_controller.png"));
  EXPECT_GT(fs::file_size(dir / "o" / "steps_by_controller.png"), 10000u);
  const auto summary = nlohmann::json::parse(test_support::slurp(dir / "o" / "learning_hybrid" / "summary.json"));
  EXPECT_EQ(summary["last_steps"]["count"], 3);
  EXPECT_EQ(summary["tracking"]["max_abs_error"].size(), 4u);
  EXPECT_TRUE(summary["tracking"].contains("observer_correlation"));
  const auto smc = nlohmann::json::parse(test_support::slurp(dir / "o" / "smc" / "summary.json"));
  EXPECT_FALSE(smc["tracking"].contains("observer_correlation"));
  // The figure's data: one block per controller, one row per step, the worst joint's max |e| of steps.csv.
  const std::string steps = test_support::slurp(dir / "o" / "smc" / "steps.csv");
  EXPECT_NE(steps.find(",corr1,corr2,corr3,corr4,"), std::string::npos);
  const std::string dat = test_support::slurp(dir / "o" / "steps_by_controller.dat");
  EXPECT_EQ(std::count(dat.begin(), dat.end(), '#'), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace biped
