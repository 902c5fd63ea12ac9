// A campaign applies each drawn value to the parsed base scenario by its path
// (schema::set_number), not by re-parsing YAML: set_number reaches every number
// the reader reads, with the reader's range checks, and a sample set by path is
// the scenario the re-parsed sample tree gives.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <optional>

#include "biped/campaign/campaign.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"

namespace {

using namespace biped;

std::string set(Scenario& sc, const std::string& path, double v) {
  return schema::set_number([&](schema::Visitor& vis) { schema::describe(vis, sc); }, path, v);
}

TEST(SchemaSet, ReachesEveryKindOfNumberByItsPath) {
  Scenario sc = Scenario::paper();
  EXPECT_EQ(set(sc, "model.links.torso.mass_kg", 20), "");
  EXPECT_EQ(sc.model.link[2].mass_kg, 20);
  EXPECT_EQ(set(sc, "model.links[4].length_m", 0.4), "");
  EXPECT_EQ(sc.model.link[4].length_m, 0.4);
  EXPECT_EQ(set(sc, "uncertainty.mass_factor[3]", 1.5), "");
  EXPECT_EQ(sc.uncertainty.mass_factor[3], 1.5);
  EXPECT_EQ(set(sc, "uncertainty.disturbance[1].amplitude_Nm", 0.25), "");
  EXPECT_EQ(sc.uncertainty.disturbance[1].amplitude, 0.25);
  EXPECT_EQ(set(sc, "sim.contact.mu", 0.5), "");
  EXPECT_EQ(sc.sim.contact.mu, 0.5);
  EXPECT_EQ(set(sc, "sim.substeps", 3), "");
  EXPECT_EQ(sc.sim.substeps, 3);
  EXPECT_EQ(set(sc, "controllers[2].smc.phi", 0.05), "");
  EXPECT_EQ(set(sc, "controllers[2].smc.k", 300), "");  // one number for all four joints
  EXPECT_EQ(set(sc, "controllers[2].smc.lambda1[1]", 450), "");
  EXPECT_EQ(set(sc, "controllers[2].smc.wnn.centre_min", -0.5), "");
  const auto& smc = sc.controllers[2].params_as<SmcParams>();
  EXPECT_EQ(smc.phi, 0.05);
  EXPECT_EQ(smc.k, Vec4::Constant(300));
  EXPECT_EQ(smc.lambda1[1], 450);
  EXPECT_EQ(smc.lambda1[0], 500);
  EXPECT_EQ(smc.wnn.centre_min, -0.5);
}

TEST(SchemaSet, ChecksAsTheReaderDoes) {
  Scenario sc = Scenario::paper();
  EXPECT_EQ(set(sc, "sim.dt_s", -1), "sim.dt_s: must be > 0, got -1");
  EXPECT_EQ(sc.sim.dt_s, 0.001);  // unchanged
  EXPECT_EQ(set(sc, "uncertainty.mass_factor[0]", 200), "uncertainty.mass_factor[0]: must lie in (0, 100], got 200");
  EXPECT_EQ(set(sc, "sim.substeps", 2.5), "sim.substeps: must be an integer, got '2.5'");
  EXPECT_EQ(set(sc, "sim.substeps", 0), "sim.substeps: must lie in 1..1000, got 0");
  EXPECT_NE(set(sc, "sim.mode", 1).find("not a number key"), std::string::npos);
  EXPECT_NE(set(sc, "sim.dtt_s", 1).find("not a number key"), std::string::npos);
  EXPECT_NE(set(sc, "controllers[7].smc.phi", 1).find("not a number key"), std::string::npos);
  EXPECT_NE(set(sc, "model.links[", 1).find("not a path"), std::string::npos);
}

// Sample k set by path is the scenario the old way (substitute the draws into
// the YAML tree and parse it) gives, including the keys that default to
// gait.period_s.
TEST(SchemaSet, SampleByPathIsTheReparsedSample) {
  const YAML::Node root = YAML::Load(R"(
name: c
campaign: {runs: 8, seed: 7}
gait: {period_s: {uniform: [0.5, 0.7]}}
model: {links: {torso: {mass_kg: {normal: {mean: 14.79, std: 1}}}}}
uncertainty:
  mass_factor: [{uniform: [1.5, 2.5]}, 2, 1, 2, 2]
  disturbance:
    - {amplitude_Nm: {uniform: [0.2, 0.6]}, omega_radps: 10, phase_rad: 0}
    - {}
    - {}
    - {}
    - {}
controllers:
  - {kind: ctc, ctc: {kp: {uniform: [800, 1200]}}}
  - {kind: hybrid_smc, smc: {phi: {uniform: [0.05, 0.2]}, k: [{uniform: [100, 300]}, 200, 200, 200]}}
)");
  const campaign::Campaign c = campaign::campaign_from_yaml(root, "c.yaml");
  ASSERT_EQ(c.dists.size(), 7u);
  ASSERT_TRUE(c.tree.IsMap()) << YAML::Dump(c.tree);
  for (std::uint64_t k = 0; k < 8; ++k) {
    std::vector<campaign::SampledValue> v;
    const Scenario reparsed = io::scenario_from_yaml(campaign::sample_tree(c.tree, c.dists, c.seed, k, v), "x");
    const Scenario by_path = campaign::sample_scenario(c, k);
    EXPECT_EQ(io::scenario_to_yaml_text(by_path), io::scenario_to_yaml_text(reparsed)) << "sample " << k;
    EXPECT_EQ(by_path.sim.duration_s, by_path.gait.period_s);
    EXPECT_EQ(by_path.uncertainty.torso_mass_period_s, by_path.gait.period_s);
  }
}

TEST(SchemaSet, AnInvalidDrawNamesItsPathAndValue) {
  // A campaign whose sample 0 is valid (the load checks it) and some later ones are not.
  std::optional<campaign::Campaign> c;
  for (int seed = 1; !c && seed < 100; ++seed) {
    try {
      c = campaign::campaign_from_yaml(
          YAML::Load(fmt::format(
              "{{campaign: {{runs: 50, seed: {}}}, sim: {{contact: {{mu: {{uniform: [-0.5, 1]}}}}}}}}", seed)),
          "c.yaml");
    } catch (const io::ScenarioError&) {
    }
  }
  ASSERT_TRUE(c.has_value());
  int invalid = 0;
  for (std::uint64_t k = 0; k < 50; ++k) {
    std::vector<campaign::SampledValue> v;
    try {
      (void)campaign::sample_scenario(*c, k, &v);
    } catch (const io::ScenarioError& e) {
      ++invalid;
      ASSERT_EQ(e.problems().size(), 1u);
      EXPECT_EQ(e.problems()[0], fmt::format("sim.contact.mu: must be > 0, got {}", v[0].value));
    }
  }
  EXPECT_GT(invalid, 0);
}

}  // namespace
