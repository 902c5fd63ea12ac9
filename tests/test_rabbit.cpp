// The second robot: the RABBIT preset (Chevallereau et al., IEEE CSM 2003),
// `model: rabbit` in every kind of file and in --set, and the shipped RABBIT
// scenarios (one step, 50 steps of walking, the Monte Carlo campaign).
#include <gtest/gtest.h>

#include <filesystem>
#include <yaml-cpp/yaml.h>

#include "biped/model/model.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/scenario.hpp"

namespace biped {
namespace {

const std::filesystem::path kSource = BIPED_SOURCE_DIR;

TEST(Rabbit, PresetIsThePublishedTable) {
  const ModelParams r = ModelParams::rabbit();
  EXPECT_TRUE(r.problems().empty());
  const double tibia_com_from_knee = r.link[0].length_m - r.link[0].com_m;
  const double femur_com_from_hip = r.link[1].length_m - r.link[1].com_m;
  EXPECT_DOUBLE_EQ(r.link[0].mass_kg, 3.2);
  EXPECT_DOUBLE_EQ(r.link[0].inertia_kgm2, 0.20);
  EXPECT_DOUBLE_EQ(r.link[0].length_m, 0.4);
  EXPECT_NEAR(tibia_com_from_knee, 0.128, 1e-15);
  EXPECT_DOUBLE_EQ(r.link[1].mass_kg, 6.8);
  EXPECT_DOUBLE_EQ(r.link[1].inertia_kgm2, 0.47);
  EXPECT_DOUBLE_EQ(r.link[1].length_m, 0.4);
  EXPECT_NEAR(femur_com_from_hip, 0.163, 1e-15);
  EXPECT_DOUBLE_EQ(r.link[2].mass_kg, 12.0);
  EXPECT_DOUBLE_EQ(r.link[2].inertia_kgm2, 1.33);
  EXPECT_DOUBLE_EQ(r.link[2].length_m, 0.625);
  EXPECT_DOUBLE_EQ(r.link[2].com_m, 0.2);
  EXPECT_EQ(r.link[3], r.link[1]);
  EXPECT_EQ(r.link[4], r.link[0]);
  EXPECT_DOUBLE_EQ(r.total_mass(), 32.0);
  // Standing upright, the robot's COM height from the published COM positions, by hand:
  // tibias 0.4 - 0.128, femurs 0.4 + 0.4 - 0.163, torso 0.8 + 0.2.
  const double by_hand = (2 * 3.2 * (0.4 - 0.128) + 2 * 6.8 * (0.8 - 0.163) + 12.0 * 1.0) / 32.0;
  const Model m(r);
  Vec5 upright;
  upright << 0, 0, 0, 0, 0;  // theta: stance links and torso up, swing links down
  double com_y = 0.0;
  for (int i = 0; i < 5; ++i) com_y += r.link[static_cast<std::size_t>(i)].mass_kg * m.link_com_position(i, upright)[1];
  EXPECT_NEAR(com_y / r.total_mass(), by_hand, 1e-12);
}

TEST(Rabbit, ModelKeyTakesThePresetAndChangesOnTopOfIt) {
  Scenario sc = io::scenario_from_yaml(YAML::Load("model: rabbit\n"));
  EXPECT_EQ(sc.model, ModelParams::rabbit());
  sc = io::scenario_from_yaml(YAML::Load("model: {base: rabbit, links: {torso: {mass_kg: 13}}}\n"));
  ModelParams want = ModelParams::rabbit();
  want.link[2].mass_kg = 13;
  EXPECT_EQ(sc.model, want);
  // --set on a file that names the preset starts from that robot.
  YAML::Node root = YAML::Load("model: rabbit\n");
  io::apply_override(root, "model.links.torso.mass_kg=14");
  want.link[2].mass_kg = 14;
  EXPECT_EQ(io::scenario_from_yaml(root).model, want);
  root = YAML::Load("model: rabbit\n");
  io::apply_override(root, "model.gravity_mps2=9.8");
  EXPECT_EQ(io::scenario_from_yaml(root).model.link, ModelParams::rabbit().link);
  // The resolved dump writes the links out in full and reads back to the same robot.
  sc = io::scenario_from_yaml(YAML::Load("model: rabbit\n"));
  EXPECT_EQ(io::scenario_from_yaml(io::scenario_to_yaml(sc)).model, ModelParams::rabbit());
  try {
    io::scenario_from_yaml(YAML::Load("model: robbit\n"), "f.yaml");
    ADD_FAILURE() << "an unknown robot was accepted";
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("model.base"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rabbit"), std::string::npos) << e.what();
  }
}

// The paper's experiment on RABBIT tells the same story as on the paper's robot:
// classical SMC tracks ~500x better than CTC at the paper's gains, the hybrid's
// WNN adds nothing at lambda_C = 0.1, and every contact holds.
TEST(Rabbit, ShippedSingleStepKeepsThePapersOrdering) {
  const Scenario sc = io::load_scenario_file(kSource / "scenarios/rabbit.yaml");
  ASSERT_EQ(sc.model, ModelParams::rabbit());
  const ScenarioResult r = run_scenario(sc);
  ASSERT_TRUE(r.all_completed());
  ASSERT_EQ(r.runs.size(), 3u);
  for (const auto& run : r.runs) {
    EXPECT_TRUE(run.metrics.contact_valid) << run.spec.name;
    EXPECT_TRUE(run.metrics.swing_foot_clear) << run.spec.name;
  }
  for (int l = 0; l < 4; ++l) {
    EXPECT_GT(r.runs[0].metrics.max_abs_error[l], 100 * r.runs[1].metrics.max_abs_error[l]) << "joint " << l + 1;
    EXPECT_NEAR(r.runs[2].metrics.max_abs_error[l], r.runs[1].metrics.max_abs_error[l],
                1e-3 * r.runs[1].metrics.max_abs_error[l]);
  }
}

TEST(Rabbit, ShippedWalkWalks50StepsWithTheContactValidForEveryController) {
  const WalkScenario sc = load_walk_scenario(kSource / "scenarios/rabbit_walk.yaml");
  ASSERT_EQ(sc.model, ModelParams::rabbit());
  ASSERT_EQ(sc.walk.max_steps, 50);
  for (std::size_t i = 0; i < sc.controllers.size(); ++i) {
    WalkScenario one = sc.only(i);
    one.walk.record = false;
    const WalkResult w = run_walk(one).result;
    EXPECT_EQ(w.status, WalkStatus::Completed) << sc.controllers[i].name << ": " << w.reason;
    EXPECT_EQ(w.steps.size(), 50u);
    EXPECT_TRUE(w.contact().valid) << sc.controllers[i].name;
    for (const auto& s : w.steps) EXPECT_TRUE(s.impact_valid) << sc.controllers[i].name << " step " << s.index;
  }
}

}  // namespace
}  // namespace biped
