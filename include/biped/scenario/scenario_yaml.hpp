#pragma once
// Scenario files (YAML) <-> Scenario. Loading is strict: unknown keys, wrong
// types, missing required values and out-of-range values are all collected,
// each with the path of the key and the value as written
// ("controllers[1].smc.phi: must be > 0, got -0.1"), and reported at once.
// See docs/SCENARIO.md for every key, unit, range and default.
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/io/yaml_read.hpp"  // ScenarioError, load_yaml_file
#include "biped/sim/scenario.hpp"

namespace biped::io {

// Parse a YAML tree into a Scenario (defaults = Scenario::paper() for every
// key not given). Throws ScenarioError with all problems.
Scenario scenario_from_yaml(const YAML::Node& root, const std::string& source = "<yaml>");
// The checks on several keys and the structs' own, on a scenario whose keys are
// each valid (a parsed one with values set by path, scenario/set.hpp); `root` is
// the tree it was read from (a check on two keys reports on the one it gave).
// Throws ScenarioError.
void check_scenario(const Scenario& sc, const YAML::Node& root, const std::string& source);
Scenario load_scenario_file(const std::filesystem::path& path);

// load_yaml_file, then every override (all malformed ones reported at once), then
// scenario_from_yaml. A file without `name` is named after the file's stem.
Scenario load_scenario_file(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// The name of a scenario whose file gives none: the file's stem when it is a
// valid name (it names output folders), else "scenario".
std::string name_from_file(const std::filesystem::path& path);

// Apply "path=value" overrides (e.g. "controllers[2].smc.phi=0.05",
// "sim.mode=sampled") to a YAML tree before it is parsed. Throws ScenarioError
// for a malformed override.
void apply_override(YAML::Node& root, const std::string& assignment);
// The same with the resolved tree of another kind's defaults (a walking
// scenario's): an index into a list the file left out starts from these.
void apply_override(YAML::Node& root, const std::string& assignment, const YAML::Node& defaults);
// Every override by apply_one(root, assignment), all problems collected: throws
// ScenarioError(source) listing them (the one loop of every loader's --set).
void apply_each_override(YAML::Node& root, const std::vector<std::string>& overrides, const std::string& source,
                         const std::function<void(YAML::Node&, const std::string&)>& apply_one);

// One controller {name, kind, ctc | smc} at `path` (a single-step list entry, a
// walking scenario's controller): the same keys and checks everywhere. Empty
// when it cannot be read (the problems are in p).
std::optional<ControllerSpec> read_one_controller(yaml::Problems& p, const YAML::Node& node, const std::string& path);
// Its resolved form, as scenario_to_yaml writes it; emit_yaml writes a node
// with the scenario files' number formatting into an emitter.
YAML::Node controller_to_yaml(const ControllerSpec& c);
void emit_yaml(YAML::Emitter& e, const YAML::Node& n);

// The robot alone, read as a scenario file's `model:` reads it: `model` is what
// a file gives under that key (a preset name such as "rabbit_book", a map, or a
// null node for the paper's robot), then each "model.<key>=value" override as
// --set applies it (`biped model`, biped.Model). Throws ScenarioError under
// `source`, every problem naming its key ("model.rotor.gear_ratio: must be > 0, got 0").
ModelParams model_from_yaml(const YAML::Node& model, const std::vector<std::string>& overrides,
                            const std::string& source);

// Everything that was used, defaults included: loading this gives the same Scenario.
YAML::Node scenario_to_yaml(const Scenario& sc);
std::string scenario_to_yaml_text(const Scenario& sc);

// Pieces the walking loader shares (its `clock_gait` has the keys and checks of `gait` here).
// The clock gait's keys under `path`; false when one of them had a problem.
bool read_clock_gait(yaml::Problems& p, const YAML::Node& n, const std::string& path, GaitParams& g);
// The gait's hip profile stays finite and the nominal legs reach it at every millisecond.
void check_clock_gait(yaml::Problems& p, const GaitParams& g, const ModelParams& m, const std::string& path);
// The true robot (the law's extremes included) is a valid model.
void check_true_plant(yaml::Problems& p, const ModelParams& m, const UncertaintyLaw& law, const std::string& path);
// An exception's lines ("invalid gait:\n  gait.x: ...") as problems under `path`.
void add_exception_lines(yaml::Problems& p, const std::string& what, const std::string& header,
                         const std::string& path);

}  // namespace biped::io
