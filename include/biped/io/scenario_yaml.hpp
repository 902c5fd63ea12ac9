#pragma once
// Scenario files (YAML) <-> Scenario. Loading is strict: unknown keys, wrong
// types, missing required values and out-of-range values are all collected,
// each with its path and value ("controllers[1].smc.phi: must be > 0, got -0.1"),
// and reported at once. See docs/SCENARIO.md for every key, unit and default.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/sim/scenario.hpp"

namespace biped::io {

// Thrown by the loaders; what() lists every problem, one per line.
class ScenarioError : public std::invalid_argument {
 public:
  ScenarioError(std::string source, std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::vector<std::string> problems_;
};

// Parse a YAML tree into a Scenario (defaults = Scenario::paper() for every
// key not given). Throws ScenarioError with all problems.
Scenario scenario_from_yaml(const YAML::Node& root, const std::string& source = "<yaml>");
Scenario load_scenario_file(const std::filesystem::path& path);

// The YAML tree of a file (exactly one document). Throws ScenarioError; a syntax
// error is reported as "FILE:LINE:COLUMN: YAML syntax error: ..." (1-based).
YAML::Node load_yaml_file(const std::filesystem::path& path);
// load_yaml_file, then every override (all malformed ones reported at once), then
// scenario_from_yaml. A file without `name` is named after the file's stem.
Scenario load_scenario_file(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// Apply "path=value" overrides (e.g. "controllers[2].smc.phi=0.05",
// "sim.mode=sampled") to a YAML tree before it is parsed. Throws ScenarioError
// for a malformed override.
void apply_override(YAML::Node& root, const std::string& assignment);

// Everything that was used, defaults included: loading this gives the same Scenario.
YAML::Node scenario_to_yaml(const Scenario& sc);
std::string scenario_to_yaml_text(const Scenario& sc);

}  // namespace biped::io
