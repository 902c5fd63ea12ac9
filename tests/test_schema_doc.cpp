// The key tables of docs/SCENARIO.md, WALKING.md, MONTE_CARLO.md and TUNING.md
// are `biped schema --section S`: a key added, renamed or re-ranged without
// regenerating the doc fails here (the CLI, not this binary: the test binary
// registers a toy controller kind the shipped CLI does not have).
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_support.hpp"

namespace {

using biped::test_support::run_cli;
using biped::test_support::slurp;

// The generated block of a doc for a section.
std::string doc_tables(const std::string& doc_name, const std::string& section) {
  const std::string begin = "<!-- BEGIN biped schema --section " + section + " -->\n";
  const std::string end = "<!-- END biped schema --section " + section + " -->";
  const std::string doc = slurp(std::filesystem::path(BIPED_SOURCE_DIR) / "docs" / doc_name);
  const auto a = doc.find(begin), b = doc.find(end);
  if (a == std::string::npos || b == std::string::npos || b < a) return "(no generated block in docs/" + doc_name + ")";
  return doc.substr(a + begin.size(), b - a - begin.size());
}

TEST(SchemaDoc, EveryDocsKeyTablesAreTheSchema) {
  for (const auto& [doc, section] : {std::pair{"SCENARIO.md", "scenario"},
                                     {"WALKING.md", "walk"},
                                     {"MONTE_CARLO.md", "campaign"},
                                     {"TUNING.md", "tune"},
                                     {"DESIGN.md", "design"}}) {
    const auto r = run_cli({"schema", "--section", section});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(doc_tables(doc, section), r.out)
        << "regenerate the block of docs/" << doc << " from `biped schema --section " << section << "`";
  }
}

TEST(SchemaDoc, EverySectionAndEveryRegisteredKindHasATable) {
  const auto r = run_cli({"schema", "--markdown"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* heading : {"### Top level", "### `model`", "### `uncertainty`", "### `gait`", "### `initial`",
                              "### `sim`", "### `controllers[i]`", "### `controllers[i].ctc` (kind `ctc`)",
                              "### `controllers[i].smc` (kind `smc`)", "### `controllers[i].smc` (kind `hybrid_smc`)",
                              "### `walk`", "### `campaign`", "### Distributions", "### `tune`"})
    EXPECT_NE(r.out.find(heading), std::string::npos) << heading;
  // A key's row carries its unit, its default and its check; walking, double support, campaign and tune keys are there.
  for (const char* row : {"| `dt_s` | number | s | 0.001 | > 0 |", "| `double_support_fraction` | number |",
                          "| `double_support_pull_tol_Ns` |", "| `runs` | integer |", "| `budget` | integer |",
                          "| `objectives` | list of 1..3 strings |"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row;
  const auto bad = run_cli({"schema", "--section", "walking"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--section: must be all, scenario, walk, campaign, tune, design, got 'walking'"),
            std::string::npos)
      << bad.err;
}

}  // namespace
