#include "biped/scenario/benchmark_walk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "biped/io/json_util.hpp"
#include "biped/scenario/walk_output.hpp"

namespace biped {

namespace {
// The trajectory columns of a row: the walk's streamed metrics (walk.hpp,
// WalkResult::tracking), worst joint; the chattering from the steps' own, so
// that the torque jump of an impact does not count as chattering.
void trajectory_metrics(const WalkResult& r, WalkBenchmarkRow& row) {
  const RunMetrics& m = r.tracking;
  row.max_abs_y_rad = m.max_abs_error.maxCoeff();
  row.rms_y_rad = m.rms_error.maxCoeff();
  row.peak_torque_Nm = m.max_abs_torque.maxCoeff();
  row.energy_J = m.energy_J;
  Vec4 sum = Vec4::Zero();
  double time = 0.0;
  for (const StepStats& st : r.steps) {
    sum += st.tracking.chattering.cwiseAbs2() * st.duration_s;  // a step's samples are proportional to its time
    time += st.duration_s;
  }
  row.chattering_Nm = time > 0.0 ? (sum / time).cwiseSqrt().maxCoeff() : 0.0;
}
}  // namespace

WalkBenchmarkRow walk_benchmark_row(const WalkScenario& sc, std::size_t i, const std::string& file) {
  WalkScenario one = sc.only(i);
  one.walk.record = false;  // the metrics are streamed
  const WalkResult r = run_walk(one).result;
  const auto s = walk_summary_json(one, r);  // the numbers `biped walk` writes
  WalkBenchmarkRow row;
  row.scenario = sc.name;
  row.file = file;
  row.controller = s["controller_name"];
  row.kind = s["controller"];
  row.reference = s["reference"];
  row.uncertainty = s["uncertainty"];
  row.status = s["status"];
  row.reason = s["reason"];
  row.steps = s["steps"];
  row.steps_requested = one.walk.max_steps;
  row.end_time_s = s["end_time_s"];
  row.distance_m = s["distance_m"];
  row.mean_speed_mps = s["mean_speed_mps"];
  row.scuff_count = s["scuff_count"];
  row.contact_valid = s["contact"]["contact_valid"];
  row.min_normal_force_N = s["contact"]["min_normal_force_N"];
  row.max_friction_ratio = s["contact"]["max_friction_ratio"];
  row.max_energy_lost_J = s["impacts"]["max_energy_lost_J"];
  row.max_abs_y_late_rad = s["max_abs_y_late_rad"];
  trajectory_metrics(r, row);
  if (!r.ok())
    row.max_abs_y_rad = row.rms_y_rad = row.peak_torque_Nm = row.chattering_Nm = row.energy_J = row.max_abs_y_late_rad =
        std::nan("");
  return row;
}

namespace {
std::string cell(double v, const char* spec) { return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "—"; }
}  // namespace

std::string walk_benchmark_markdown(const std::vector<WalkBenchmarkRow>& rows) {
  std::string s =
      "| scenario | controller | uncertainty | status | steps | distance (m) | mean speed (m/s) | min F_y (N) | "
      "max \\|F_x\\|/F_y | stance contact | max impact loss (J) | max \\|y\\| (rad) | max \\|y\\|, τ > 0.25 (rad) | "
      "RMS y (rad) | peak \\|u\\| (N m) | RMS Δu per step (N m) | work ∫\\|u q̇\\| (J) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    s += fmt::format(
        "| {} | {} | {} | {} | {} / {} | {:.3f} | {:.3f} | {:.1f} | {:.3f} | {} | {:.2f} | {} | {} | "
        "{} | {} | {} | {} |\n",
        r.scenario, r.controller, r.uncertainty, r.status, r.steps, r.steps_requested, r.distance_m, r.mean_speed_mps,
        r.min_normal_force_N, r.max_friction_ratio, r.contact_valid ? "valid" : "VIOLATED", r.max_energy_lost_J,
        cell(r.max_abs_y_rad, "{:.3e}"), cell(r.max_abs_y_late_rad, "{:.3e}"), cell(r.rms_y_rad, "{:.3e}"),
        cell(r.peak_torque_Nm, "{:.1f}"), cell(r.chattering_Nm, "{:.3f}"), cell(r.energy_J, "{:.1f}"));
  s += "\nThe walk's numbers (steps walked / requested, distance, speed, contact, impact loss, max \\|y\\| over "
       "phase τ > 0.25, after the impact transient) are those of `biped walk`'s summary.json; y = q1..q4 - h_d is the "
       "output error, and the tracking, "
       "torque and work columns are summary.json's `tracking`, over every integration step of the walk, worst joint; "
       "Δu is the steps' own (not across impacts). "
       "A walk that did not complete has no tracking columns here (—).\n";
  return s;
}

nlohmann::ordered_json walk_benchmark_json(const std::vector<WalkBenchmarkRow>& rows) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& r : rows)
    a.push_back({{"scenario", r.scenario},
                 {"file", r.file},
                 {"controller", r.controller},
                 {"kind", r.kind},
                 {"reference", r.reference},
                 {"uncertainty", r.uncertainty},
                 {"status", r.status},
                 {"reason", r.reason},
                 {"steps", r.steps},
                 {"steps_requested", r.steps_requested},
                 {"end_time_s", io::finite_or_null(r.end_time_s)},
                 {"distance_m", io::finite_or_null(r.distance_m)},
                 {"mean_speed_mps", io::finite_or_null(r.mean_speed_mps)},
                 {"scuff_count", r.scuff_count},
                 {"contact_valid", r.contact_valid},
                 {"min_normal_force_N", io::finite_or_null(r.min_normal_force_N)},
                 {"max_friction_ratio", io::finite_or_null(r.max_friction_ratio)},
                 {"max_energy_lost_J", io::finite_or_null(r.max_energy_lost_J)},
                 {"max_abs_y_late_rad", io::finite_or_null(r.max_abs_y_late_rad)},
                 {"max_abs_y_rad", io::finite_or_null(r.max_abs_y_rad)},
                 {"rms_y_rad", io::finite_or_null(r.rms_y_rad)},
                 {"peak_torque_Nm", io::finite_or_null(r.peak_torque_Nm)},
                 {"chattering_Nm", io::finite_or_null(r.chattering_Nm)},
                 {"energy_J", io::finite_or_null(r.energy_J)}});
  return a;
}

}  // namespace biped
