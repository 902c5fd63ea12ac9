#include "biped/walk/walk_output.hpp"

#include <fmt/format.h>

#include "biped/io/json_util.hpp"
#include "biped/io/results.hpp"

namespace biped {

std::string walk_rows_csv(const WalkResult& r) {
  std::string s =
      "t,step,tau,q0,q1,q2,q3,q4,dq0,dq1,dq2,dq3,dq4,u1,u2,u3,u4,y1,y2,y3,y4,grf_x,grf_y,"
      "stance_foot_x,stance_foot_y,stance_knee_x,stance_knee_y,hip_x,hip_y,torso_top_x,torso_top_y,"
      "swing_knee_x,swing_knee_y,swing_foot_x,swing_foot_y\n";
  s.reserve(s.size() + r.rows.size() * 420);
  for (const WalkRow& w : r.rows) {
    s += fmt::format("{:.9f},{},{:.9g}", w.t, w.step, w.tau);
    for (int i = 0; i < 5; ++i) s += fmt::format(",{:.9g}", w.q[i]);
    for (int i = 0; i < 5; ++i) s += fmt::format(",{:.9g}", w.dq[i]);
    for (int i = 0; i < 4; ++i) s += fmt::format(",{:.9g}", w.u[i]);
    for (int i = 0; i < 4; ++i) s += fmt::format(",{:.9g}", w.y[i]);
    s += fmt::format(",{:.9g},{:.9g}", w.grf[0], w.grf[1]);
    for (const Vec2* p : {&w.stance_foot, &w.stance_knee, &w.hip, &w.torso_top, &w.swing_knee, &w.swing_foot})
      s += fmt::format(",{:.9g},{:.9g}", (*p)[0], (*p)[1]);
    s += "\n";
  }
  return s;
}

std::string walk_steps_csv(const WalkResult& r) {
  std::string s =
      "step,t_start,duration,length,speed,impulse_x,impulse_y,ke_before,ke_after,energy_lost,impact_valid,"
      "max_abs_y,max_abs_y_late,min_foot_before_mid,scuffed,min_normal_force,max_friction_ratio,momentum_error,"
      "x_stance_world,q0_plus,dq0_plus\n";
  for (const StepStats& st : r.steps)
    s += fmt::format("{},{:.9f},{:.9f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.6g},{:.6g},{:.6g},{},"
                     "{:.6g},{:.6g},{:.3g},{:.9g},{:.9g},{:.9g}\n",
                     st.index, st.t_start_s, st.duration_s, st.length_m, st.speed_mps, st.impulse[0], st.impulse[1],
                     st.ke_before_J, st.ke_after_J, st.ke_before_J - st.ke_after_J, st.impact_valid ? 1 : 0,
                     st.max_abs_y, st.max_abs_y_late, st.min_foot_before_mid_m, st.scuffed ? 1 : 0,
                     st.min_normal_force_N, st.max_friction_ratio, st.momentum_error, st.x_stance_world_m,
                     st.q_plus[0], st.dq_plus[0]);
  return s;
}

nlohmann::ordered_json walk_summary_json(const WalkScenario& sc, const WalkResult& r) {
  nlohmann::ordered_json j;
  j["scenario"] = sc.name;
  j["controller"] = to_string(sc.controller.law);
  j["reference"] = to_string(sc.reference);
  j["uncertainty"] = sc.uncertainty_preset;
  j["status"] = to_string(r.status);
  j["reason"] = r.reason;
  j["end_time_s"] = r.end_time_s;
  j["steps"] = r.steps.size();
  j["distance_m"] = r.distance_m();
  j["mean_speed_mps"] = r.mean_speed_mps();
  j["scuff_count"] = r.scuff_count;
  double max_loss = 0.0, max_mom = 0.0, min_fy = 1e300, max_ratio = 0.0, max_late = 0.0;
  bool all_valid = true;
  for (const auto& s : r.steps) {
    max_loss = std::max(max_loss, s.ke_before_J - s.ke_after_J);
    max_mom = std::max(max_mom, s.momentum_error);
    min_fy = std::min(min_fy, s.impulse[1]);
    if (s.impulse[1] > 0) max_ratio = std::max(max_ratio, std::abs(s.impulse[0]) / s.impulse[1]);
    max_late = std::max(max_late, s.max_abs_y_late);
    all_valid = all_valid && s.impact_valid && s.ke_after_J <= s.ke_before_J + 1e-12;
  }
  j["impacts"] = {{"all_valid", all_valid},
                  {"max_energy_lost_J", max_loss},
                  {"max_momentum_error", max_mom},
                  {"min_impulse_y_Ns", r.steps.empty() ? 0.0 : min_fy},
                  {"max_impulse_ratio", max_ratio}};
  j["max_abs_y_late_rad"] = max_late;
  if (!r.steps.empty()) {
    const auto& l = r.steps.back();
    j["last_step"] = {{"duration_s", l.duration_s},   {"length_m", l.length_m},
                      {"speed_mps", l.speed_mps},     {"impulse_Ns", io::to_json_vector(l.impulse)},
                      {"energy_lost_J", l.ke_before_J - l.ke_after_J}, {"q_plus", io::to_json_vector(l.q_plus)},
                      {"dq_plus", io::to_json_vector(l.dq_plus)}};
  }
  j["build"] = io::build_info();
  return j;
}

std::vector<std::filesystem::path> write_walk_results(const std::filesystem::path& dir, const WalkScenario& sc,
                                                      const WalkResult& r) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out{dir / "run.csv", dir / "steps.csv", dir / "summary.json",
                                         dir / "scenario.resolved.yaml"};
  io::write_file_atomic(out[0], walk_rows_csv(r));
  io::write_file_atomic(out[1], walk_steps_csv(r));
  io::write_file_atomic(out[2], walk_summary_json(sc, r).dump(2) + "\n");
  io::write_file_atomic(out[3], walk_scenario_to_yaml_text(sc));
  return out;
}

}  // namespace biped
