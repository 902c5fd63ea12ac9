// Several robots per step (sim/batch.hpp): every lane of simulate_batch() is
// simulate() of its robot bit for bit (status, reason, the metrics a campaign
// keeps), whatever the other lanes do, and a campaign's rows are the same
// whether its samples ran in lanes or one at a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <tuple>

#include "biped/campaign/campaign.hpp"
#include "biped/control/adaptive_smc.hpp"
#include "biped/control/ctc.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/control/super_twisting.hpp"
#include "biped/sim/batch.hpp"
#include "biped/sim/scenario.hpp"
#include "batch_compare.hpp"

namespace biped {
namespace {

using test_support::bits;
using test_support::expect_same;

// The paper's uncertainty with robot i's own factors and disturbance.
UncertaintyLaw robot_law(int i, double period) {
  UncertaintyLaw u = UncertaintyLaw::paper(period);
  for (int k = 0; k < 5; ++k) {
    u.mass_factor[k] = 1.5 + 0.17 * ((i * 3 + k) % 6);
    u.length_factor[k] = 1.05 + 0.021 * ((i + 2 * k) % 5);
    u.disturbance[k].amplitude *= 1.0 + 0.3 * i;
    u.disturbance[k].omega_radps = 5.0 + 2.5 * i + k;
  }
  u.torso_mass_amplitude = 0.1 * i;
  return u;
}

Scenario scenario_on(const ModelParams& model) {
  Scenario sc = Scenario::paper();
  sc.model = model;
  return sc;
}

struct Fixture {
  Scenario sc = Scenario::paper();
  Model nominal{sc.model};
  ClockGait gait{sc.gait, sc.model};
  InitialState x0 = initial_state_on_reference(gait);
  std::vector<TruePlant> plants;
  explicit Fixture(double duration, std::vector<UncertaintyLaw> laws, const ModelParams& model = ModelParams::paper())
      : sc(scenario_on(model)) {
    sc.sim.duration_s = duration;
    sc.sim.record = false;
    for (const auto& u : laws) plants.emplace_back(sc.model, u);
  }
  // simulate() and simulate_batch() of every plant, compared.
  std::vector<BatchRunResult> compare(const Controller& ctrl, const std::string& what) const {
    const auto steps = static_cast<std::size_t>(std::llround(sc.sim.duration_s / sc.sim.dt_s));
    const ReferenceTable table(gait, sc.sim.dt_s, steps, true);
    std::vector<const TruePlant*> pp;
    for (const auto& p : plants) pp.push_back(&p);
    EXPECT_TRUE(batch_supports(ctrl, sc.sim));
    std::vector<BatchRunResult> lanes(pp.size());
    simulate_batch(nominal, table, ctrl, pp, x0, sc.sim, lanes);
    for (std::size_t i = 0; i < pp.size(); ++i) {
      const ClosedLoopSetup setup{&nominal, pp[i], &gait, &ctrl, {}, &table};
      expect_same(batch_result_of(simulate(setup, x0, sc.sim)), lanes[i], what + " robot " + std::to_string(i));
    }
    return lanes;
  }
};

std::vector<UncertaintyLaw> laws(int n) {
  std::vector<UncertaintyLaw> v;
  for (int i = 0; i < n; ++i) v.push_back(robot_law(i, 0.6));
  return v;
}

TEST(Batch, EveryLaneIsSimulateOfItsRobot) {
  const Fixture f(0.12, laws(4));
  f.compare(ComputedTorqueController(CtcParams{}), "ctc");
  CtcParams pid;
  pid.ki = Vec4::Constant(3000.0);
  f.compare(ComputedTorqueController(pid), "ctc with integral");
  f.compare(SlidingModeController(SmcParams::classical(), "smc"), "smc");
  f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "hybrid_smc");
  SmcParams robust = SmcParams::paper_hybrid();
  robust.sigma = Vec4::Constant(0.5);
  robust.dead_zone = Vec4::Constant(0.01);
  robust.wnn.nodes = 6;
  robust.wnn.inputs = {WnnInput::Error, WnnInput::Phase, WnnInput::AnkleVelocity};
  robust.wnn.input_scale = {0.01, 1.0, 0.5};
  f.compare(SlidingModeController(robust, "robust"), "hybrid_smc, sigma, dead zone, 6 nodes, phase input");
  // Every kind that declares a law in lanes (control/laws.hpp): super-twisting, Levant's and the generalised one,
  // and the adaptive-gain SMC.
  f.compare(SuperTwistingController(SuperTwistingParams{}, "super_twisting"), "super_twisting");
  SuperTwistingParams gen;
  gen.k3.setConstant(20.0);
  gen.lipschitz.setConstant(100.0);
  f.compare(SuperTwistingController(gen, "gen"), "generalised super-twisting");
  f.compare(AdaptiveSmcController(AdaptiveSmcParams{}, "adaptive_smc"), "adaptive_smc");
}

// The rotors' J N^2 (model.rotor) reach the lanes through the shared H kernel, time-varying torso included.
TEST(Batch, LanesWithRotorsAreSimulateOfTheirRobots) {
  ModelParams geared = ModelParams::paper();
  geared.rotor = {3.32e-4, 50.0};
  const Fixture f(0.12, laws(4), geared);
  ASSERT_EQ(f.plants[1].model_at_zero().params().rotor, geared.rotor);
  const auto with = f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "hybrid_smc, rotors");
  f.compare(ComputedTorqueController(CtcParams{}), "ctc, rotors");
  const Fixture rigid(0.12, laws(4));
  const auto without = rigid.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "hybrid_smc");
  EXPECT_NE(bits(with[0].metrics.max_abs_torque[0]), bits(without[0].metrics.max_abs_torque[0]));  // the rotors matter
}

TEST(Batch, FewerRobotsThanLanes) {
  for (int n = 1; n <= 3; ++n) {
    const Fixture f(0.05, laws(n));
    f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), std::to_string(n) + " robots");
  }
}

TEST(Batch, TorqueLimits) {
  Fixture f(0.1, laws(4));
  f.sc.sim.torque_limit = Vec4(30.0, 8.0, 20.0, 5.0);
  f.compare(ComputedTorqueController(CtcParams{}), "ctc, limits");
  f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "hybrid_smc, limits");
}

// Robots that fail at different times (joint limits, non-finite state, the
// hip at t = 0) end with simulate()'s status and reason; the others run on.
TEST(Batch, LanesFailAtTheirOwnTimes) {
  std::vector<UncertaintyLaw> v = laws(4);
  v[1].disturbance[2].amplitude = 3000.0;   // pushes the torso over its range
  v[2].disturbance[0].amplitude = 30000.0;  // and the ankle earlier
  v[3].disturbance[1].amplitude = 1e300;    // an infinite acceleration at once
  Fixture f(0.3, v);
  f.sc.sim.limits.lower[2] = -0.6;
  f.sc.sim.limits.upper[2] = 0.6;
  for (const auto& r : {f.compare(ComputedTorqueController(CtcParams{}), "ctc"),
                        f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "hybrid_smc")}) {
    // Robot 0 completes; 1 and 2 leave a joint range at different times, 3 diverges.
    EXPECT_EQ(r[0].status, RunStatus::Completed);
    EXPECT_EQ(r[1].status, RunStatus::JointLimit);
    EXPECT_EQ(r[2].status, RunStatus::JointLimit);
    EXPECT_NE(r[1].reason, r[2].reason);
    EXPECT_EQ(r[3].status, RunStatus::NonFinite);
  }

  // The hip limit between the robots' initial hip heights: the short ones fail at t = 0.
  std::vector<double> hip;
  for (const auto& p : f.plants) hip.push_back(p.model_at_zero().position(Point::Hip, to_absolute(f.x0.q))[1]);
  const auto [lo, hi] = std::minmax_element(hip.begin(), hip.end());
  ASSERT_LT(*lo, *hi);
  f.sc.sim.min_hip_height_m = 0.5 * (*lo + *hi);
  const auto r = f.compare(SlidingModeController(SmcParams::classical(), "smc"), "smc, hip limit");
  int at_start = 0;
  for (const auto& x : r) at_start += x.reason.rfind("initial state: ", 0) == 0;
  EXPECT_GT(at_start, 0);
  EXPECT_LT(at_start, 4);
}

// Sampled mode (the torque held over each controller sample, the plant's RK4 in
// substeps, the adaptation by forward Euler): every kind, limits, a robot that fails.
TEST(Batch, SampledModeLanesAreSimulateOfTheirRobots) {
  std::vector<UncertaintyLaw> v = laws(4);
  v[3].disturbance[1].amplitude = 30000.0;  // leaves a joint range
  Fixture f(0.15, v);
  f.sc.sim.mode = SimMode::Sampled;
  f.sc.sim.dt_s = 1e-3;
  f.sc.sim.substeps = 7;
  ASSERT_TRUE(f.sc.sim.problems("sim.").empty());
  std::vector<BatchRunResult> r = f.compare(ComputedTorqueController(CtcParams{}), "sampled ctc");
  EXPECT_EQ(r[0].status, RunStatus::Completed);
  EXPECT_EQ(r[3].status, RunStatus::JointLimit);
  CtcParams pid;
  pid.ki = Vec4::Constant(3000.0);
  f.compare(ComputedTorqueController(pid), "sampled ctc with integral");
  f.compare(SlidingModeController(SmcParams::classical(), "smc"), "sampled smc");
  f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "sampled hybrid_smc");
  f.compare(SuperTwistingController(SuperTwistingParams{}, "super_twisting"), "sampled super_twisting");
  f.compare(AdaptiveSmcController(AdaptiveSmcParams{}, "adaptive_smc"), "sampled adaptive_smc");
  f.sc.sim.torque_limit = Vec4(30.0, 8.0, 20.0, 5.0);
  f.sc.sim.substeps = 1;
  f.compare(SlidingModeController(SmcParams::paper_hybrid(), "hybrid_smc"), "sampled hybrid_smc, limits, 1 substep");
}

TEST(Batch, WhatItDoesNotRun) {
  SimOptions sampled;
  sampled.mode = SimMode::Sampled;
  EXPECT_TRUE(batch_supports(ComputedTorqueController(CtcParams{}), sampled));
  SimOptions adaptive;
  adaptive.integrator = Integrator::CvodeBdf;
  EXPECT_FALSE(batch_supports(ComputedTorqueController(CtcParams{}), adaptive));
  SimOptions stop;
  stop.stop_on_contact_violation = true;
  EXPECT_FALSE(batch_supports(ComputedTorqueController(CtcParams{}), stop));
  EXPECT_TRUE(batch_supports(ComputedTorqueController(CtcParams{}), SimOptions{}));
  EXPECT_TRUE(batch_supports(AdaptiveSmcController(AdaptiveSmcParams{}, "a"), SimOptions{}));
  // A kind that declares no law in lanes (the Controller default) runs one robot at a time.
  struct NoLanes final : Controller {
    std::string name() const override { return "none"; }
    int state_size() const override { return 0; }
    void initial_state(std::span<double>) const override {}
    void compute(const ControlContext&, std::span<const double>, ControlOutput&, std::span<double>) const override {}
    std::unique_ptr<Controller> clone() const override { return std::make_unique<NoLanes>(); }
  };
  EXPECT_FALSE(batch_supports(NoLanes{}, SimOptions{}));
}

// paper_mc, shortened: rows of run_campaign (in lanes when enabled) equal
// run_sample's, for a run count that is not a multiple of 4, 1 and 2 threads
// and a shard.
TEST(Batch, CampaignRowsEqualTheOneRobotPath) {
  YAML::Node root = YAML::LoadFile((std::filesystem::path(BIPED_SOURCE_DIR) / "scenarios/paper_mc.yaml").string());
  root["sim"]["duration_s"] = 0.05;
  const campaign::Campaign c = campaign::campaign_from_yaml(root, "paper_mc (short)");
  EXPECT_EQ(campaign::runs_in_lanes(c), batch_enabled());
  for (const unsigned threads : {1u, 2u})
    for (const campaign::Shard shard : {campaign::Shard{0, 1}, campaign::Shard{1, 3}}) {
      campaign::RunOptions ro;
      ro.runs = 11;
      ro.threads = threads;
      ro.shard = shard;
      std::string lanes_csv;
      ro.on_row = [&](const campaign::SampleRow& r) { lanes_csv += campaign::samples_csv_row(r); };
      const campaign::CampaignRun run = campaign::run_campaign(c, ro);
      EXPECT_EQ(run.in_lanes, batch_enabled());
      std::string one_csv;
      for (std::uint64_t p = 0; p < shard.size(ro.runs); ++p)
        one_csv += campaign::samples_csv_row(campaign::run_sample(c, shard.index(p)));
      EXPECT_EQ(lanes_csv, one_csv) << threads << " threads, shard " << shard.text();
    }
  // The kinds that gained lanes by being written as laws: their campaign rows too.
  root["controllers"] = YAML::Load(
      "[{name: st, kind: super_twisting}, {name: gst, kind: super_twisting, "
      "super_twisting: {k3: 20, lipschitz: 100}}, {name: asmc, kind: adaptive_smc}]");
  const campaign::Campaign k = campaign::campaign_from_yaml(root, "paper_mc (short), super-twisting and adaptive SMC");
  EXPECT_EQ(campaign::runs_in_lanes(k), batch_enabled());
  campaign::RunOptions ro;
  ro.runs = 7;
  std::string lanes_csv, one_csv;
  ro.on_row = [&](const campaign::SampleRow& r) { lanes_csv += campaign::samples_csv_row(r); };
  EXPECT_EQ(campaign::run_campaign(k, ro).in_lanes, batch_enabled());
  for (std::uint64_t i = 0; i < ro.runs; ++i) one_csv += campaign::samples_csv_row(campaign::run_sample(k, i));
  EXPECT_EQ(lanes_csv, one_csv);
}

// The sampled-mode campaign of the matched CTC (1 kHz, what the fair tuning runs): rows equal run_sample's.
TEST(Batch, SampledCampaignRowsEqualTheOneRobotPath) {
  YAML::Node root =
      YAML::LoadFile((std::filesystem::path(BIPED_SOURCE_DIR) / "scenarios/paper_mc_sampled_matched.yaml").string());
  root["sim"]["duration_s"] = 0.05;
  const campaign::Campaign c = campaign::campaign_from_yaml(root, "paper_mc_sampled_matched (short)");
  ASSERT_EQ(c.base.sim.mode, SimMode::Sampled);
  EXPECT_EQ(campaign::runs_in_lanes(c), batch_enabled());
  for (const unsigned threads : {1u, 2u}) {
    campaign::RunOptions ro;
    ro.runs = 9;
    ro.threads = threads;
    std::string lanes_csv, one_csv;
    ro.on_row = [&](const campaign::SampleRow& r) { lanes_csv += campaign::samples_csv_row(r); };
    EXPECT_EQ(campaign::run_campaign(c, ro).in_lanes, batch_enabled());
    for (std::uint64_t i = 0; i < ro.runs; ++i) one_csv += campaign::samples_csv_row(campaign::run_sample(c, i));
    EXPECT_EQ(lanes_csv, one_csv) << threads << " threads";
  }
}

TEST(Batch, CampaignsThatDrawMoreThanTheUncertaintyRunOneRobotAtATime) {
  YAML::Node root = YAML::LoadFile((std::filesystem::path(BIPED_SOURCE_DIR) / "scenarios/paper_mc.yaml").string());
  root["gait"]["period_s"] = YAML::Load("{uniform: [0.55, 0.65]}");
  EXPECT_FALSE(campaign::runs_in_lanes(campaign::campaign_from_yaml(root, "gait drawn")));
}

}  // namespace
}  // namespace biped
