#pragma once
// Writing a run's results: one CSV per controller (documented columns, see
// docs/OUTPUTS.md and trajectory_columns()), and summary.json. Every file is
// written to a temporary name and renamed into place, so a file that exists is
// complete, and a failed run still leaves what it recorded.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/io/output.hpp"
#include "biped/sim/scenario.hpp"

namespace biped::io {

struct ColumnDoc {
  std::string name, unit, description;
};
// The CSV columns, in order. Changing them is a format change: update docs/OUTPUTS.md.
const std::vector<ColumnDoc>& trajectory_columns();

std::string trajectory_csv(const Trajectory& traj);

// Build information: version, git revision, build type, compiler (baked in at
// compile time) and the vector path this process runs (numerics/fast_math.hpp).
// `biped --version` prints the same fields.
nlohmann::ordered_json build_info();

nlohmann::ordered_json metrics_json(const ControllerRun& run);
// The RunMetrics fields of metrics_json (max_abs_error ... swing_foot_clear) added
// to j; the observer's only when the controller has one.
void add_run_metrics_json(nlohmann::ordered_json& j, const RunMetrics& m, bool has_observer);
nlohmann::ordered_json summary_json(const ScenarioResult& result);

// The files write_results() writes, relative to DIR: <controller>.csv..., summary.json.
std::vector<std::string> result_files(const ScenarioResult& result);

// DIR/<controller>.csv for each controller and DIR/summary.json (last: a folder
// with a summary.json holds a complete run), recorded in DIR's manifest
// (io/output.hpp). Returns the files written. Throws OutputError.
std::vector<std::filesystem::path> write_results(const std::filesystem::path& dir, const ScenarioResult& result,
                                                 const nlohmann::ordered_json& extra = {});

// The paper's Table 2 (rad): max |e| per joint.
inline constexpr double kPaperTable2Ctc[4] = {0.0835, 0.0631, 0.0233, 0.0292};
inline constexpr double kPaperTable2Hybrid[4] = {5.7e-8, 5.7e-8, 1.3e-7, 2.6e-8};

// A Table-2-style text table: max |e| per joint for each controller, beside the paper's numbers.
std::string table2_text(const ScenarioResult& result);
// One row of that table: the name, max |e| of joints 1..4 (4 values), the status text.
std::string table2_row(const std::string& name, const double* max_abs_error, const std::string& status);
// One line on the swing foot's lowest point against sim.contact.swing_foot_tolerance_m.
std::string swing_foot_text(const RunMetrics& m, double tolerance_m);

}  // namespace biped::io
