#pragma once
// Files of a walking run: run.csv (every recorded sample, world coordinates),
// steps.csv (one row per step), summary.json; written atomically
// (io::write_file_atomic). Columns: docs/WALKING.md.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/walk/walk_scenario.hpp"

namespace biped {

std::string walk_rows_csv(const WalkResult& r);
std::string walk_steps_csv(const WalkResult& r);
nlohmann::ordered_json walk_summary_json(const WalkScenario& sc, const WalkResult& r);
std::vector<std::filesystem::path> write_walk_results(const std::filesystem::path& dir, const WalkScenario& sc,
                                                      const WalkResult& r);

}  // namespace biped
