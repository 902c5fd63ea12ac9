// Scenario files: defaults, strict errors (path + value), overrides, round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "biped/scenario/scenario_yaml.hpp"

#include "support.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::test_support;
using biped::io::ScenarioError;

namespace {

const fs::path kSource = BIPED_SOURCE_DIR;

Scenario from_text(const std::string& text) { return io::scenario_from_yaml(YAML::Load(text), "<test>"); }

std::vector<std::string> problems_of(const std::string& text) {
  try {
    from_text(text);
  } catch (const ScenarioError& e) {
    return e.problems();
  }
  return {};
}

bool any_contains(const std::vector<std::string>& v, const std::string& needle) {
  for (const auto& s : v)
    if (s.find(needle) != std::string::npos) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "\n  " + x;
  return s;
}

// Field-by-field equality of two scenarios (what the simulation uses).
void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(a.model.link[i].mass_kg, b.model.link[i].mass_kg) << i;
    EXPECT_EQ(a.model.link[i].inertia_kgm2, b.model.link[i].inertia_kgm2) << i;
    EXPECT_EQ(a.model.link[i].length_m, b.model.link[i].length_m) << i;
    EXPECT_EQ(a.model.link[i].com_m, b.model.link[i].com_m) << i;
    EXPECT_EQ(a.uncertainty.mass_factor[i], b.uncertainty.mass_factor[i]) << i;
    EXPECT_EQ(a.uncertainty.length_factor[i], b.uncertainty.length_factor[i]) << i;
    EXPECT_EQ(a.uncertainty.disturbance[i].amplitude, b.uncertainty.disturbance[i].amplitude) << i;
    EXPECT_EQ(a.uncertainty.disturbance[i].omega_radps, b.uncertainty.disturbance[i].omega_radps) << i;
    EXPECT_EQ(a.uncertainty.disturbance[i].phase_rad, b.uncertainty.disturbance[i].phase_rad) << i;
  }
  EXPECT_EQ(a.model.gravity_mps2, b.model.gravity_mps2);
  EXPECT_EQ(a.uncertainty.torso_mass_amplitude, b.uncertainty.torso_mass_amplitude);
  EXPECT_EQ(a.uncertainty.torso_mass_period_s, b.uncertainty.torso_mass_period_s);
  EXPECT_EQ(a.gait.step_length_m, b.gait.step_length_m);
  EXPECT_EQ(a.gait.period_s, b.gait.period_s);
  EXPECT_EQ(a.gait.hip_height_m, b.gait.hip_height_m);
  EXPECT_EQ(a.gait.clearance_m, b.gait.clearance_m);
  EXPECT_EQ(a.gait.torso_angle_rad, b.gait.torso_angle_rad);
  EXPECT_EQ(a.gait.pendulum_length_m, b.gait.pendulum_length_m);
  EXPECT_EQ(a.initial_q_offset, b.initial_q_offset);
  EXPECT_EQ(a.initial_dq_offset, b.initial_dq_offset);
  EXPECT_EQ(a.sim.mode, b.sim.mode);
  EXPECT_EQ(a.sim.dt_s, b.sim.dt_s);
  EXPECT_EQ(a.sim.duration_s, b.sim.duration_s);
  EXPECT_EQ(a.sim.substeps, b.sim.substeps);
  EXPECT_EQ(a.sim.record_every, b.sim.record_every);
  EXPECT_EQ(a.sim.min_hip_height_m, b.sim.min_hip_height_m);
  EXPECT_EQ(a.sim.limits.lower, b.sim.limits.lower);
  EXPECT_EQ(a.sim.limits.upper, b.sim.limits.upper);
  EXPECT_EQ(a.sim.torque_limit, b.sim.torque_limit);
  EXPECT_EQ(a.sim.contact.mu, b.sim.contact.mu);
  EXPECT_EQ(a.sim.stop_on_contact_violation, b.sim.stop_on_contact_violation);
  EXPECT_EQ(a.trials, b.trials);
  ASSERT_EQ(a.controllers.size(), b.controllers.size());
  for (std::size_t i = 0; i < a.controllers.size(); ++i) {
    const auto &x = a.controllers[i], &y = b.controllers[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.kind, y.kind);
    ASSERT_EQ(x.params.type(), y.params.type());
    if (x.kind == "ctc") {
      EXPECT_EQ(x.params_as<CtcParams>().kp, y.params_as<CtcParams>().kp);
      EXPECT_EQ(x.params_as<CtcParams>().kd, y.params_as<CtcParams>().kd);
      continue;
    }
    if (x.kind != "smc" && x.kind != "hybrid_smc") {  // another registered kind: its written keys
      YAML::Emitter ex, ey;
      io::emit_yaml(ex, io::controller_to_yaml(x));
      io::emit_yaml(ey, io::controller_to_yaml(y));
      EXPECT_EQ(std::string(ex.c_str()), std::string(ey.c_str())) << x.name;
      continue;
    }
    EXPECT_EQ(x.params_as<SmcParams>().lambda1, y.params_as<SmcParams>().lambda1);
    EXPECT_EQ(x.params_as<SmcParams>().lambda2, y.params_as<SmcParams>().lambda2);
    EXPECT_EQ(x.params_as<SmcParams>().k, y.params_as<SmcParams>().k);
    EXPECT_EQ(x.params_as<SmcParams>().phi, y.params_as<SmcParams>().phi);
    EXPECT_EQ(x.params_as<SmcParams>().observer, y.params_as<SmcParams>().observer);
    EXPECT_EQ(x.params_as<SmcParams>().compensator, y.params_as<SmcParams>().compensator);
    EXPECT_EQ(x.params_as<SmcParams>().lambda_c, y.params_as<SmcParams>().lambda_c);
    EXPECT_EQ(x.params_as<SmcParams>().lambda_e, y.params_as<SmcParams>().lambda_e);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.inputs, y.params_as<SmcParams>().wnn.inputs);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.input_scale, y.params_as<SmcParams>().wnn.input_scale);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.nodes, y.params_as<SmcParams>().wnn.nodes);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.centre_min, y.params_as<SmcParams>().wnn.centre_min);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.centre_max, y.params_as<SmcParams>().wnn.centre_max);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.dilation_min, y.params_as<SmcParams>().wnn.dilation_min);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.dilation_max, y.params_as<SmcParams>().wnn.dilation_max);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.seed, y.params_as<SmcParams>().wnn.seed);
    EXPECT_EQ(x.params_as<SmcParams>().wnn.grid_inputs, y.params_as<SmcParams>().wnn.grid_inputs);
    EXPECT_EQ(x.params_as<SmcParams>().sigma, y.params_as<SmcParams>().sigma);
    EXPECT_EQ(x.params_as<SmcParams>().dead_zone, y.params_as<SmcParams>().dead_zone);
  }
}

Scenario round_trip(const Scenario& sc) { return from_text(io::scenario_to_yaml_text(sc)); }

}  // namespace

TEST(ScenarioYaml, EmptyMapIsThePaperExperiment) {
  Scenario paper = Scenario::paper();
  paper.description.clear();  // the description is not defaulted to the paper's
  expect_same(from_text("{}"), paper);
}

TEST(ScenarioYaml, PaperFileIsThePaperExperiment) {
  Scenario paper = Scenario::paper();
  Scenario file = io::load_scenario_file(kSource / "scenarios/paper.yaml");
  file.description = paper.description;
  expect_same(file, paper);
  EXPECT_EQ(file.uncertainty.disturbance[1].phase_rad, std::numbers::pi / 2);
}

TEST(ScenarioYaml, ControllerKindDecidesDefaultGains) {
  const Scenario sc = from_text("controllers: [{kind: smc}, {kind: hybrid_smc}, {kind: ctc, ctc: {kp: 4}}]");
  ASSERT_EQ(sc.controllers.size(), 3u);
  EXPECT_EQ(sc.controllers[0].name, "smc");
  EXPECT_FALSE(sc.controllers[0].params_as<SmcParams>().observer);
  EXPECT_FALSE(sc.controllers[0].params_as<SmcParams>().compensator);
  EXPECT_TRUE(sc.controllers[1].params_as<SmcParams>().observer);
  EXPECT_TRUE(sc.controllers[1].params_as<SmcParams>().compensator);
  EXPECT_EQ(sc.controllers[2].params_as<CtcParams>().kp, Vec4::Constant(4.0));
  EXPECT_EQ(sc.controllers[2].params_as<CtcParams>().kd, Vec4::Constant(500.0));
}

TEST(ScenarioYaml, LinksAsListOrMapByName) {
  const Scenario a = from_text("model: {links: {torso: {mass_kg: 20}, swing_shank: {length_m: 0.34}}}");
  EXPECT_EQ(a.model.link[2].mass_kg, 20.0);
  EXPECT_EQ(a.model.link[4].length_m, 0.34);
  EXPECT_EQ(a.model.link[0].mass_kg, ModelParams::paper().link[0].mass_kg);
  const Scenario b = from_text("model: {links: [{}, {}, {mass_kg: 20}, {}, {length_m: 0.34}]}");
  EXPECT_EQ(b.model.link[2].mass_kg, 20.0);
  EXPECT_EQ(b.model.link[4].length_m, 0.34);
}

TEST(ScenarioYaml, UncertaintyNoneAndDefaultsFollowTheGaitPeriod) {
  const Scenario none = from_text("uncertainty: none");
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(none.uncertainty.mass_factor[i], 1.0);
    EXPECT_EQ(none.uncertainty.disturbance[i].amplitude, 0.0);
  }
  EXPECT_EQ(none.uncertainty.torso_mass_amplitude, 0.0);
  const Scenario slow = from_text("gait: {period_s: 0.8}");
  EXPECT_EQ(slow.uncertainty.torso_mass_period_s, 0.8);
  EXPECT_EQ(slow.sim.duration_s, 0.8);
  const Scenario nd = from_text("uncertainty: {disturbance: none}");
  EXPECT_EQ(nd.uncertainty.mass_factor[0], 2.0);
  EXPECT_EQ(nd.uncertainty.disturbance[0].amplitude, 0.0);
}

TEST(ScenarioYaml, TorqueLimitAcceptsInfAndScalars) {
  const Scenario a = from_text("sim: {torque_limit: [.inf, 50, .inf, 1e2]}");
  EXPECT_TRUE(std::isinf(a.sim.torque_limit[0]));
  EXPECT_EQ(a.sim.torque_limit[1], 50.0);
  EXPECT_EQ(a.sim.torque_limit[3], 100.0);
  const Scenario b = from_text("sim: {torque_limit: 75}");
  EXPECT_EQ(b.sim.torque_limit, Vec4::Constant(75.0));
}

TEST(ScenarioYaml, AllProblemsAtOnceEachWithPathAndValue) {
  const auto p = problems_of(R"(
gait: {period_s: -1, hip_height_m: abc}
sim: {dt_s: 0, mode: fast, colour: red}
controllers:
  - {name: a, kind: hybrid_smc, smc: {phi: -0.1, k: [1, 2, 3], wnn: {inputs: [e, zz], input_scale: [1, 1]}}}
  - {name: a, kind: smc}
  - {name: b}
)");
  const std::vector<std::string> expected = {
      "gait.period_s: must lie in (0, 60], got -1",
      "gait.hip_height_m: must be a number, got 'abc'",
      "sim.dt_s: must be > 0, got 0",
      "sim.mode: must be 'continuous' or 'sampled', got 'fast'",
      "sim.colour: unknown key",
      "controllers[0].smc.phi: must be > 0, got -0.1",
      "controllers[0].smc.k: must be a list of 4 numbers (or one number), got a list of 3 items",
      "controllers[0].smc.wnn.inputs[1]: unknown WNN input 'zz'",
      "controllers[1].name: duplicate controller name 'a' (also controllers[0])",
      "controllers[2].kind: required",
  };
  for (const auto& e : expected) EXPECT_TRUE(any_contains(p, e)) << "missing: " << e << "\ngot:" << joined(p);
}

TEST(ScenarioYaml, UnknownKeySuggestsClosest) {
  const auto p = problems_of("sim: {dt: 0.001}\ncontrolers: []\n");
  EXPECT_TRUE(any_contains(p, "sim.dt: unknown key (did you mean 'dt_s'?)")) << joined(p);
  EXPECT_TRUE(any_contains(p, "controlers: unknown key (did you mean 'controllers'?)")) << joined(p);
}

TEST(ScenarioYaml, ErrorWhatListsEveryProblemOneLineEach) {
  try {
    from_text("gait: {period_s: -1}\nsim: {dt_s: -1}");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("<test>: invalid scenario ("), std::string::npos) << w;
    for (const auto& p : e.problems()) EXPECT_NE(w.find("\n  " + p), std::string::npos) << p;
    EXPECT_EQ(e.source(), "<test>");
  }
}

// Every file in tests/malformed/ is rejected, and each "# expect: TEXT" line of
// the file appears in one of the problems (the field path and the value).
TEST(ScenarioYaml, MalformedFilesAreRejectedWithPathAndValue) {
  const auto files = scenario_files(kSource / "tests/malformed");
  ASSERT_GE(files.size(), 15u);
  for (const auto& f : files) {
    std::ifstream in(f);
    std::vector<std::string> expects;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("# expect: ", 0) == 0) expects.push_back(line.substr(10));
    ASSERT_FALSE(expects.empty()) << f << " has no '# expect:' line";
    try {
      io::load_scenario_file(f);
      ADD_FAILURE() << f << " was accepted";
    } catch (const ScenarioError& e) {
      for (const auto& x : expects)
        EXPECT_TRUE(any_contains(e.problems(), x))
            << f.filename() << ": no problem contains '" << x << "'; got:" << joined(e.problems());
    }
  }
}

TEST(ScenarioYaml, SyntaxErrorNamesFileLineColumn) {
  try {
    io::load_scenario_file(kSource / "tests/malformed/syntax_error.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].find("syntax_error.yaml:6:1:"), std::string::npos) << e.problems()[0];
    EXPECT_NE(e.problems()[0].find("YAML syntax error"), std::string::npos) << e.problems()[0];
  }
}

TEST(ScenarioYaml, MissingFileIsAScenarioError) {
  EXPECT_THROW(io::load_scenario_file(kSource / "tests/malformed/does_not_exist.yaml"), ScenarioError);
}

TEST(ScenarioYaml, ShippedScenariosValidateAndRoundTrip) {
  const auto files = scenario_files(kSource / "scenarios");
  ASSERT_GE(files.size(), 5u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    Scenario sc;
    ASSERT_NO_THROW(sc = io::load_scenario_file(f));
    EXPECT_TRUE(sc.problems().empty());
    expect_same(round_trip(sc), sc);
    // The resolved text is a fixed point.
    EXPECT_EQ(io::scenario_to_yaml_text(round_trip(sc)), io::scenario_to_yaml_text(sc));
  }
}

TEST(ScenarioYaml, RoundTripOfUnusualValues) {
  Scenario sc = Scenario::paper();
  sc.name = "true";  // a name that YAML would read as a bool unless quoted
  sc.description = "null: # not a comment, \"quoted\"\nsecond line";
  sc.gait.step_length_m = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  sc.initial_q_offset << 1e-300, -0.0, 1.0 / 3.0, 5e-324, -2.5e-7;
  sc.sim.torque_limit << 1.0, std::numeric_limits<double>::infinity(), 3e8, 0.25;
  sc.controllers[2].params_as<SmcParams>().wnn.seed = 18446744073709551615ull;
  sc.trials = 3;
  sc.controllers[2].params_as<SmcParams>().k << 1, 2, 3, 4;
  sc.controllers[2].params_as<SmcParams>().wnn.inputs = {WnnInput::Phase, WnnInput::AnkleVelocity};
  sc.controllers[2].params_as<SmcParams>().wnn.input_scale = {1.0, 2.0};
  sc.controllers[2].params_as<SmcParams>().wnn.grid_inputs = {1};
  sc.controllers[2].params_as<SmcParams>().sigma << 0.5, 0, 0, 0;
  sc.controllers[2].params_as<SmcParams>().dead_zone = Vec4::Constant(1e-3);
  ASSERT_TRUE(sc.problems().empty()) << joined(sc.problems());
  expect_same(round_trip(sc), sc);
  // The tree form (without text) round-trips too.
  expect_same(io::scenario_from_yaml(io::scenario_to_yaml(sc)), sc);
}

TEST(ScenarioYaml, OverridesSetScalarsListsAndIndices) {
  YAML::Node root = YAML::LoadFile((kSource / "scenarios/paper.yaml").string());
  io::apply_override(root, "sim.mode=sampled");
  io::apply_override(root, "controllers[2].smc.phi=0.05");
  io::apply_override(root, "controllers[0].ctc.kp[1]=7");  // kp is one number in the file: expanded
  io::apply_override(root, "sim.torque_limit=[50, 60, .inf, 80]");
  io::apply_override(root, "uncertainty.mass_factor[0]=3");
  io::apply_override(root, "model.links[2].mass_kg=20");  // links absent from the file: from the defaults
  io::apply_override(root, "gait.period_s=0.7");
  const Scenario sc = io::scenario_from_yaml(root);
  EXPECT_EQ(sc.sim.mode, SimMode::Sampled);
  EXPECT_EQ(sc.controllers[2].params_as<SmcParams>().phi, 0.05);
  EXPECT_EQ(sc.controllers[0].params_as<CtcParams>().kp, Vec4(1000, 7, 1000, 1000));
  EXPECT_EQ(sc.sim.torque_limit[1], 60.0);
  EXPECT_TRUE(std::isinf(sc.sim.torque_limit[2]));
  EXPECT_EQ(sc.uncertainty.mass_factor[0], 3.0);
  EXPECT_EQ(sc.uncertainty.mass_factor[1], 2.0);
  EXPECT_EQ(sc.model.link[2].mass_kg, 20.0);
  EXPECT_EQ(sc.model.link[1].mass_kg, ModelParams::paper().link[1].mass_kg);
  EXPECT_EQ(sc.gait.period_s, 0.7);
}

TEST(ScenarioYaml, OverridesIntoOmittedSections) {
  // No controllers in the file: the paper's three are materialised first.
  YAML::Node root = YAML::Load("name: x\nuncertainty: none\n");
  io::apply_override(root, "controllers[1].smc.k=300");
  io::apply_override(root, "uncertainty.torso_mass_amplitude=0.1");
  io::apply_override(root, "controllers[3].kind=ctc");  // append
  io::apply_override(root, "controllers[3].name=ctc2");
  const Scenario sc = io::scenario_from_yaml(root);
  ASSERT_EQ(sc.controllers.size(), 4u);
  EXPECT_EQ(sc.controllers[1].kind, "smc");
  EXPECT_EQ(sc.controllers[1].params_as<SmcParams>().k, Vec4::Constant(300.0));
  EXPECT_FALSE(sc.controllers[1].params_as<SmcParams>().observer);
  EXPECT_EQ(sc.controllers[3].name, "ctc2");
  EXPECT_EQ(sc.uncertainty.torso_mass_amplitude, 0.1);
  EXPECT_EQ(sc.uncertainty.mass_factor[0], 1.0);  // still the `none` law otherwise
}

TEST(ScenarioYaml, BadOverridesAreReported) {
  struct Case {
    std::string assignment, message;
  };
  const std::vector<Case> cases = {
      {"sim.dt_s", "must be path=value"},
      {"=3", "bad path"},
      {"sim..dt_s=1", "empty key"},
      {"sim.dt_s[x]=1", "index must be a non-negative integer"},
      {"sim.dt_s=", "missing value"},
      {"sim.dt_s=[1, 2", "is not valid YAML"},
      {"name[0]=x", "cannot index name"},
      {"controllers[9].kind=ctc", "index out of range (the list has 3 items; use [3] to append)"},
      {"sim.mode.x=1", "cannot set key 'x'"},
      {"sim.dt-s=1", "bad path"},
  };
  for (const auto& c : cases) {
    YAML::Node root = YAML::Load("name: x");
    try {
      io::apply_override(root, c.assignment);
      ADD_FAILURE() << c.assignment << " was accepted";
    } catch (const ScenarioError& e) {
      ASSERT_EQ(e.problems().size(), 1u);
      EXPECT_NE(e.problems()[0].find(c.message), std::string::npos) << c.assignment << " -> " << e.problems()[0];
    }
  }
  // A well-formed override to an unknown key is left to the strict loader.
  YAML::Node root = YAML::Load("name: x");
  io::apply_override(root, "sim.dtt_s=0.01");
  EXPECT_THROW(
      {
        try {
          io::scenario_from_yaml(root);
        } catch (const ScenarioError& e) {
          EXPECT_TRUE(any_contains(e.problems(), "sim.dtt_s: unknown key (did you mean 'dt_s'?)"))
              << joined(e.problems());
          throw;
        }
      },
      ScenarioError);
}

TEST(ScenarioYaml, LoadWithOverridesReportsAllBadOnesAndNamesTheFile) {
  try {
    io::load_scenario_file(kSource / "scenarios/paper.yaml", {"sim.dt_s", "gait[0]=1", "sim.mode=sampled"});
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.problems().size(), 2u) << joined(e.problems());
    EXPECT_NE(std::string(e.what()).find("paper.yaml"), std::string::npos);
  }
}

TEST(ScenarioYaml, NameDefaultsToTheFileStem) {
  const fs::path dir = fs::temp_directory_path() / ("biped_yaml_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  { std::ofstream(dir / "my-case.yaml") << "gait: {clearance_m: 0.05}\n"; }
  EXPECT_EQ(io::load_scenario_file(dir / "my-case.yaml").name, "my-case");
  EXPECT_EQ(from_text("{}").name, "paper");
  fs::remove_all(dir);
}
