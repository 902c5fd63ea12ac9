#pragma once
// A gait-design file (`biped design FILE --out DIR`, docs/DESIGN.md): the robot,
// the `design:` section (step length, speed, cost, constraints, Bezier degree,
// solver, the start) and the controllers the designed gait's walk.yaml walks it
// with. Read strictly, as every scenario file (schema/visitor.hpp): an unknown
// key or a bad value is named with its path, all at once.
#include <filesystem>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/control/registry.hpp"
#include "biped/design/hzd_design.hpp"
#include "biped/design/multistart.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/schema/visitor.hpp"

namespace biped {

// `sweep: {key, values}`: one design per value of design.KEY, in the order given, each
// started from the previous value's solution (the first from the fitted start).
struct DesignSweep {
  std::string key = "step_length_m";  // step_length_m or speed_mps
  std::vector<double> values;         // empty: no sweep
  bool active() const { return !values.empty(); }
};
// The spec at value i of the sweep (the spec itself without a sweep).
DesignSpec sweep_spec(const DesignSpec& spec, const DesignSweep& sweep, std::size_t i);

struct DesignScenario {
  std::string name = "design";
  std::string description;
  DesignSpec spec;
  DesignSweep sweep;
  DesignStarts starts;  // several starts (design/multistart.hpp); not with a sweep
  // walk.yaml: these controllers, walk_steps steps, friction walk_mu (default: CTC, SMC,
  // hybrid SMC and super-twisting with the walking scenarios' gains).
  std::vector<ControllerSpec> controllers;
  int walk_steps = 50;
  double walk_mu = 0.7;
  DesignScenario();
};

void describe(schema::Visitor& v, DesignScenario& sc);
void describe(schema::Visitor& v, DesignSpec& d);

// A file with a top-level `design:` section.
bool is_design_scenario(const YAML::Node& root);
// Throws io::ScenarioError (a std::invalid_argument) listing every problem.
DesignScenario design_scenario_from_yaml(const YAML::Node& root, const std::string& source = "<yaml>");
DesignScenario load_design_scenario(const std::filesystem::path& path);
// With `--set path=value` overrides applied to the file first (as `biped run --set`).
DesignScenario load_design_scenario(const std::filesystem::path& path, const std::vector<std::string>& overrides);
// Everything that was used, defaults included.
std::string design_scenario_to_yaml_text(const DesignScenario& sc);
// The key tables of a design file (`biped schema --section design`, docs/DESIGN.md): its top
// level, design and walk keys (model and controllers are a scenario's, docs/SCENARIO.md).
std::string design_schema_markdown();

// The designed gait's walk: the robot, the gait, its orbit's s_dot+ as the start,
// the controllers and steps of the design file, the nominal robot.
WalkScenario designed_walk(const DesignScenario& sc, const DesignResult& r);
// gait.yaml: `gait: {kind: bezier, ...}`.
std::string gait_yaml_text(const BezierGaitParams& g);
// summary.json's content.
// With several starts, `starts` (each start's shape, outcome and cost, and the best) too.
std::string design_summary_json(const DesignScenario& sc, const DesignResult& r,
                                const MultistartDesign* starts = nullptr);
// A sweep's folder of value i: "<key>_<value>" (e.g. step_length_m_0.25).
std::string sweep_folder_name(const DesignSweep& sweep, std::size_t i);

}  // namespace biped
