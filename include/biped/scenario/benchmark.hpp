#pragma once
// `biped compare`: every controller of several single-step scenarios under the
// same metrics, as a table to paste into a paper (benchmark.md), benchmark.json
// and a figure of error against chattering (docs/BENCHMARK.md).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/sim/scenario.hpp"

namespace biped {

// One controller on one scenario. Per-joint metrics are reduced to their worst
// joint (max over joints 1..4); ISE, ITAE and energy are sums over the joints.
// A run that did not complete has no metrics to compare (its metric fields are
// NaN: "—" in the table, null in the JSON), only its status, end time and reason;
// its contact is "VIOLATED" when it was, else unknown.
struct BenchmarkRow {
  std::string scenario, file, controller, kind, mode, status, reason;
  bool completed = false;
  double end_time_s = 0;
  double max_error = 0, rms_error = 0, final_error = 0;  // rad, worst joint
  double ise = 0, itae = 0;                              // rad^2 s, rad s^2
  double peak_torque = 0, chattering = 0;                // N m, worst joint
  double energy_J = 0;
  bool contact_valid = false, swing_foot_clear = false;
};

std::vector<BenchmarkRow> benchmark_rows(const ScenarioResult& result, const Scenario& sc, const std::string& file);
std::string benchmark_markdown(const std::vector<BenchmarkRow>& rows);
nlohmann::ordered_json benchmark_json(const std::vector<BenchmarkRow>& rows);
// A point of the error-vs-chattering figure: "scenario/controller" (names are
// [A-Za-z0-9_.-], safe in a data file), worst-joint chattering and max error.
struct ChatteringPoint {
  std::string label;
  double chattering = 0, max_error = 0;
};
std::vector<ChatteringPoint> chattering_points(const std::vector<BenchmarkRow>& rows);
// DIR/error_vs_chattering.dat, .gp and .png (log-log, one labelled point per row).
// Throws std::runtime_error when gnuplot is missing or fails (the script is kept).
std::filesystem::path write_benchmark_figure(const std::filesystem::path& dir,
                                             const std::vector<ChatteringPoint>& points);

}  // namespace biped
