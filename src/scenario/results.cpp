#include "biped/scenario/results.hpp"

#include "biped/sim/batch.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "biped/io/json_util.hpp"
#include "biped/numerics/fast_math.hpp"

namespace biped::io {

const std::vector<ColumnDoc>& trajectory_columns() {
  static const std::vector<ColumnDoc> cols = [] {
    std::vector<ColumnDoc> c;
    c.push_back({"t", "s", "time"});
    for (int i = 0; i < 5; ++i)
      c.push_back({fmt::format("q{}", i), "rad", "relative joint angle (q0: ankle, unactuated)"});
    for (int i = 0; i < 5; ++i) c.push_back({fmt::format("dq{}", i), "rad/s", "relative joint velocity"});
    for (int i = 0; i < 5; ++i) c.push_back({fmt::format("qd{}", i), "rad", "reference angle"});
    for (int i = 0; i < 5; ++i) c.push_back({fmt::format("dqd{}", i), "rad/s", "reference velocity"});
    for (int l = 1; l <= 4; ++l) c.push_back({fmt::format("e{}", l), "rad", "tracking error q - q_d"});
    for (int l = 1; l <= 4; ++l)
      c.push_back({fmt::format("u{}", l), "N m", "applied joint torque (after any torque limit)"});
    for (int l = 1; l <= 4; ++l) c.push_back({fmt::format("s{}", l), "rad/s", "sliding variable (0 for CTC)"});
    for (int l = 1; l <= 4; ++l) c.push_back({fmt::format("ups_hat{}", l), "rad/s^2", "WNN estimate of Upsilon"});
    for (int i = 0; i < 5; ++i) c.push_back({fmt::format("ups{}", i), "rad/s^2", "true uncertainty Upsilon"});
    for (int l = 1; l <= 4; ++l) c.push_back({fmt::format("e_hat{}", l), "rad/s^2", "error-compensator gain E_hat"});
    c.push_back({"wnn_norm", "1", "Frobenius norm of all WNN weights"});
    c.push_back({"grf_x", "N", "ground reaction on the stance foot, horizontal"});
    c.push_back({"grf_y", "N", "ground reaction on the stance foot, vertical (normal)"});
    c.push_back({"hip_x", "m", "hip position (true robot)"});
    c.push_back({"hip_y", "m", "hip height (true robot)"});
    c.push_back({"foot_x", "m", "swing-foot position (true robot)"});
    c.push_back({"foot_y", "m", "swing-foot height (true robot)"});
    c.push_back({"saturated", "bitmask", "bit l-1 set when u_l hit its torque limit"});
    return c;
  }();
  return cols;
}

std::string trajectory_csv(const Trajectory& traj) {
  std::string out;
  const auto& cols = trajectory_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cols[i].name;
  out += "\n";
  out.reserve(out.size() + traj.size() * 900);
  auto num = [&](double v) { fmt::format_to(std::back_inserter(out), ",{:.17g}", v); };
  for (const Sample& s : traj.samples) {
    fmt::format_to(std::back_inserter(out), "{:.17g}", s.t);
    for (int i = 0; i < 5; ++i) num(s.q[i]);
    for (int i = 0; i < 5; ++i) num(s.dq[i]);
    for (int i = 0; i < 5; ++i) num(s.qd[i]);
    for (int i = 0; i < 5; ++i) num(s.dqd[i]);
    for (int l = 1; l <= 4; ++l) num(s.q[l] - s.qd[l]);
    for (int l = 1; l <= 4; ++l) num(s.tau_q[l]);
    for (int l = 0; l < 4; ++l) num(s.s[l]);
    for (int l = 0; l < 4; ++l) num(s.upsilon_hat[l]);
    for (int i = 0; i < 5; ++i) num(s.upsilon[i]);
    for (int l = 0; l < 4; ++l) num(s.e_hat[l]);
    num(s.wnn_weight_norm);
    num(s.grf[0]);
    num(s.grf[1]);
    num(s.hip[0]);
    num(s.hip[1]);
    num(s.swing_foot[0]);
    num(s.swing_foot[1]);
    fmt::format_to(std::back_inserter(out), ",{}\n", s.saturated);
  }
  return out;
}

namespace {
std::string compiler_text() {
#if defined(__clang__)
  return fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  return fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}
}  // namespace

nlohmann::ordered_json build_info() {
  return {{"version", BIPED_VERSION},
          {"git_revision", BIPED_GIT_REVISION},
          {"build_type", BIPED_BUILD_TYPE},
          {"compiler", compiler_text()},
          {"vector_path", vector_path()},
          // Robots per step where a campaign or a tuning can take them several at a
          // time (sim/batch.hpp): batch_width(), 1 under BIPED_BATCH=off or without the lanes' build.
          {"lanes", batch_enabled() ? batch_width() : 1}};
}

void add_run_metrics_json(nlohmann::ordered_json& j, const RunMetrics& m, bool has_observer) {
  j["max_abs_error"] = to_json_vector(m.max_abs_error);
  j["rms_error"] = to_json_vector(m.rms_error);
  j["final_abs_error"] = to_json_vector(m.final_abs_error);
  j["max_abs_torque"] = to_json_vector(m.max_abs_torque);
  j["chattering"] = to_json_vector(m.chattering);
  j["ise_rad2s"] = finite_or_null(m.ise);
  j["itae_rads2"] = finite_or_null(m.itae);
  j["energy_J"] = finite_or_null(m.energy_J);
  j["ankle_drift"] = finite_or_null(m.ankle_drift);
  j["final_ankle_drift"] = finite_or_null(m.final_ankle_drift);
  j["max_abs_upsilon"] = to_json_vector(m.max_abs_upsilon);
  if (has_observer) {
    j["observer_correlation"] = to_json_vector(m.observer_correlation);
    j["observer_explained"] = to_json_vector(m.observer_explained);
  }
  j["contact"] = {{"valid", m.contact_valid},
                  {"min_normal_force_N", finite_or_null(m.min_normal_force)},
                  {"max_friction_ratio", finite_or_null(m.max_friction_ratio)},
                  {"time_normal_violated_s", finite_or_null(m.time_normal_violated)},
                  {"time_friction_violated_s", finite_or_null(m.time_friction_violated)},
                  {"first_violation_t_s",
                   m.contact_valid ? nlohmann::ordered_json(nullptr) : finite_or_null(m.first_contact_violation_t)}};
  j["time_saturated_s"] = to_json_vector(m.time_saturated);
  j["min_swing_foot_height_m"] = finite_or_null(m.min_swing_foot_height);
  j["swing_foot_clear"] = m.swing_foot_clear;
}

nlohmann::ordered_json metrics_json(const ControllerRun& run) {
  nlohmann::ordered_json j;
  j["kind"] = run.spec.kind;
  j["status"] = to_string(run.result.status);
  j["end_time_s"] = run.result.end_time_s;
  if (!run.result.reason.empty()) j["reason"] = run.result.reason;
  if (run.result.integrator != Integrator::Rk4) {  // an RK4 run's summary is unchanged
    const IntegratorStats& s = run.result.integrator_stats;
    j["integrator"] = {{"method", to_string(run.result.integrator)},
                       {"steps", s.steps},
                       {"rejected", s.rejected},
                       {"rhs_evaluations", s.rhs_evaluations},
                       {"jacobians", s.jacobians},
                       {"event_time_s", finite_or_null(run.result.event_time_s)}};
  }
  add_run_metrics_json(j, run.metrics, run.spec.observer_seed().has_value());
  // Repeated steps: the metrics of every trial (the ones above are the last trial's).
  if (run.trial_metrics.size() > 1) {
    nlohmann::ordered_json trials = nlohmann::ordered_json::array();
    for (const RunMetrics& t : run.trial_metrics) {
      nlohmann::ordered_json tj;
      tj["max_abs_error"] = to_json_vector(t.max_abs_error);
      tj["rms_error"] = to_json_vector(t.rms_error);
      if (run.spec.observer_seed()) tj["observer_correlation"] = to_json_vector(t.observer_correlation);
      tj["contact_valid"] = t.contact_valid;
      trials.push_back(tj);
    }
    j["per_trial"] = trials;
  }
  return j;
}

nlohmann::ordered_json summary_json(const ScenarioResult& r) {
  nlohmann::ordered_json j;
  j["scenario"] = r.scenario;
  j["mode"] = to_string(r.mode);
  j["build"] = build_info();
  j["wall_time_s"] = r.wall_time_s;
  j["all_completed"] = r.all_completed();
  nlohmann::ordered_json c;
  for (const auto& run : r.runs) c[run.spec.name] = metrics_json(run);
  j["controllers"] = c;
  j["paper_table2_max_abs_error"] = {{"ctc", kPaperTable2Ctc}, {"hybrid_smc", kPaperTable2Hybrid}};
  return j;
}

std::vector<std::string> result_files(const ScenarioResult& result) {
  std::vector<std::string> files;
  for (const auto& run : result.runs) files.push_back(run.spec.name + ".csv");
  files.push_back("summary.json");
  return files;
}

std::vector<std::filesystem::path> write_results(const std::filesystem::path& dir, const ScenarioResult& result,
                                                 const nlohmann::ordered_json& extra) {
  prepare_output_dir(dir);
  record_outputs(dir, result_files(result));
  std::vector<std::filesystem::path> written;
  for (const auto& run : result.runs) {
    const auto p = dir / (run.spec.name + ".csv");
    write_file_atomic(p, trajectory_csv(run.result.trajectory));
    written.push_back(p);
  }
  auto summary = summary_json(result);
  if (extra.is_object())
    for (auto it = extra.begin(); it != extra.end(); ++it) summary[it.key()] = it.value();
  const auto p = dir / "summary.json";
  write_file_atomic(p, json_text(summary) + "\n");
  written.push_back(p);
  return written;
}

std::string swing_foot_text(const RunMetrics& m, double tolerance_m) {
  if (!std::isfinite(m.min_swing_foot_height)) return "swing foot: not known (no sample)";
  if (m.swing_foot_clear)
    return fmt::format("swing foot: clear of the ground (lowest point {:+.2f} mm, tolerance {:g} mm)",
                       1e3 * m.min_swing_foot_height, 1e3 * tolerance_m);
  return fmt::format(
      "swing foot: BELOW THE GROUND by {:.2f} mm at its lowest (more than the {:g} mm tolerance: "
      "the foot would strike the ground during single support)",
      -1e3 * m.min_swing_foot_height, 1e3 * tolerance_m);
}

std::string table2_row(const std::string& name, const double* max_abs_error, const std::string& status) {
  return fmt::format("{:<22} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e}  {}\n", name, max_abs_error[0], max_abs_error[1],
                     max_abs_error[2], max_abs_error[3], status);
}

std::string table2_text(const ScenarioResult& r) {
  std::string out;
  fmt::format_to(std::back_inserter(out), "Max |e| per joint (rad), mode {} — ours beside the paper's Table 2\n",
                 to_string(r.mode));
  fmt::format_to(std::back_inserter(out), "{:<22} {:>11} {:>11} {:>11} {:>11}  {}\n", "controller", "e1", "e2", "e3",
                 "e4", "status");
  auto row = [&](const std::string& name, const double* v, const std::string& status) {
    out += table2_row(name, v, status);
  };
  for (const auto& run : r.runs) {
    const double v[4] = {run.metrics.max_abs_error[0], run.metrics.max_abs_error[1], run.metrics.max_abs_error[2],
                         run.metrics.max_abs_error[3]};
    std::string status = to_string(run.result.status);
    if (!run.metrics.contact_valid) status += ", contact violated";
    row(run.spec.name, v, status);
  }
  row("paper: CTC", kPaperTable2Ctc, "(Table 2)");
  row("paper: hybrid SMC", kPaperTable2Hybrid, "(Table 2)");
  return out;
}

}  // namespace biped::io
