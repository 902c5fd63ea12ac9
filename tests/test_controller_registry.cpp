// A controller kind is one file: this test file defines a toy controller (joint
// PD with gravity compensation, its own two gains), registers it, and then loads
// it from YAML by its kind and runs it in single support, in walking and in a
// campaign, with no other edit anywhere. The same registration gives its
// resolved dump, its summary entry and its figure style.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "biped/campaign/campaign.hpp"
#include "biped/control/registry.hpp"
#include "biped/scenario/figures.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped::toy {

// The whole controller kind: parameters, their schema, the law, its registration.
struct PdGravityParams {
  double kp = 400.0;  // N m/rad
  double kd = 40.0;   // N m s/rad
};

void describe(schema::Visitor& v, PdGravityParams& p) {
  v.number({"kp", "N m/rad", "joint stiffness"}, p.kp, io::yaml::at_least(0.0));
  v.number({"kd", "N m s/rad", "joint damping"}, p.kd, io::yaml::at_least(0.0));
}

// u = G_q(q) - kp e - kd de on the actuated joints (nominal gravity), nothing on the ankle.
class PdGravity final : public Controller {
 public:
  explicit PdGravity(const PdGravityParams& p) : p_(p) {}
  std::string name() const override { return "pd_gravity"; }
  int state_size() const override { return 0; }
  void initial_state(std::span<double>) const override {}
  void compute(const ControlContext& ctx, std::span<const double>, ControlOutput& out,
               std::span<double>) const override {
    out = ControlOutput{};
    for (int j = 1; j < 5; ++j)
      out.tau_q[j] =
          ctx.nominal->G[j] - p_.kp * ((*ctx.q)[j] - ctx.ref->q[j]) - p_.kd * ((*ctx.dq)[j] - ctx.ref->dq[j]);
  }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<PdGravity>(*this); }

 private:
  PdGravityParams p_;
};

ControllerType pd_gravity_type() {
  ControllerType t;
  t.kind = "pd_gravity";
  t.display_name = "PD + gravity";
  t.params_key = "pd";
  t.doc = "test toy: joint PD with nominal gravity compensation";
  t.style = {{"#112233", "#445566"}, "dt (4,4)", 1.5};
  return make_controller_type<PdGravityParams>(
      t, PdGravityParams{}, describe, [](const PdGravityParams& p, const std::string&) -> std::unique_ptr<Controller> {
        return std::make_unique<PdGravity>(p);
      });
}

// The one registration line.
const bool kRegistered = (register_controller_type(pd_gravity_type()), true);

}  // namespace biped::toy

namespace {

using namespace biped;

Scenario scenario_of(const std::string& text) {
  return io::scenario_from_yaml(io::parse_yaml_text(text, "<toy>"), "<toy>");
}

const char* const kToyScenario = R"(
controllers:
  - {name: pd, kind: pd_gravity, pd: {kp: 900, kd: 60}}
  - {name: ctc, kind: ctc}
)";

TEST(ControllerRegistry, ToyIsRegisteredAfterTheBuiltIns) {
  ASSERT_TRUE(toy::kRegistered);
  const auto kinds = controller_kinds();
  ASSERT_GE(kinds.size(), 4u);
  EXPECT_EQ(kinds[0], "ctc");
  EXPECT_EQ(kinds[1], "smc");
  EXPECT_EQ(kinds[2], "hybrid_smc");
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "pd_gravity"), kinds.end());
  EXPECT_THROW(register_controller_type(toy::pd_gravity_type()), std::invalid_argument);  // a kind once
  EXPECT_THROW((void)controller_type("nope"), std::invalid_argument);
}

TEST(ControllerRegistry, ToyLoadsByKindAndRunsInSingleSupport) {
  const Scenario sc = scenario_of(kToyScenario);
  ASSERT_EQ(sc.controllers.size(), 2u);
  EXPECT_EQ(sc.controllers[0].kind, "pd_gravity");
  EXPECT_EQ(sc.controllers[0].params_as<toy::PdGravityParams>().kp, 900.0);
  EXPECT_EQ(sc.controllers[0].params_as<toy::PdGravityParams>().kd, 60.0);
  const ScenarioResult r = run_scenario(sc);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_TRUE(r.runs[0].result.ok()) << r.runs[0].result.reason;
  for (int j = 0; j < 4; ++j) {
    EXPECT_TRUE(std::isfinite(r.runs[0].metrics.max_abs_error[j]));
    EXPECT_LT(r.runs[0].metrics.max_abs_error[j], 0.5);  // it tracks, coarsely
  }
  // The summary names the kind; no observer, so no observer statistics.
  const auto j = io::summary_json(r);
  EXPECT_EQ(j["controllers"]["pd"]["kind"], "pd_gravity");
  EXPECT_FALSE(j["controllers"]["pd"].contains("observer_correlation"));
}

TEST(ControllerRegistry, ToyGainsAreReadStrictlyAndDumpedBack) {
  try {
    (void)scenario_of("controllers: [{kind: pd_gravity, pd: {kq: 1, kd: -1}}]");
    FAIL() << "accepted";
  } catch (const io::ScenarioError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("controllers[0].pd.kq: unknown key (did you mean 'kp'?)"), std::string::npos) << w;
    EXPECT_NE(w.find("controllers[0].pd.kd: must be >= 0, got -1"), std::string::npos) << w;
  }
  try {
    (void)scenario_of("controllers: [{kind: pd_gravity, smc: {phi: 1}}]");
    FAIL() << "accepted";
  } catch (const io::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("controllers[0].smc: not used by kind pd_gravity (its gains go under 'pd:')"),
              std::string::npos)
        << e.what();
  }
  // The resolved dump writes the toy's keys and reads back to the same gains.
  const Scenario sc = scenario_of(kToyScenario);
  const std::string text = io::scenario_to_yaml_text(sc);
  EXPECT_NE(text.find("kind: pd_gravity"), std::string::npos) << text;
  const Scenario back = scenario_of(text);
  EXPECT_EQ(back.controllers[0].params_as<toy::PdGravityParams>().kp, 900.0);
  EXPECT_EQ(back.controllers[0].params_as<toy::PdGravityParams>().kd, 60.0);
}

TEST(ControllerRegistry, ToyWalks) {
  const WalkScenario sc = walk_scenario_from_yaml(io::parse_yaml_text(R"(
controllers: [{kind: pd_gravity, pd: {kp: 900, kd: 60}}]
walk: {steps: 2}
)",
                                                                      "<toy>"),
                                                  "<toy>");
  EXPECT_EQ(sc.controllers.at(0).kind, "pd_gravity");
  const WalkRun run = run_walk(sc);
  ASSERT_FALSE(run.result.rows.empty());
  EXPECT_GT(run.result.end_time_s, 0.0);
  for (const auto& row : run.result.rows) {
    ASSERT_TRUE(row.q.allFinite());
    ASSERT_TRUE(row.u.allFinite());
  }
}

TEST(ControllerRegistry, ToyRunsInACampaignWithSampledGains) {
  const campaign::Campaign c = campaign::campaign_from_yaml(io::parse_yaml_text(R"(
campaign: {runs: 3, seed: 5}
controllers:
  - {name: pd, kind: pd_gravity, pd: {kp: {uniform: [800, 1000]}, kd: 60}}
)",
                                                                                "<toy>"),
                                                            "<toy>");
  ASSERT_EQ(c.controllers, std::vector<std::string>{"pd"});
  ASSERT_EQ(campaign::value_paths(c), std::vector<std::string>{"controllers[0].pd.kp"});
  for (std::uint64_t i = 0; i < 3; ++i) {
    const campaign::SampleRow row = campaign::run_sample(c, i);
    ASSERT_EQ(row.values.size(), 1u);
    EXPECT_GE(row.values[0], 800.0);
    EXPECT_LT(row.values[0], 1000.0);
    EXPECT_EQ(row.controllers[0].status, "completed") << row.controllers[0].reason;
  }
}

TEST(ControllerRegistry, FiguresDrawTheToyInItsRegisteredStyle) {
  const Scenario sc = scenario_of(kToyScenario);
  const ScenarioResult r = run_scenario(sc);
  const auto dir = std::filesystem::temp_directory_path() / "biped_registry_figures";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  (void)io::write_results(dir, r, {});
  const auto scripts = io::write_figure_scripts(dir);
  std::string all;
  for (const auto& s : scripts) {
    std::ifstream in(s);
    std::stringstream ss;
    ss << in.rdbuf();
    all += ss.str();
  }
  EXPECT_NE(all.find("#112233"), std::string::npos);  // the toy's first colour
  EXPECT_NE(all.find("dt (4,4)"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
