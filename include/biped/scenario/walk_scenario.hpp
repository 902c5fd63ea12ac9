#pragma once
// A walking experiment as plain data, loaded strictly from YAML with the
// single-step loader's rules (io/yaml_read.hpp): an unknown key, a wrong type,
// a quoted number or an out-of-range value is an error naming the key as the
// file wrote it and the value; all problems are reported at once; the file and
// the walk it describes are bounded. Keys, ranges and defaults: docs/WALKING.md.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/sim/scenario.hpp"
#include "biped/schema/visitor.hpp"
#include "biped/walk/walk.hpp"

namespace biped {

// The paper's hybrid WNN-SMC, the default walking controller.
ControllerSpec default_walk_controller();

struct WalkScenario {
  std::string name = "walk";
  std::string description;
  ModelParams model = ModelParams::paper();
  UncertaintyLaw uncertainty = UncertaintyLaw::none();
  std::string uncertainty_preset = "none";  // "none", "paper" or "custom"
  // `gait: {kind: phase | clock | bezier, ...}`: the reference the controllers track and
  // its parameters (only those of `reference` are read and written).
  ReferenceKind reference = ReferenceKind::Phase;
  PhaseGaitParams phase_gait{};
  GaitParams clock_gait{};
  BezierGaitParams bezier_gait{};
  double initial_phase_rate_per_s = 2.5;  // tau_dot (Bezier: s_dot) at the start
  // The controllers, each walked on the same robot from the same state, with the
  // single-step keys (`controllers: [{name, kind, ctc | smc}, ...]`).
  std::vector<ControllerSpec> controllers{default_walk_controller()};
  WalkOptions walk{};
  // The structs' range checks and the walk's bounds, named by the walking keys
  // (what a command checks again after changing a loaded scenario).
  std::vector<std::string> problems() const;
  // The scenario with controller i alone (a walk of one controller; its resolved dump).
  WalkScenario only(std::size_t i) const;
};

// `--controller KIND` of biped walk / gait-analysis: only that controller is
// walked. A listed controller of that kind is kept (the first, with its gains);
// otherwise the first becomes that kind (named after it), keeping its gains
// when the kind takes the same parameters. False for an unknown kind.
bool set_walk_controller_kind(WalkScenario& sc, const std::string& kind);

// A file with a `walk:` section, or a phase or Bezier gait (`gait: {kind: phase | bezier}`), is a
// walking scenario; so is one with a key that older walking files used
// (controller, reference, clock_gait), for the walking reader to name it.
bool is_walking_scenario(const YAML::Node& root);

// Throws io::ScenarioError (a std::invalid_argument) listing every problem, one
// per line, each with its path.
WalkScenario walk_scenario_from_yaml(const YAML::Node& root, const std::string& source = "<yaml>");
WalkScenario load_walk_scenario(const std::filesystem::path& path);
// With "path=value" overrides applied first (`--set`, as for a single-step file).
WalkScenario load_walk_scenario(const std::filesystem::path& path, const std::vector<std::string>& overrides);
// One "path=value" override of a walking tree (`--set`): io::apply_override with
// the walking defaults, so an index into a list the file left out starts from
// them. Throws io::ScenarioError for a malformed override.
void apply_walk_override(YAML::Node& root, const std::string& assignment);
// The checks across keys of a read scenario (the walk's bounds, the gait
// reachable, the true robot valid, every range), as the reader runs them on what
// it read: what a campaign runs on each sample. Throws io::ScenarioError.
void check_walk_scenario(const WalkScenario& sc, const std::string& source);
// Everything that was used, defaults included.
std::string walk_scenario_to_yaml_text(const WalkScenario& sc);
// Its keys (schema/visitor.hpp): the loader and the resolved dump.
void describe(schema::Visitor& v, WalkScenario& sc);

// The built objects of a scenario (owns what WalkSetup points to).
// `--set path=value` overrides on a file's tree before it is parsed, whatever the file
// is (single step or walking, with campaign:, tune: or distributions): walking files
// as apply_walk_override, the others as io::apply_override. Throws io::ScenarioError
// (source) listing every bad override.
void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides, const std::string& source);

struct WalkRig {
  Model nominal;
  TruePlant plant;
  std::unique_ptr<Controller> controller;
  ReferenceKind reference;
  std::optional<PhaseGait> phase;  // the gait of the scenario's reference kind, the other empty
  std::optional<ClockGait> clock;
  std::optional<BezierGait> bezier;
  WalkSetup setup() const;
  // Controller `controller` of the scenario (std::out_of_range past the list).
  explicit WalkRig(const WalkScenario& sc, std::size_t controller = 0);
};

struct WalkRun {
  WalkResult result;
  Vec5 q0, dq0;
};
WalkRun run_walk(const WalkScenario& sc, std::size_t controller = 0);

}  // namespace biped
