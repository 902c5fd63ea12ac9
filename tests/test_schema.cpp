// The schema's contract beyond the message tests: every loader throws the one
// exception type, and the resolved dump is what the reader reads back.
#include <gtest/gtest.h>

#include "biped/campaign/campaign.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace {

using namespace biped;

template <typename F>
std::string scenario_error_of(F load) {
  try {
    load();
  } catch (const io::ScenarioError& e) {
    return e.problems().empty() ? "(no problems)" : e.problems()[0];
  } catch (const std::exception& e) {
    return std::string("not a ScenarioError: ") + e.what();
  }
  return "(no error)";
}

TEST(Schema, EveryLoaderThrowsScenarioError) {
  EXPECT_EQ(scenario_error_of([] { io::scenario_from_yaml(YAML::Load("{sim: {dt_s: 0}}"), "x"); }),
            "sim.dt_s: must be > 0, got 0");
  EXPECT_EQ(scenario_error_of([] { walk_scenario_from_yaml(YAML::Load("{walk: {steps: 0}}"), "x"); }),
            "walk.steps: must lie in 1..100000, got 0");
  EXPECT_EQ(scenario_error_of([] { campaign::campaign_from_yaml(YAML::Load("{campaign: {runs: 0}}"), "x"); }),
            "campaign.runs: must be an integer in 1..1000000000 (digits only), got 0");
}

// The integrator is a key of both engines' sections (walking: RK4 only so far).
TEST(Schema, IntegratorIsAKeyOfSimAndWalk) {
  EXPECT_EQ(io::scenario_from_yaml(YAML::Load("{sim: {integrator: rk4}}"), "x").sim.integrator, Integrator::Rk4);
  EXPECT_EQ(walk_scenario_from_yaml(YAML::Load("{walk: {integrator: rk4}}"), "x").walk.sim.integrator, Integrator::Rk4);
  EXPECT_EQ(scenario_error_of([] { io::scenario_from_yaml(YAML::Load("{sim: {integrator: euler}}"), "x"); }),
            "sim.integrator: must be 'rk4' or 'cvode_bdf', got 'euler'");
  EXPECT_EQ(scenario_error_of([] { walk_scenario_from_yaml(YAML::Load("{walk: {integrator: rk45}}"), "x"); }),
            "walk.integrator: must be one of rk4, got 'rk45' (did you mean 'rk4'?)");
}

TEST(Schema, CampaignErrorKeepsItsHeader) {
  try {
    campaign::campaign_from_yaml(YAML::Load("{campaign: {runs: 0}}"), "f.yaml");
    FAIL();
  } catch (const io::ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("f.yaml: invalid campaign (1 problem):", 0), 0u) << e.what();
  }
}

}  // namespace
