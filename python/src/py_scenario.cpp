#include "py_scenario.hpp"

#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/scenario_yaml.hpp"

namespace biped::py_bind {

PyScenario::PyScenario(YAML::Node root, std::string source, std::optional<std::filesystem::path> path,
                       std::optional<ScenarioKind> kind)
    : root_(std::move(root)), source_(std::move(source)), path_(std::move(path)) {
  if (kind)
    kind_ = *kind;
  else if (root_.IsMap() && root_["campaign"].IsDefined())
    kind_ = ScenarioKind::Campaign;
  else if (is_walking_scenario(root_))
    kind_ = ScenarioKind::Walking;
  check();
}

PyScenario PyScenario::from_file(const std::filesystem::path& path) {
  YAML::Node root = io::load_yaml_file(path);
  if (root.IsMap() && root["campaign"].IsDefined()) {  // as campaign::load_campaign_file reads it
    if (!root["name"]) root["name"] = io::name_from_file(path);
    return PyScenario(root, path.string(), path);
  }
  return PyScenario(root, io::display_path(path), path);
}

PyScenario PyScenario::from_tree(YAML::Node root, std::string source) {
  return PyScenario(std::move(root), std::move(source), std::nullopt);
}

void PyScenario::set(const std::string& assignment) {
  YAML::Node copy = YAML::Clone(root_);
  try {
    if (kind_ == ScenarioKind::Walking || is_walking_scenario(copy))
      apply_walk_override(copy, assignment);
    else
      io::apply_override(copy, assignment);
  } catch (const io::ScenarioError& e) {
    throw io::ScenarioError(source_, e.problems());  // under the file's name, as `--set` reports it
  }
  // Checked as the kind it was loaded as: the CLI tells the kind from the file before
  // its --set (walk.steps=3 on a single-step file is an unknown key there, not a walk).
  PyScenario next(copy, source_, path_, kind_);
  *this = std::move(next);
}

void PyScenario::check() const {
  switch (kind_) {
    case ScenarioKind::SingleStep: (void)single_step(); break;
    case ScenarioKind::Walking: (void)walking(); break;
    case ScenarioKind::Campaign: (void)campaign(); break;
  }
}

std::string PyScenario::tree_text() const {
  YAML::Emitter e;
  e << root_;
  return e.c_str();
}

Scenario PyScenario::single_step() const {
  Scenario sc = io::scenario_from_yaml(root_, source_);
  if (path_ && !(root_.IsMap() && root_["name"].IsDefined())) sc.name = io::name_from_file(*path_);
  return sc;
}

WalkScenario PyScenario::walking() const { return walk_scenario_from_yaml(root_, source_); }

campaign::Campaign PyScenario::campaign() const { return campaign::campaign_from_yaml(root_, source_); }

std::string PyScenario::name() const {
  switch (kind_) {
    case ScenarioKind::SingleStep: return single_step().name;
    case ScenarioKind::Walking: return walking().name;
    case ScenarioKind::Campaign: return campaign().base.name;
  }
  return "";
}

std::string PyScenario::resolved_yaml() const {
  switch (kind_) {
    case ScenarioKind::SingleStep: return io::scenario_to_yaml_text(single_step());
    case ScenarioKind::Walking: return walk_scenario_to_yaml_text(walking());
    case ScenarioKind::Campaign: return tree_text();
  }
  return "";
}

}  // namespace biped::py_bind
