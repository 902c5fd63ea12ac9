// `biped validate FILE...`: strict check of scenario files, nothing is simulated.
#include <iostream>

#include "biped/io/scenario_yaml.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
struct ValidateOpts {
  std::vector<std::string> files;
  std::vector<std::string> overrides;
  bool resolved = false;
};
}  // namespace

Command register_validate(CLI::App& root) {
  auto* app = root.add_subcommand("validate", "Check scenario files strictly (every problem, with its path and value)");
  auto o = std::make_shared<ValidateOpts>();
  app->add_option("files", o->files, "scenario YAML files")->required();
  app->add_option("--set", o->overrides, "override path=value (as for `biped run`), applied to every file");
  app->add_flag("--resolved", o->resolved, "print each valid scenario fully resolved (every key, defaults included)");
  return {app, [o]() {
            int rc = kExitOk;
            for (const auto& f : o->files) {
              try {
                const Scenario sc = io::load_scenario_file(f, o->overrides);
                std::cout << f << ": ok\n";
                if (o->resolved) std::cout << io::scenario_to_yaml_text(sc);
              } catch (const io::ScenarioError& e) {
                std::cerr << e.what() << "\n";
                rc = kExitBadInput;
              }
            }
            return rc;
          }};
}

}  // namespace biped::cli
