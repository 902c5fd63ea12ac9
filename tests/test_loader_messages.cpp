// Every loader names the key the user wrote and the value as written: one bad
// input per message, for the single-step, walking and campaign loaders, each
// asserting that one problem starts with the exact path and message.
#include <gtest/gtest.h>

#include "biped/campaign/campaign.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"

using namespace biped;

namespace {

enum class Loader { Scenario, Walk, Campaign };

struct Case {
  Loader loader;
  const char* yaml;
  const char* prefix;  // one problem starts with this
};

std::vector<std::string> problems_of(Loader l, const std::string& text) {
  try {
    const YAML::Node root = io::parse_yaml_text(text, "<test>");
    if (l == Loader::Scenario) (void)io::scenario_from_yaml(root, "<test>");
    if (l == Loader::Walk) (void)walk_scenario_from_yaml(root, "<test>");
    if (l == Loader::Campaign) (void)campaign::campaign_from_yaml(root, "<test>");
  } catch (const io::ScenarioError& e) {  // every loader's, CampaignError included
    return e.problems();
  }
  return {};
}

const Case kCases[] = {
    // Single step: every element of a list at its index, a struct's check on its key.
    {Loader::Scenario, "uncertainty: {disturbance: [{}, {}, {}, {}, {phase_rad: .nan}]}",
     "uncertainty.disturbance[4].phase_rad: must be finite, got .nan"},
    {Loader::Scenario, "uncertainty: {disturbance: [{}, {amplitude_Nm: -.inf}, {}, {}, {}]}",
     "uncertainty.disturbance[1].amplitude_Nm: must be finite, got -.inf"},
    {Loader::Scenario, "sim: {torque_limit: [1, 2, 0, 4]}",
     "sim.torque_limit[2]: must be > 0 (use .inf for none), got 0"},
    {Loader::Scenario, "sim: {torque_limit: -1}", "sim.torque_limit: must be > 0 (use .inf for none), got -1"},
    {Loader::Scenario, "model: {gravity_mps2: 1e300}", "model.gravity_mps2: must lie in (0, 100], got 1e300"},
    {Loader::Scenario, "model: {gravity_mps2: 0}", "model.gravity_mps2: must lie in (0, 100], got 0"},
    {Loader::Scenario, "model: {links: {torso: {inertia_kgm2: 1e9}}}",
     "model.links.torso.inertia_kgm2: must lie in (0, 1000], got 1e9"},
    {Loader::Scenario, "model: {links: [{}, {length_m: 20}, {}, {}, {}]}",
     "model.links[1].length_m: must lie in (0, 10], got 20"},
    {Loader::Scenario, "model: {links: [{}, {}, {mass_kg: 1e5}, {}, {}]}",
     "model.links[2].mass_kg: must lie in (0, 1000], got 1e5"},
    {Loader::Scenario, "model: {links: {torso: {com_m: 0.9}}}",
     "model.links.torso.com_m: must lie in [0, length_m = 0.486], got 0.9"},
    {Loader::Scenario, "uncertainty: {mass_factor: [1, 1, 1, 1, 0]}",
     "uncertainty.mass_factor[4]: must lie in (0, 100], got 0"},
    {Loader::Scenario, "uncertainty: {length_factor: .inf}",
     "uncertainty.length_factor: must lie in (0, 10], got .inf"},
    {Loader::Scenario, "uncertainty: {torso_mass_period_s: 0}", "uncertainty.torso_mass_period_s: must be > 0, got 0"},
    {Loader::Scenario, "uncertainty: {torso_mass_amplitude: -1}",
     "uncertainty.torso_mass_amplitude: must lie in (-1, 1) so the mass stays positive, got -1"},
    {Loader::Scenario, "sim: {joint_limits: {lower: [0, 0, 0, 0, 0], upper: [1, 1, -1, 1, 1]}}",
     "sim.joint_limits.upper[2]: must be > lower[2] = 0, got -1"},
    {Loader::Scenario, "sim: {joint_limits: {lower: [0, 0, .nan, 0, 0]}}",
     "sim.joint_limits.lower[2]: must not be .nan, got .nan"},
    {Loader::Scenario, "sim: {contact: {mu: 0}}", "sim.contact.mu: must be > 0, got 0"},
    {Loader::Scenario, "sim: {substeps: 5000}", "sim.substeps: must lie in 1..1000, got 5000"},
    {Loader::Scenario, "sim: {dt_s: .inf}", "sim.dt_s: must be finite and > 0, got .inf"},
    {Loader::Scenario, "sim: {min_hip_height_m: .nan}", "sim.min_hip_height_m: must be finite, got .nan"},
    {Loader::Scenario, "sim: {duration_s: 0.9}",
     "sim.duration_s: must be <= gait.period_s = 0.6 s (the reference covers one step), got 0.9"},
    {Loader::Scenario, "gait: {period_s: 0.5}\nsim: {duration_s: 0.6}",
     "sim.duration_s: must be <= gait.period_s = 0.5 s (the reference covers one step), got 0.6"},
    {Loader::Scenario, "trials: 100000", "trials: at most 1e+07 integration steps per controller"},
    {Loader::Scenario, "trials: 1e3", "trials: must be an integer, got '1e3'"},
    {Loader::Scenario, "initial: {dq_offset: [0, 0, 0, .inf, 0]}", "initial.dq_offset[3]: must be finite, got .inf"},
    {Loader::Scenario, "gait: {torso_angle_rad: 2}", "gait.torso_angle_rad: must lie in (-pi/2, pi/2), got 2"},
    {Loader::Scenario, "gait: {step_length_m: 1e300}", "gait.step_length_m: must lie in (0, 10], got 1e300"},
    {Loader::Scenario, "gait: {pendulum_length_m: 1e-9}", "gait.pendulum_length_m: too short for gait.period_s = 0.6"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {input_scale: [1, 1, 0, 1, 1]}}}]",
     "controllers[0].smc.wnn.input_scale[2]: must be > 0, got 0"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {centre_min: 2}}}]",
     "controllers[0].smc.wnn.centre_min: must be <= centre_max = 1, got 2"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {dilation_min: 1, dilation_max: 0.5}}}]",
     "controllers[0].smc.wnn.dilation_max: must be >= dilation_min = 1, got 0.5"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {nodes: 300}}}]",
     "controllers[0].smc.wnn.nodes: must lie in 1..256, got 300"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {inputs: [e, de]}}}]",
     "controllers[0].smc.wnn.inputs: need one scale per input (2 inputs, 5 scales)"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {grid_inputs: [0, 9]}}}]",
     "controllers[0].smc.wnn.grid_inputs[1]: must lie in 0..4, got 9"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {wnn: {seed: -1}}}]",
     "controllers[0].smc.wnn.seed: must be an integer in 0..18446744073709551615, got '-1'"},
    {Loader::Scenario, "controllers: [{kind: hybrid_smc, smc: {lambda_c: [0.1, -1, 0.1, 0.1]}}]",
     "controllers[0].smc.lambda_c[1]: must be >= 0, got -1"},
    {Loader::Scenario, "controllers: [{kind: ctc, ctc: {kd: -5}}]", "controllers[0].ctc.kd: must be >= 0, got -5"},
    {Loader::Scenario, "controllers: [{kind: smc, smc: {phi: .nan}}]",
     "controllers[0].smc.phi: must be finite and > 0, got .nan"},
    // Walking: the walking keys, the walking names.
    {Loader::Walk, "uncertainty: {disturbance: [{}, {}, {}, {}, {phase_rad: .nan}]}",
     "uncertainty.disturbance[4].phase_rad: must be finite, got .nan"},
    {Loader::Walk, "uncertainty: {mass_factor: [1, 1, 1, 1, -2]}",
     "uncertainty.mass_factor[4]: must lie in (0, 100], got -2"},
    {Loader::Walk, "uncertainty: {disturbance_scale: -1}", "uncertainty.disturbance_scale: unknown key"},
    {Loader::Walk, "uncertainty: {base: strong}", "uncertainty.base: must be 'paper' or 'none', got 'strong'"},
    {Loader::Walk, "model: {links: [{}, {}, {}, {}, {mass_kg: 0}]}",
     "model.links[4].mass_kg: must lie in (0, 1000], got 0"},
    {Loader::Walk, "model: {links: {stance_shank: {length_m: 0.1}}}",
     "model.links.stance_shank.com_m: must lie in [0, length_m = 0.1]"},
    {Loader::Walk, "model: {gravity_mps2: 1e300}", "model.gravity_mps2: must lie in (0, 100], got 1e300"},
    // Walking takes every single-step controller key, at the same paths.
    {Loader::Walk, "controllers: [{kind: hybrid_smc, smc: {wnn: {seed: -1}}}]",
     "controllers[0].smc.wnn.seed: must be an integer in 0..18446744073709551615, got '-1'"},
    {Loader::Walk, "controllers: [{kind: hybrid_smc, smc: {wnn: {seed: 18446744073709551616}}}]",
     "controllers[0].smc.wnn.seed: must be an integer in 0..18446744073709551615, got '18446744073709551616'"},
    {Loader::Walk, "controllers: [{kind: hybrid_smc, smc: {wnn: {nodes: 0}}}]",
     "controllers[0].smc.wnn.nodes: must lie in 1..256, got 0"},
    {Loader::Walk, "controllers: [{kind: smc, smc: {phi: \"0.1\"}}]",
     "controllers[0].smc.phi: must be a number, got string '0.1' (remove the quotes)"},
    {Loader::Walk, "controllers: [{kind: ctc, ctc: {kp: [1, -2, 3, 4]}}]",
     "controllers[0].ctc.kp[1]: must be >= 0, got -2"},
    // The known kinds are the registry's (in this binary also the toy of test_controller_registry.cpp).
    {Loader::Walk, "controllers: [{kind: pid}]", "controllers[0].kind: must be one of ctc, smc, hybrid_smc"},
    {Loader::Walk, "controllers: [{smc: {phi: 0.1}}]", "controllers[0].kind: required (one of ctc, smc, hybrid_smc"},
    {Loader::Walk, "controllers: [{kind: hybrid_smc, smc: {wnn_seed: 1}}]", "controllers[0].smc.wnn_seed: unknown key"},
    {Loader::Walk, "gait: {kind: phase, period_s: 0.6}",
     "gait.period_s: unknown key; known keys here: kind, step_length_m, hip_height_m, clearance_m, torso_angle_rad, "
     "hip_bob_m"},
    {Loader::Walk, "walk: {}\ngait: {kind: clock, hip_bob_m: 0.1}",
     "gait.hip_bob_m: unknown key; known keys here: kind, "
     "step_length_m, period_s"},
    {Loader::Walk, "gait: {kind: time}", "gait.kind: must be one of phase, clock, bezier, got 'time'"},
    {Loader::Walk, "gait: {hip_bob_m: 0.4}", "gait.hip_bob_m: need |hip_bob_m| < hip_height_m / 2"},
    {Loader::Walk, "gait: {torso_angle_rad: 1.3}", "gait.torso_angle_rad: must lie in (-1.2, 1.2), got 1.3"},
    {Loader::Walk, "walk: {}\ngait: {kind: clock, period_s: 0}", "gait.period_s: must lie in (0, 60], got 0"},
    {Loader::Walk, "walk: {}\ngait: {kind: clock, hip_height_m: 0.9}", "gait: the stance leg cannot reach"},
    // The keys of older walking files are named, not ignored.
    {Loader::Walk, "controller: {kind: smc}", "controller: unknown key"},
    {Loader::Walk, "clock_gait: {period_s: 0.6}", "clock_gait: unknown key"},
    {Loader::Walk, "initial: {phase_rate_per_s: 0}", "initial.phase_rate_per_s: must lie in (0, 100], got 0"},
    {Loader::Walk, "walk: {dt_s: 1e-12}", "walk.dt_s: must lie in [1e-06, 0.1], got 1e-12"},
    {Loader::Walk, "walk: {dt_s: \"0.001\"}", "walk.dt_s: must be a number, got string '0.001' (remove the quotes)"},
    {Loader::Walk, "walk: {steps: 2.5}", "walk.steps: must be an integer, got '2.5'"},
    {Loader::Walk, "walk: {steps: 0}", "walk.steps: must lie in 1..100000, got 0"},
    {Loader::Walk, "walk: {max_time_s: 1e6, steps: 100000, max_step_time_s: 100}",
     "walk.dt_s: at most 1e+07 integration steps per walk"},
    {Loader::Walk, "walk: {record_every: 0}", "walk.record_every: must be >= 1, got 0"},
    {Loader::Walk, "walk: {max_time_s: 9000, steps: 10000, dt_s: 0.001}",
     "walk.record_every: at most 1e+06 recorded rows per walk"},
    {Loader::Walk, "walk: {scuff_fall_m: 1e-5}", "walk.scuff_fall_m: need scuff_fall_m >= scuff_report_m"},
    {Loader::Walk, "walk: {reset_integral_at_impact: yes}",
     "walk.reset_integral_at_impact: must be true or false, got 'yes'"},
    {Loader::Walk, "walk: {post_impact_blend_tau: 2}",
     "walk.post_impact_blend_tau: must be in [0, 1] (0 = off), got 2"},
    {Loader::Walk, "reference: phase", "reference: unknown key"},
    {Loader::Walk, "controllers: []", "controllers: at least one controller is required"},
    // Campaign distributions: each bound and parameter at its own path.
    {Loader::Campaign, "campaign: {runs: 2, seed: 1}\nuncertainty: {mass_factor: [{uniform: [1, .inf]}, 2, 1, 2, 2]}",
     "uncertainty.mass_factor[0].uniform[1]: must be finite, got .inf"},
    {Loader::Campaign, "campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {uniform: [\"0.2\", 0.3]}}",
     "gait.step_length_m.uniform[0]: must be a number, got string '0.2'"},
    {Loader::Campaign, "campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {normal: {mean: 0.3, std: -1}}}",
     "gait.step_length_m.normal.std: must be >= 0, got -1"},
    {Loader::Campaign, "campaign: {runs: 2, seed: 1}\ngait: {step_length_m: {normal: {mean: .nan, std: 1}}}",
     "gait.step_length_m.normal.mean: must be finite, got .nan"},
    {Loader::Campaign,
     "campaign: {runs: 2, seed: 1}\nuncertainty: {disturbance: [{}, {}, {}, {}, {phase_rad: {uniform: [.nan, 1]}}]}",
     "uncertainty.disturbance[4].phase_rad.uniform[0]: must be finite, got .nan"},
    {Loader::Campaign, "campaign: {runs: 2, seed: 1}\nmodel: {gravity_mps2: {uniform: [200, 300]}}",
     "sample 0: model.gravity_mps2: must lie in (0, 100], got 2"},
};

}  // namespace

TEST(LoaderMessages, EachBadInputNamesTheKeyAndTheValueAsWritten) {
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.yaml);
    const auto pr = problems_of(c.loader, c.yaml);
    bool found = false;
    for (const auto& p : pr) found = found || p.rfind(c.prefix, 0) == 0;
    std::string got;
    for (const auto& p : pr) got += "\n  " + p;
    EXPECT_TRUE(found) << "no problem starts with: " << c.prefix << "\ngot:" << got;
  }
}

// A walking file's model has the single-step keys (one schema): a link is named
// the way the file writes it, by name or by index.
TEST(LoaderMessages, ListElementsGetTheirIndexScalarsTheirKey) {
  auto pr = problems_of(Loader::Walk, "model: {links: {swing_shank: {inertia_kgm2: -1}}}");
  ASSERT_EQ(pr.size(), 1u);
  EXPECT_EQ(pr[0], "model.links.swing_shank.inertia_kgm2: must lie in (0, 1000], got -1");
  pr = problems_of(Loader::Walk, "model: {links: [{}, {}, {}, {}, {inertia_kgm2: -1}]}");
  ASSERT_EQ(pr.size(), 1u);
  EXPECT_EQ(pr[0], "model.links[4].inertia_kgm2: must lie in (0, 1000], got -1");
}

// A million unknown keys must not print a million lines: every problem is
// counted, the first 50 are listed.
TEST(LoaderMessages, ProblemsAreCappedAndCounted) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "k" + std::to_string(i) + ": 1\n";
  for (const Loader l : {Loader::Scenario, Loader::Walk}) {
    try {
      const YAML::Node root = io::parse_yaml_text(text, "<many>");
      if (l == Loader::Scenario)
        (void)io::scenario_from_yaml(root, "<many>");
      else
        (void)walk_scenario_from_yaml(root, "<many>");
      FAIL() << "accepted";
    } catch (const io::ScenarioError& e) {
      EXPECT_EQ(e.problems().size(), io::kMaxListedProblems);
      EXPECT_EQ(e.omitted(), 1000u - io::kMaxListedProblems);
      const std::string w = e.what();
      EXPECT_NE(w.find("<many>: invalid scenario (1000 problems):"), std::string::npos) << w.substr(0, 200);
      EXPECT_NE(w.find("\n  ... and 950 more"), std::string::npos);
      EXPECT_EQ(std::count(w.begin(), w.end(), '\n'), 51);
    }
  }
}

// Bytes that are not UTF-8 reach messages as \xNN (one line, printable).
TEST(LoaderMessages, NonUtf8ValuesArePrintedEscaped) {
  const auto pr = problems_of(Loader::Scenario,
                              "name: \"a\xff"
                              "b\"\nsim: {mode: \"\xfe\"}\n");
  ASSERT_EQ(pr.size(), 2u);
  EXPECT_NE(pr[0].find("got 'a\\xffb'"), std::string::npos) << pr[0];
  EXPECT_EQ(pr[1], "sim.mode: must be 'continuous' or 'sampled', got string '\\xfe'");
  // A description is free text: accepted as it is.
  EXPECT_EQ(io::scenario_from_yaml(io::parse_yaml_text("description: \"caf\xe9\"", "<t>")).description, "caf\xe9");
}
