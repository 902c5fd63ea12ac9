// The three robots a file names (`model: paper | rabbit | rabbit_book`) against
// their published tables, each number written here as its source prints it (COMs
// from the hip, from the knee, above the hip) and converted to the code's d_i
// (from the link's lower joint, params.hpp) in the test; `model: rabbit_book` and
// model.rotor in every kind of file, in --set and in the resolved dump; the
// shipped scenarios/rabbit_book.yaml.
#include <gtest/gtest.h>

#include <filesystem>
#include <yaml-cpp/yaml.h>

#include "biped/campaign/campaign.hpp"
#include "biped/model/model.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/scenario.hpp"
#include "support.hpp"

namespace biped {
namespace {

const std::filesystem::path kSource = BIPED_SOURCE_DIR;

// One link as a table gives it: the COM's distance from the joint it is measured from.
struct Published {
  double mass_kg, inertia_kgm2, length_m;
  double com_from_upper_joint_m;  // NaN when the table measures from the lower joint
  double com_from_lower_joint_m;  // NaN when from the upper
};
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

void expect_link(const LinkParams& l, const Published& p, const char* what) {
  SCOPED_TRACE(what);
  EXPECT_DOUBLE_EQ(l.mass_kg, p.mass_kg);
  EXPECT_DOUBLE_EQ(l.inertia_kgm2, p.inertia_kgm2);
  EXPECT_DOUBLE_EQ(l.length_m, p.length_m);
  if (std::isnan(p.com_from_upper_joint_m))
    EXPECT_DOUBLE_EQ(l.com_m, p.com_from_lower_joint_m);
  else
    EXPECT_NEAR(l.length_m - l.com_m, p.com_from_upper_joint_m, 1e-15);
}

// Links in chain order 0 stance shank .. 4 swing shank: the stance leg's lower joint
// is the ankle / knee, the swing leg's too (d_i is measured upright from below).
void expect_robot(const ModelParams& m, const Published& shank, const Published& thigh, const Published& torso) {
  EXPECT_TRUE(m.problems().empty());
  expect_link(m.link[0], shank, "stance shank");
  expect_link(m.link[1], thigh, "stance thigh");
  expect_link(m.link[2], torso, "torso");
  expect_link(m.link[3], thigh, "swing thigh");
  expect_link(m.link[4], shank, "swing shank");
  EXPECT_DOUBLE_EQ(m.gravity_mps2, 9.81);
  EXPECT_EQ(m.rotor, RotorParams{});  // no preset has rotors: model.rotor adds them
}

// The paper's Table 1 gives d_i from the lower joint; the inertia in "kg m" is kg m^2 (docs/MODEL.md §9 E10).
TEST(Presets, PaperIsTable1) {
  expect_robot(ModelParams::paper(), {2.23, 0.033, 0.332, kNone, 0.189}, {5.28, 0.033, 0.302, kNone, 0.236},
               {14.79, 0.033, 0.486, kNone, 0.282});
}

// Chevallereau et al., IEEE CSM 23(5) 2003, Table 1: tibia COM 0.128 m from the knee,
// femur 0.163 m from the hip, torso 0.2 m above the hip.
TEST(Presets, RabbitIsChevallereau2003Table1) {
  expect_robot(ModelParams::rabbit(), {3.2, 0.20, 0.4, 0.128, kNone}, {6.8, 0.47, 0.4, 0.163, kNone},
               {12.0, 1.33, 0.625, kNone, 0.2});
}

// Westervelt et al. 2007 as FROST's five_link_walker.xacro gives it (ayonga/frost-dev
// 5a49a95): pMt 0.24 below the knee, pMf 0.11 below the hip, pMT 0.24 above the hip, lT 0.63.
TEST(Presets, RabbitBookIsFrostsFiveLinkWalker) {
  expect_robot(ModelParams::rabbit_book(), {3.2, 0.2, 0.4, 0.24, kNone}, {6.8, 0.47, 0.4, 0.11, kNone},
               {12.0, 1.33, 0.63, kNone, 0.24});
  // Upright, the COM height by hand: tibias 0.4 - 0.24, femurs 0.8 - 0.11, torso 0.8 + 0.24.
  const ModelParams r = ModelParams::rabbit_book();
  const double by_hand = (2 * 3.2 * (0.4 - 0.24) + 2 * 6.8 * (0.8 - 0.11) + 12.0 * (0.8 + 0.24)) / 32.0;
  EXPECT_NEAR(Model(r).position(Point::Com, Vec5::Zero())[1], by_hand, 1e-12);
}

TEST(Presets, NamesAndUnknownNames) {
  EXPECT_EQ(ModelParams::preset_names(), (std::vector<std::string>{"paper", "rabbit", "rabbit_book"}));
  for (const auto& n : ModelParams::preset_names()) EXPECT_NO_THROW(ModelParams::preset(n));
  test_support::expect_throw_with<std::invalid_argument>([] { ModelParams::preset("rabit"); },
                                                         {"paper, rabbit or rabbit_book", "'rabit'"});
}

TEST(Presets, RabbitBookAndRotorsInEveryKindOfFile) {
  Scenario sc = io::scenario_from_yaml(YAML::Load("model: rabbit_book\n"));
  EXPECT_EQ(sc.model, ModelParams::rabbit_book());
  sc = io::scenario_from_yaml(
      YAML::Load("model: {base: rabbit_book, rotor: {inertia_kgm2: 3.32e-4, gear_ratio: 50}}\n"));
  ModelParams want = ModelParams::rabbit_book();
  want.rotor = {3.32e-4, 50.0};
  EXPECT_EQ(sc.model, want);
  // --set on `model: rabbit_book` starts from that robot; a rotor key adds the section.
  YAML::Node root = YAML::Load("model: rabbit_book\n");
  io::apply_override(root, "model.rotor.inertia_kgm2=3.32e-4");
  io::apply_override(root, "model.rotor.gear_ratio=50");
  EXPECT_EQ(io::scenario_from_yaml(root).model, want);
  // The resolved dump writes the rotors only when set, and reads back to the same robot.
  EXPECT_FALSE(io::scenario_to_yaml(Scenario::paper())["model"]["rotor"].IsDefined());
  Scenario geared = Scenario::paper();
  geared.model = want;
  const YAML::Node dump = io::scenario_to_yaml(geared);
  ASSERT_TRUE(dump["model"]["rotor"].IsMap());
  EXPECT_EQ(io::scenario_from_yaml(dump).model, want);
  // A walking file and a campaign read the same section.
  const WalkScenario w = walk_scenario_from_yaml(
      YAML::Load("model: {base: rabbit_book, rotor: {inertia_kgm2: 3.32e-4, gear_ratio: 50}}\nwalk: {steps: 2}\n"));
  EXPECT_EQ(w.model, want);
  const campaign::Campaign c = campaign::campaign_from_yaml(
      YAML::Load("name: c\ncampaign: {runs: 4}\ngait: {step_length_m: 0.38, period_s: 0.67, hip_height_m: 0.75}\n"
                 "model: {base: rabbit_book, rotor: {inertia_kgm2: {uniform: [0, 1e-3]}, gear_ratio: 50}}\n"),
      "c.yaml");
  EXPECT_EQ(c.base.model.link, ModelParams::rabbit_book().link);
  EXPECT_EQ(c.base.model.rotor.gear_ratio, 50.0);
  ASSERT_EQ(c.dists.size(), 1u);
  EXPECT_EQ(c.dists[0].path, "model.rotor.inertia_kgm2");
}

// Bad rotors are refused, naming the key and the value as written.
TEST(Presets, BadRotorsAreRefusedNamingTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"model: {rotor: {inertia_kgm2: -1e-4}}", "model.rotor.inertia_kgm2: must lie in [0, 1], got -1e-4"},
      {"model: {rotor: {gear_ratio: 0}}", "model.rotor.gear_ratio: must lie in (0, 1000], got 0"},
      {"model: {rotor: {inertia_kgm2: .nan}}", "model.rotor.inertia_kgm2"},
      {"model: {rotor: {gear_ratio: .nan}}", "model.rotor.gear_ratio"},
      {"model: {rotor: {inertia: 1}}", "model.rotor.inertia"},
  };
  for (const auto& c : cases) {
    const char* text = c.first;  // not a structured binding: clang 14 cannot capture one in a lambda
    test_support::expect_throw_with<io::ScenarioError>([&] { io::scenario_from_yaml(YAML::Load(text), "f.yaml"); },
                                                       {c.second});
  }
  // The struct's own check, for a robot built in code.
  ModelParams p = ModelParams::rabbit_book();
  p.rotor = {-1.0, 0.0};
  test_support::expect_throw_with<InvalidModel>([&] { Model m(p); }, {"model.rotor.inertia_kgm2: must be >= 0, got -1",
                                                                      "model.rotor.gear_ratio: must be > 0, got 0"});
  p.rotor = {1e300, 1e300};
  test_support::expect_throw_with<InvalidModel>([&] { Model m(p); }, {"model.rotor: the reflected inertia"});
}

// The robot alone, as `biped model` and biped.Model read it.
TEST(Presets, ModelFromYamlIsTheScenarioReader) {
  EXPECT_EQ(io::model_from_yaml(YAML::Node(), {}, "x"), ModelParams::paper());
  EXPECT_EQ(io::model_from_yaml(YAML::Node("rabbit"), {}, "x"), ModelParams::rabbit());
  ModelParams want = ModelParams::rabbit_book();
  want.rotor = {3.32e-4, 50.0};
  EXPECT_EQ(io::model_from_yaml(YAML::Node("rabbit_book"),
                                {"model.rotor.inertia_kgm2=3.32e-4", "model.rotor.gear_ratio=50"}, "x"),
            want);
  EXPECT_EQ(io::model_from_yaml(YAML::Node("paper"), {"model=rabbit_book"}, "x"), ModelParams::rabbit_book());
  EXPECT_EQ(
      io::model_from_yaml(YAML::Load("{base: rabbit_book, rotor: {inertia_kgm2: 3.32e-4, gear_ratio: 50}}"), {}, "x"),
      want);
  test_support::expect_throw_with<io::ScenarioError>(
      [] { io::model_from_yaml(YAML::Node("rabbit_book"), {"model.rotor.gear_ratio=0"}, "biped model"); },
      {"biped model", "model.rotor.gear_ratio: must lie in (0, 1000], got 0"});
  test_support::expect_throw_with<io::ScenarioError>(
      [] { io::model_from_yaml(YAML::Node("paper"), {"sim.dt_s=0.1"}, "biped model"); },
      {"'sim.dt_s': not a model key"});
  test_support::expect_throw_with<io::ScenarioError>(
      [] { io::model_from_yaml(YAML::Node("robbit"), {}, "biped model"); }, {"model.base", "rabbit_book"});
  test_support::expect_throw_with<io::ScenarioError>(
      [] { io::model_from_yaml(YAML::Node("paper"), {"model.links.torso.com_m=0.9"}, "biped model"); },
      {"model.links[2].com_m: must lie in [0, length_m = 0.486], got 0.9"});  // as `biped run --set` names it
}

// The paper's experiment on the book's RABBIT tells the story of scenarios/rabbit.yaml.
TEST(Presets, ShippedRabbitBookSingleStep) {
  const Scenario sc = io::load_scenario_file(kSource / "scenarios/rabbit_book.yaml");
  ASSERT_EQ(sc.model, ModelParams::rabbit_book());
  const Scenario twin = io::load_scenario_file(kSource / "scenarios/rabbit.yaml");
  EXPECT_EQ(sc.gait.step_length_m, twin.gait.step_length_m);
  EXPECT_EQ(sc.gait.period_s, twin.gait.period_s);
  EXPECT_EQ(sc.controllers.size(), twin.controllers.size());
  const ScenarioResult r = run_scenario(sc);
  ASSERT_TRUE(r.all_completed());
  ASSERT_EQ(r.runs.size(), 3u);
  for (const auto& run : r.runs) {
    EXPECT_TRUE(run.metrics.contact_valid) << run.spec.name;
    EXPECT_TRUE(run.metrics.swing_foot_clear) << run.spec.name;
  }
  for (int l = 0; l < 4; ++l)
    EXPECT_GT(r.runs[0].metrics.max_abs_error[l], 100 * r.runs[1].metrics.max_abs_error[l]) << "joint " << l + 1;
}

}  // namespace
}  // namespace biped
