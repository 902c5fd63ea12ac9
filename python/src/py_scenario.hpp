#pragma once
// biped.Scenario: a scenario's YAML tree (as a file or a dict gave it, with the
// overrides applied), checked by the CLI's loader after every change, so an
// invalid file or `set` raises biped.ScenarioError with the CLI's message.
// A file with a `campaign:` section is a Monte Carlo campaign (biped.mc).
#include <filesystem>
#include <optional>
#include <string>
#include <yaml-cpp/yaml.h>

#include "biped/campaign/campaign.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/scenario.hpp"

namespace biped::py_bind {

enum class ScenarioKind { SingleStep, Walking, Campaign };

class PyScenario {
 public:
  // From a file (path) or a tree (a dict, source "<dict>"). Throws io::ScenarioError.
  static PyScenario from_file(const std::filesystem::path& path);
  static PyScenario from_tree(YAML::Node root, std::string source);

  // `--set path=value`: applied to a copy of the tree, kept when the result loads.
  void set(const std::string& assignment);

  ScenarioKind kind() const { return kind_; }
  const std::string& source() const { return source_; }
  const YAML::Node& tree() const { return root_; }
  std::string tree_text() const;  // the tree as YAML text (what a dask worker receives)
  // The parsed forms (the one of kind()); the loaders' exceptions pass through.
  Scenario single_step() const;
  WalkScenario walking() const;
  campaign::Campaign campaign() const;
  std::string name() const;
  std::string resolved_yaml() const;  // everything used, defaults included

 private:
  // kind: told from the tree when not given.
  PyScenario(YAML::Node root, std::string source, std::optional<std::filesystem::path> path,
             std::optional<ScenarioKind> kind = std::nullopt);
  void check() const;  // parses as kind(): throws what the loader throws
  YAML::Node root_;
  std::string source_;
  std::optional<std::filesystem::path> path_;  // names a scenario that has no `name`
  ScenarioKind kind_ = ScenarioKind::SingleStep;
};

}  // namespace biped::py_bind
