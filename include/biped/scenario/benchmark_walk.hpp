#pragma once
// `biped compare` on a walking file: one row per controller, walked as `biped
// walk` walks it (run_walk on WalkScenario::only(i)). The walk's own numbers
// are those of its summary.json (walk_summary_json, same names); the tracking,
// torque and work columns, which summary.json does not hold, come from the
// recorded trajectory (every integration step) as in the single-step rows.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/scenario/walk_scenario.hpp"

namespace biped {

struct WalkBenchmarkRow {
  std::string scenario, file, controller, kind, reference, uncertainty, status, reason;
  int steps = 0, steps_requested = 0;
  double end_time_s = 0, distance_m = 0, mean_speed_mps = 0;
  bool contact_valid = false;
  double min_normal_force_N = 0, max_friction_ratio = 0, max_energy_lost_J = 0, max_abs_y_late_rad = 0;
  int scuff_count = 0;
  // Over every recorded sample of the walk, worst joint (y = q_{1..4} - h_d); NaN
  // ("—", null) when the walk did not complete: part of a walk is not comparable.
  double max_abs_y_rad = 0, rms_y_rad = 0, peak_torque_Nm = 0;
  double chattering_Nm = 0;  // RMS torque change between samples of the same step (not across impacts)
  double energy_J = 0;       // ∫ Σ |u q̇| dt over the steps
};

// Controller `i` of a walking scenario, recorded at every step; `sc.only(i)` is what ran.
WalkBenchmarkRow walk_benchmark_row(const WalkScenario& sc, std::size_t i, const std::string& file);
std::string walk_benchmark_markdown(const std::vector<WalkBenchmarkRow>& rows);
nlohmann::ordered_json walk_benchmark_json(const std::vector<WalkBenchmarkRow>& rows);  // an array

}  // namespace biped
