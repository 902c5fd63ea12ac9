// `biped validate FILE...`: strict check of input files, nothing is simulated.
// Each file is checked by the loader of its kind: a tune file (a top-level
// `tune:` section), a campaign (`campaign:`), a gait design (`design:`), a
// walking scenario (a `walk:` section or a phase gait), else a single-step scenario.
#include <iostream>

#include "biped/campaign/campaign.hpp"
#include "biped/design/design_scenario.hpp"
#include "biped/io/output.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/tune/tune_spec.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
struct ValidateOpts {
  std::vector<std::string> files;
  std::vector<std::string> overrides;
  bool resolved = false;
};

enum class FileKind { Scenario, Walk, Campaign, Tune, Design };

FileKind kind_of(const YAML::Node& root) {
  if (!root.IsMap()) return FileKind::Scenario;
  if (tune::is_tune_file(root)) return FileKind::Tune;
  if (root["campaign"]) return FileKind::Campaign;
  if (is_design_scenario(root)) return FileKind::Design;
  return is_walking_scenario(root) ? FileKind::Walk : FileKind::Scenario;
}

// Loads one file with its loader; prints "FILE: ok (kind)" and, with --resolved, the resolved text.
void validate_file(const std::string& f, const ValidateOpts& o) {
  const std::string shown = io::display_path(f);
  const FileKind kind = kind_of(io::load_yaml_file(f));
  if ((kind == FileKind::Campaign || kind == FileKind::Tune || kind == FileKind::Design) && !o.overrides.empty())
    throw std::invalid_argument(
        shown + ": --set applies to scenarios, not to a campaign, tune or design file (write the value in the file)");
  switch (kind) {
    case FileKind::Scenario: {
      const Scenario sc = io::load_scenario_file(f, o.overrides);
      std::cout << shown << ": ok\n";
      if (o.resolved) std::cout << io::scenario_to_yaml_text(sc);
      return;
    }
    case FileKind::Walk: {
      const WalkScenario sc = load_walk_scenario(f, o.overrides);
      std::cout << shown << ": ok (walking scenario)\n";
      if (o.resolved) std::cout << walk_scenario_to_yaml_text(sc);
      return;
    }
    case FileKind::Campaign: {
      const campaign::Campaign c = campaign::load_campaign_file(f);
      std::cout << shown << ": ok (" << (c.walking ? "walking " : "") << "campaign, " << c.dists.size()
                << " distributions"
                << (c.sweep.active()
                        ? ", a sweep of " + c.sweep.key + " over " + std::to_string(c.sweep.values.size()) + " values"
                        : "")
                << ")\n";
      if (o.resolved)
        std::cout << "# sample 0\n"
                  << (c.walking ? walk_scenario_to_yaml_text(campaign::sample_walk_scenario(c, 0))
                                : io::scenario_to_yaml_text(campaign::sample_scenario(c, 0)));
      return;
    }
    case FileKind::Design: {
      const DesignScenario d = load_design_scenario(f);
      std::cout << shown << ": ok (gait design, degree " << d.spec.degree << ", " << d.controllers.size()
                << " controllers for walk.yaml)\n";
      if (o.resolved) std::cout << design_scenario_to_yaml_text(d);
      return;
    }
    case FileKind::Tune: {
      const tune::TuneProblem p = tune::load_tune_file(f);
      std::cout << shown << ": ok (tune file: " << p.spec.controller << ", " << p.spec.parameters.size()
                << " parameters, " << p.spec.robots << " robots)\n";
      if (o.resolved) std::cout << "# robot 0\n" << io::scenario_to_yaml_text(campaign::sample_scenario(p.campaign, 0));
      return;
    }
  }
}
}  // namespace

Command register_validate(CLI::App& root) {
  auto* app = root.add_subcommand("validate",
                                  "Check scenario, walking, campaign and tune files strictly (every problem, "
                                  "with its path and value)");
  auto o = std::make_shared<ValidateOpts>();
  app->add_option("files", o->files, "scenario, walking, campaign or tune YAML files")->required();
  app->add_option("--set", o->overrides, "override path=value (as for `biped run`), applied to every file");
  app->add_flag("--resolved", o->resolved, "print each valid file fully resolved (every key, defaults included)");
  return {app, [o]() {
            int rc = kExitOk;
            for (const auto& f : o->files) {
              try {
                validate_file(f, *o);
              } catch (const std::invalid_argument& e) {
                std::cerr << e.what() << "\n";
                rc = kExitBadInput;
              }
            }
            return rc;
          }};
}

}  // namespace biped::cli
