// `biped schema [--section S]`: the key tables of every input file, from the
// same descriptions the loaders read: a single-step scenario's sections (from
// describe(); docs/SCENARIO.md's tables), a walking scenario's own (its top
// level, gait, initial and walk: keys, double support included;
// docs/WALKING.md), a campaign's campaign: section and distributions
// (docs/MONTE_CARLO.md), a tune file's tune: section (docs/TUNING.md) and a
// design file's design: section (docs/DESIGN.md).
// Tests compare each doc's generated block with this output.
#include <fmt/format.h>

#include <iostream>

#include "biped/campaign/campaign.hpp"
#include "biped/design/design_scenario.hpp"
#include "biped/scenario/schema_doc.hpp"
#include "biped/tune/tune_spec.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
struct Section {
  const char* name;
  const char* title;
  std::string (*tables)();
};
const Section kSections[] = {
    {"scenario", "Single-step scenario (docs/SCENARIO.md)", schema::scenario_markdown},
    {"walk", "Walking scenario: the sections that differ (docs/WALKING.md)", schema::walk_markdown},
    {"campaign", "Campaign file (docs/MONTE_CARLO.md)", campaign::campaign_schema_markdown},
    {"tune", "Tune file (docs/TUNING.md)", tune::tune_schema_markdown},
    {"design", "Gait design file (docs/DESIGN.md)", design_schema_markdown},
};
}  // namespace

Command register_schema(CLI::App& root) {
  Command c;
  c.app =
      root.add_subcommand("schema", "Print the keys of every input file's sections (unit, default, check, meaning)");
  auto markdown = std::make_shared<bool>(false);
  auto section = std::make_shared<std::string>("all");
  c.app->add_flag("--markdown", *markdown, "as markdown tables (the default and only format)");
  c.app->add_option("--section", *section, "all (default), scenario, walk, campaign, tune or design");
  c.action = [markdown, section] {  // the options' storage lives as long as the action
    std::string names;
    for (const auto& s : kSections) {
      names += std::string(names.empty() ? "" : ", ") + s.name;
      if (*section == s.name) {
        std::cout << s.tables();
        return kExitOk;
      }
    }
    if (*section != "all")
      throw std::invalid_argument(fmt::format("--section: must be all, {}, got '{}'", names, *section));
    for (const auto& s : kSections) std::cout << "## " << s.title << "\n\n" << s.tables();
    return kExitOk;
  };
  return c;
}

}  // namespace biped::cli
