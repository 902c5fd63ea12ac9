#include "biped/scenario/walk_output.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"

#include "biped/io/json_util.hpp"
#include "biped/scenario/results.hpp"

namespace biped {

std::string walk_rows_csv(const WalkResult& r, bool double_support) {
  std::string s =
      "t,step,tau,q0,q1,q2,q3,q4,dq0,dq1,dq2,dq3,dq4,u1,u2,u3,u4,y1,y2,y3,y4,grf_x,grf_y,"
      "stance_foot_x,stance_foot_y,stance_knee_x,stance_knee_y,hip_x,hip_y,torso_top_x,torso_top_y,"
      "swing_knee_x,swing_knee_y,swing_foot_x,swing_foot_y";
  s += double_support ? ",front_grf_x,front_grf_y,double_support\n" : "\n";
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
    if (double_support) s += fmt::format(",{:.9g},{:.9g},{}", w.front_grf[0], w.front_grf[1], w.double_support ? 1 : 0);
    s += "\n";
  }
  return s;
}

std::string walk_steps_csv(const WalkResult& r, bool double_support) {
  std::string s =
      "step,t_start,duration,length,speed,impulse_x,impulse_y,ke_before,ke_after,energy_lost,impact_valid,"
      "max_abs_y,max_abs_y_late,min_foot_before_mid,scuffed,min_normal_force,max_friction_ratio,momentum_error,"
      "x_stance_world,q0_plus,dq0_plus,max_normal_force,contact_valid,time_normal_violated,time_friction_violated,"
      "first_violation_t,max_e1,max_e2,max_e3,max_e4,rms_e1,rms_e2,rms_e3,rms_e4,corr1,corr2,corr3,corr4,"
      "max_upsilon1,max_upsilon2,max_upsilon3,max_upsilon4";
  s += double_support
           ? ",double_support,swap_touchdown,rear_impulse_x,rear_impulse_y,ds_duration,"
             "ds_rear_min_normal_force,ds_rear_max_friction_ratio,ds_front_min_normal_force,"
             "ds_front_max_friction_ratio,liftoff_cause,liftoff_rear_force,liftoff_foot_accel,"
             "liftoff_valid,impulse_push,micro_flights,micro_flight_time,micro_flight_max_height,micro_slides,"
             "micro_slide_time,micro_slide_distance\n"
           : "\n";
  for (const StepStats& st : r.steps) {
    s += fmt::format(
        "{},{:.9f},{:.9f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.6g},{:.6g},{:.6g},{},"
        "{:.6g},{:.6g},{:.3g},{:.9g},{:.9g},{:.9g},{:.6g},{},{:.6g},{:.6g},{}\n",
        st.index, st.t_start_s, st.duration_s, st.length_m, st.speed_mps, st.impulse[0], st.impulse[1], st.ke_before_J,
        st.ke_after_J, st.ke_before_J - st.ke_after_J, st.impact_valid ? 1 : 0, st.max_abs_y, st.max_abs_y_late,
        st.min_foot_before_mid_m, st.scuffed ? 1 : 0, st.min_normal_force_N, st.max_friction_ratio, st.momentum_error,
        st.x_stance_world_m, st.q_plus[0], st.dq_plus[0], st.max_normal_force_N, st.contact_valid ? 1 : 0,
        st.time_normal_violated_s, st.time_friction_violated_s,
        st.first_violation.any() ? fmt::format("{:.9f}", st.first_violation.t_s) : std::string());
    s.pop_back();  // the row continues with the step's tracking metrics
    const RunMetrics& m = st.tracking;
    for (const Vec4* v : {&m.max_abs_error, &m.rms_error, &m.observer_correlation, &m.max_abs_upsilon})
      for (int l = 0; l < 4; ++l) s += fmt::format(",{:.6g}", (*v)[l]);
    if (double_support)
      s += fmt::format(
          ",{},{},{:.9g},{:.9g},{:.9f},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{},{},{},{:.6g},{:.6g},{},{:.6g},{:"
          ".6g}",
          st.double_support ? 1 : 0, st.touchdown_problem.empty() ? 0 : 1, st.rear_impulse[0], st.rear_impulse[1],
          st.ds_duration_s, st.ds_rear.min_normal_force_N, st.ds_rear.max_friction_ratio,
          st.ds_front.min_normal_force_N, st.ds_front.max_friction_ratio, st.liftoff_cause, st.liftoff_rear_force_N,
          st.liftoff_foot_accel_mps2, st.liftoff_valid ? 1 : 0, st.impulses_push ? 1 : 0, st.micro_flights,
          st.micro_flight_s, st.micro_flight_max_height_m, st.micro_slides, st.micro_slide_s, st.micro_slide_dist_m);
    s += "\n";
  }
  return s;
}

namespace {

nlohmann::ordered_json violation_json(const ContactViolation& v) {
  if (!v.any()) return nullptr;
  return {{"step", v.step}, {"t_s", v.t_s}, {"tau", v.tau}, {"which", v.which}, {"value", v.value}};
}

}  // namespace

namespace {

// The tracking over the last n completed steps (last_steps_json's numbers).
struct LastSteps {
  std::size_t count = 0;
  int first_step = 0, last_step = 0;
  Vec4 max_e = Vec4::Zero(), rms_e = Vec4::Zero(), min_corr = Vec4::Constant(1.0), mean_corr = Vec4::Zero();
};

LastSteps last_steps(const std::vector<StepStats>& steps, std::size_t n) {
  LastSteps l;
  l.count = std::min(n, steps.size());
  if (l.count == 0) return l;
  Vec4 sum_rms2 = Vec4::Zero();
  double time = 0.0;
  for (std::size_t i = steps.size() - l.count; i < steps.size(); ++i) {
    const StepStats& s = steps[i];
    const RunMetrics& m = s.tracking;
    l.max_e = l.max_e.cwiseMax(m.max_abs_error);
    sum_rms2 += m.rms_error.cwiseAbs2() * s.duration_s;  // each step's mean square over its time
    l.min_corr = l.min_corr.cwiseMin(m.observer_correlation);
    l.mean_corr += m.observer_correlation / static_cast<double>(l.count);
    time += s.duration_s;
  }
  l.first_step = steps[steps.size() - l.count].index;
  l.last_step = steps.back().index;
  l.rms_e = time > 0.0 ? Vec4((sum_rms2 / time).cwiseSqrt()) : Vec4::Zero();
  return l;
}

}  // namespace

nlohmann::ordered_json last_steps_json(const std::vector<StepStats>& steps, std::size_t n, bool has_observer) {
  const LastSteps l = last_steps(steps, n);
  nlohmann::ordered_json j;
  j["count"] = l.count;
  if (l.count == 0) return j;
  j["first_step"] = l.first_step;
  j["last_step"] = l.last_step;
  j["max_abs_error"] = io::to_json_vector(l.max_e);
  j["rms_error"] = io::to_json_vector(l.rms_e);
  if (has_observer) {
    j["min_observer_correlation"] = io::to_json_vector(l.min_corr);
    j["mean_observer_correlation"] = io::to_json_vector(l.mean_corr);
  }
  return j;
}

std::string walk_tracking_line(const WalkResult& r, bool has_observer) {
  auto v4 = [](const Vec4& v) { return fmt::format("[{:.2e} {:.2e} {:.2e} {:.2e}]", v[0], v[1], v[2], v[3]); };
  std::string s =
      fmt::format("max |e| {} RMS {} rad over the walk", v4(r.tracking.max_abs_error), v4(r.tracking.rms_error));
  const LastSteps l = last_steps(r.steps, kLastSteps);
  if (l.count == 0) return s;
  s += fmt::format("; last {} steps: max |e| {} RMS {}", l.count, v4(l.max_e), v4(l.rms_e));
  if (has_observer)
    s += fmt::format(", lowest per-step corr(Upsilon_hat, Upsilon) [{:.3f} {:.3f} {:.3f} {:.3f}]", l.min_corr[0],
                     l.min_corr[1], l.min_corr[2], l.min_corr[3]);
  return s;
}

nlohmann::ordered_json walk_contact_json(const WalkResult& r, double mu) {
  const WalkContact c = r.contact();
  nlohmann::ordered_json per_step = nlohmann::ordered_json::array();
  auto add = [&](const StepStats& s, bool finished) {
    per_step.push_back({{"step", s.index},
                        {"finished", finished},
                        {"contact_valid", s.contact_valid},
                        {"min_normal_force_N", s.min_normal_force_N},
                        {"max_normal_force_N", s.max_normal_force_N},
                        {"max_friction_ratio", s.max_friction_ratio},
                        {"first_violation", violation_json(s.first_violation)}});
  };
  for (const auto& s : r.steps) add(s, true);
  if (r.unfinished) add(*r.unfinished, false);
  return {{"contact_valid", c.valid},
          {"mu", mu},
          {"min_normal_force_N", c.min_normal_force_N},
          {"max_normal_force_N", c.max_normal_force_N},
          {"max_friction_ratio", c.max_friction_ratio},
          {"time_normal_violated_s", c.time_normal_violated_s},
          {"time_friction_violated_s", c.time_friction_violated_s},
          {"first_violation", violation_json(c.first_violation)},
          {"steps_with_violation_count", c.steps_with_violation.size()},
          {"steps_with_violation", c.steps_with_violation},
          {"per_step", per_step}};
}

std::string walk_contact_verdict(const WalkResult& r, double mu) {
  const WalkContact c = r.contact();
  if (c.valid)
    return fmt::format(
        "valid in every step (min F_y = {:.1f} N, max F_y = {:.1f} N, max |F_x|/F_y = {:.3f} <= mu = {})",
        c.min_normal_force_N, c.max_normal_force_N, c.max_friction_ratio, mu);
  const ContactViolation& v = c.first_violation;
  const std::string first = v.which == "normal_force" ? fmt::format("F_y = {:.1f} N < 0", v.value)
                                                      : fmt::format("|F_x|/F_y = {:.3f} > mu", v.value);
  std::string spent;
  if (c.time_normal_violated_s > 0.0) spent += fmt::format("; F_y < 0 for {:.3f} s", c.time_normal_violated_s);
  if (c.time_friction_violated_s > 0.0)
    spent += fmt::format("; |F_x| > mu F_y for {:.3f} s", c.time_friction_violated_s);
  return fmt::format(
      "VIOLATED in {} of {} step(s), first at step {}, t = {:.4f} s (tau = {:.4f}): {}{}; min F_y = "
      "{:.1f} N, max F_y = {:.1f} N, max |F_x|/F_y = {:.3f} (mu = {})",
      c.steps_with_violation.size(), r.steps.size() + (r.unfinished ? 1 : 0), v.step, v.t_s, v.tau, first, spent,
      c.min_normal_force_N, c.max_normal_force_N, c.max_friction_ratio, mu);
}

bool walk_has_double_support(const WalkScenario& sc) {
  return sc.reference == ReferenceKind::Phase && sc.phase_gait.double_support_fraction > 0.0;
}

nlohmann::ordered_json walk_double_support_json(const WalkScenario& sc, const WalkResult& r) {
  const WalkDoubleSupport d = r.double_support();
  auto foot = [](const StepStats::Foot& f) {
    return nlohmann::ordered_json{{"min_normal_force_N", f.min_normal_force_N},
                                  {"max_friction_ratio", f.max_friction_ratio}};
  };
  return {{"fraction", sc.phase_gait.double_support_fraction},
          {"steps", d.steps},
          {"swap_touchdowns", d.swap_touchdowns},
          {"time_s", d.time_s},
          {"time_fraction", d.time_fraction},
          {"transitions_valid", d.transitions_valid},
          {"impulses_push", d.impulses_push},
          {"micro_flights", d.micro_flights},
          {"micro_flight_time_s", d.micro_flight_s},
          {"micro_flight_max_height_m", d.micro_flight_max_height_m},
          {"micro_slides", d.micro_slides},
          {"micro_slide_time_s", d.micro_slide_s},
          {"micro_slide_distance_m", d.micro_slide_dist_m},
          {"pull_tolerance_Ns", sc.walk.double_support_pull_tol_Ns},
          {"rear_foot", foot(d.rear)},
          {"front_foot", foot(d.front)}};
}

nlohmann::ordered_json walk_summary_json(const WalkScenario& sc, const WalkResult& r) {
  nlohmann::ordered_json j;
  j["scenario"] = sc.name;
  j["controller"] = sc.controllers.front().kind;
  j["controller_name"] = sc.controllers.front().name;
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
  j["contact"] = walk_contact_json(r, sc.walk.mu);
  j["post_impact_blend_tau"] = sc.walk.post_impact_blend_tau;
  if (walk_has_double_support(sc)) j["double_support"] = walk_double_support_json(sc, r);
  j["max_abs_y_late_rad"] = max_late;
  const bool observer = sc.controllers.front().observer_seed().has_value();
  nlohmann::ordered_json tracking;
  io::add_run_metrics_json(tracking, r.tracking, observer);
  j["tracking"] = tracking;
  j["last_steps"] = last_steps_json(r.steps, kLastSteps, observer);
  if (!r.steps.empty()) {
    const auto& l = r.steps.back();
    j["last_step"] = {{"duration_s", l.duration_s},
                      {"length_m", l.length_m},
                      {"speed_mps", l.speed_mps},
                      {"impulse_Ns", io::to_json_vector(l.impulse)},
                      {"energy_lost_J", l.ke_before_J - l.ke_after_J},
                      {"q_plus", io::to_json_vector(l.q_plus)},
                      {"dq_plus", io::to_json_vector(l.dq_plus)}};
  }
  j["build"] = io::build_info();
  return j;
}

std::vector<std::string> walk_contact_figure_files() {
  return {"contact_before_window.dat", "contact_after_window.dat", "contact_before_steps.dat",
          "contact_after_steps.dat",   "contact_before_after.gp",  "contact_before_after.png"};
}

std::filesystem::path write_walk_contact_figure(const std::filesystem::path& dir, const WalkResult& before,
                                                const WalkResult& after, const ContactFigureText& text, double mu) {
  if (before.rows.empty() || after.rows.empty() || before.steps.size() < 2)
    throw std::invalid_argument("contact figure: both runs must be recorded and walk at least 2 steps");
  io::prepare_output_dir(dir);
  // The window: the touchdown starting the step with the lowest normal force of
  // the first run (step >= 1), from 40 ms before it to 160 ms after, in both runs.
  int k = 1;
  for (const auto& s : before.steps)
    if (s.index >= 1 && s.min_normal_force_N < before.steps[static_cast<std::size_t>(k)].min_normal_force_N)
      k = s.index;
  auto window = [&](const WalkResult& r) {
    const double t0 = static_cast<std::size_t>(k) < r.steps.size() ? r.steps[static_cast<std::size_t>(k)].t_start_s
                                                                   : r.steps.back().t_start_s;
    std::string d = "# t-t_touchdown(s) grf_x(N) grf_y(N) u1 u2 u3 u4 (N m)\n";
    for (const WalkRow& w : r.rows)
      if (w.t >= t0 - 0.04 && w.t <= t0 + 0.16)
        d += fmt::format("{:.6f} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g}\n", w.t - t0, w.grf[0], w.grf[1], w.u[0],
                         w.u[1], w.u[2], w.u[3]);
    return d;
  };
  auto per_step = [](const WalkResult& r) {
    std::string d = "# step min_Fy(N) max_Fy(N) max|Fx|/Fy\n";
    for (const auto& s : r.steps)
      d += fmt::format("{} {:.6g} {:.6g} {:.6g}\n", s.index, s.min_normal_force_N, s.max_normal_force_N,
                       std::max(s.max_friction_ratio, 1e-3));
    return d;
  };
  io::write_file_atomic(dir / "contact_before_window.dat", window(before));
  io::write_file_atomic(dir / "contact_after_window.dat", window(after));
  io::write_file_atomic(dir / "contact_before_steps.dat", per_step(before));
  io::write_file_atomic(dir / "contact_after_steps.dat", per_step(after));
  // A label holding caller text: a gnuplot literal (io/gnuplot.hpp) in which
  // only `markup` is enhanced-text markup, the text is drawn as written.
  auto label = [](const std::string& markup, const std::string& literal, const std::string& suffix = "") {
    return io::gnuplot::quote(markup + io::gnuplot::enhanced_literal(literal) + suffix);
  };
  const std::string& B = text.before;
  const std::string& A = text.after;
  std::string gp = fmt::format(
      "set terminal pngcairo size 1500,1050 enhanced font 'Sans,12'\n"
      "set output 'contact_before_after.png'\n"
      "set multiplot layout 2,2 title {} font 'Sans,14'\n"
      "set grid\nset key right center box opaque\n"
      "set xlabel 'step'\nset ylabel 'min stance normal force F_y over the step (N)'\n"
      "set title 'per step: minimum normal force (F_y < 0: the ground would have to pull)'\n"
      "plot 0 w l lc rgb 'black' lw 1 dt 2 t 'F_y = 0', "
      "'contact_before_steps.dat' u 1:2 w lp pt 7 ps 0.6 lw 2 lc rgb '#c03030' t {}, "
      "'contact_after_steps.dat' u 1:2 w lp pt 5 ps 0.6 lw 2 lc rgb '#2050a0' t {}\n"
      "set logscale y\nset ylabel 'max |F_x| / F_y over the step'\n"
      "set title 'per step: friction ratio (over samples with F_y > 0; slipping above {{/Symbol m}})'\n"
      "plot {} w l lc rgb 'black' lw 1 dt 2 t '{{/Symbol m}} = {}', "
      "'contact_before_steps.dat' u 1:4 w lp pt 7 ps 0.6 lw 2 lc rgb '#c03030' t {}, "
      "'contact_after_steps.dat' u 1:4 w lp pt 5 ps 0.6 lw 2 lc rgb '#2050a0' t {}\n"
      "unset logscale y\nset key right top box opaque\nset offsets 0, 0, graph 0.45, 0\n"
      "set xlabel 'time from touchdown {} (s)'\nset ylabel 'stance ground reaction (N)'\n"
      "set title 'ground reaction around touchdown {} (worst step of the first run)'\n"
      "plot 0 w l lc rgb 'black' lw 1 dt 2 notitle, "
      "'contact_before_window.dat' u 1:3 w l lw 2 lc rgb '#c03030' t {}, "
      "'contact_before_window.dat' u 1:2 w l lw 1 dt 3 lc rgb '#c03030' t {}, "
      "'contact_after_window.dat' u 1:3 w l lw 2 lc rgb '#2050a0' t {}, "
      "'contact_after_window.dat' u 1:2 w l lw 1 dt 3 lc rgb '#2050a0' t {}\n"
      "set ylabel 'joint torque (N m)'\n"
      "set title 'joint torques around touchdown {}'\nset offsets 0, 0, graph 0.7, 0\n"
      "plot NaN w l lw 1 dt 2 lc rgb 'black' t {}, NaN w l lw 2.5 lc rgb 'black' t {}, "
      "'contact_before_window.dat' u 1:4 w l lw 1 dt 2 lc rgb '#c03030' t 'u_1 stance knee', "
      "'' u 1:5 w l lw 1 dt 2 lc rgb '#208020' t 'u_2 stance hip', "
      "'' u 1:6 w l lw 1 dt 2 lc rgb '#8040a0' t 'u_3 swing hip', "
      "'' u 1:7 w l lw 1 dt 2 lc rgb '#d08000' t 'u_4 swing knee', "
      "'contact_after_window.dat' u 1:4 w l lw 2.5 lc rgb '#c03030' notitle, "
      "'' u 1:5 w l lw 2.5 lc rgb '#208020' notitle, '' u 1:6 w l lw 2.5 lc rgb '#8040a0' notitle, "
      "'' u 1:7 w l lw 2.5 lc rgb '#d08000' notitle\n"
      "unset multiplot\nunset output\n",
      label("", text.title), label("", B), label("", A), mu, mu, label("", B), label("", A), k, k, label("F_y, ", B),
      label("F_x, ", B), label("F_y, ", A), label("F_x, ", A), k, label("", B, ": dashed"), label("", A, ": solid"));
  io::write_file_atomic(dir / "contact_before_after.gp", gp);
  return io::gnuplot::render(dir, "contact_before_after.gp", "contact_before_after.png");
}

std::vector<std::filesystem::path> write_walk_results(const std::filesystem::path& dir, const WalkScenario& sc,
                                                      const WalkResult& r) {
  io::prepare_output_dir(dir);
  const std::vector<std::string> names{"run.csv", "steps.csv", "scenario.resolved.yaml", "summary.json"};
  io::start_outputs(dir, names);
  std::vector<std::filesystem::path> out;
  for (const auto& n : names) out.push_back(dir / n);
  const bool ds = walk_has_double_support(sc);
  io::write_file_atomic(out[0], walk_rows_csv(r, ds));
  io::write_file_atomic(out[1], walk_steps_csv(r, ds));
  io::write_file_atomic(out[2], walk_scenario_to_yaml_text(sc));
  io::write_file_atomic(out[3], io::json_text(walk_summary_json(sc, r)) + "\n");
  return out;
}

}  // namespace biped
