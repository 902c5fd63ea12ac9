#include "biped/design/design_scenario.hpp"

#include "biped/scenario/scenario_yaml.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/schema_doc.hpp"
#include "biped/scenario/schema_yaml.hpp"

namespace biped {

namespace yaml = io::yaml;
using yaml::above;
using yaml::at_least;

namespace {

// The walking scenarios' controllers and gains (scenarios/walk_mc.yaml, scenarios/rabbit_walk.yaml)
// and super-twisting at its defaults, except CTC's: the walking files' kp = 1000, kd = 500 put
// an output pole at -2 1/s, too slow against a 0.7 s step for the full-order orbit of an HZD
// gait to be stable (the designed paper gait's impact states drift apart ~1.3x a step and the
// stance foot pulls at step 49); kp = 2500, kd = 100 put both at -50 (docs/DESIGN.md).
constexpr const char* kDefaultControllers = R"(
- {name: ctc, kind: ctc, ctc: {kp: 2500, kd: 100}}
- {name: smc, kind: smc, smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1}}
- {name: hybrid_smc, kind: hybrid_smc, smc: {lambda1: 500, lambda2: 10, k: 200, phi: 0.1, lambda_c: 0.1, lambda_e: 0.001}}
- {name: super_twisting, kind: super_twisting}
)";

}  // namespace

DesignScenario::DesignScenario() {
  const YAML::Node list = YAML::Load(kDefaultControllers);
  yaml::Problems p;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (auto c = schema::read_controller(p, list[i], yaml::index("controllers", i))) controllers.push_back(*c);
}

void describe(schema::Visitor& v, DesignSpec& d) {
  v.number({"step_length_m", "m", "stance foot to landing foot"}, d.step_length_m, above(0.0, 2.0));
  v.number({"speed_mps", "m/s", "walking speed (step length / step time); 0: free, the cost decides"}, d.speed_mps,
           at_least(0.0, 10.0));
  v.integer({"degree", "", "Bezier degree M of the four outputs (M + 1 coefficients each)"}, d.degree, 3, 8);
  v.integer({"intervals", "", "Simpson intervals over the step; constraints at their ends and middles"}, d.intervals, 4,
            400);
  v.section({"cost", "", "weights of the objective"}, [&](schema::Visitor& c) {
    c.number({"torque_sq", "", "int |u|^2 dt / step length (N^2 m s)"}, d.weight_torque_sq, at_least(0.0, 1e6));
    c.number({"peak_torque", "1/(N m)", "max |u_j| over the step"}, d.weight_peak_torque, at_least(0.0, 1e6));
    if (c.reading() && !(d.weight_torque_sq + d.weight_peak_torque > 0.0))
      c.problem("torque_sq", "torque_sq and peak_torque cannot both be 0");
  });
  v.section({"constraints", "", "what the periodic orbit must satisfy"}, [&](schema::Visitor& c) {
    c.number({"min_normal_force_N", "N", "stance foot's normal force at least this"}, d.min_normal_force_N,
             at_least(0.0, 1e5));
    c.number({"mu", "", "design friction coefficient: |F_x| <= mu F_y (below the walk's)"}, d.mu, above(0.0, 2.0));
    c.number({"clearance_m", "m",
              "swing foot above clearance_m (4 s (1 - s))^2: the peak mid-step, flat at the ends so a foot landing "
              "moving down passes"},
             d.clearance_m, at_least(0.0, 0.5));
    c.numbers({"torque_limit_Nm", "N m", "|u_j| limits, q1..q4 (one number: all four)"}, d.torque_limit_Nm.data(), 4,
              true, above(0.0, 1e5));
    c.numbers({"joint_lower_rad", "rad", "lower limits of q1..q4 along the orbit"}, d.joint_lower_rad.data(), 4, false,
              at_least(-10.0, 10.0));
    c.numbers({"joint_upper_rad", "rad", "upper limits of q1..q4, each > lower"}, d.joint_upper_rad.data(), 4, false,
              at_least(-10.0, 10.0));
    c.number({"max_map_slope", "", "the restricted Poincare map's slope delta^2 at most this (< 1: stable)"},
             d.max_map_slope, [] {
               auto r = above(0.0, 1.0);
               r.hi_open = true;
               return r;
             }());
    c.number({"min_phase_rate", "1/s", "s_dot at least this over the step"}, d.min_phase_rate, above(0.0, 100.0));
    if (c.reading())
      for (int j = 0; j < 4; ++j)
        if (!(d.joint_lower_rad[j] < d.joint_upper_rad[j]))
          c.problem("joint_upper_rad", fmt::format("q{}: upper {} must exceed lower {}", j + 1, d.joint_upper_rad[j],
                                                   d.joint_lower_rad[j]));
  });
  v.section(
      {"start", "", "the phase gait (docs/WALKING.md) fitted as the solver's start, at the step length"},
      [&](schema::Visitor& s) {
        s.number({"hip_height_m", "m", "hip height y_h"}, d.start.hip_height_m, above(0.0, 10.0));
        s.number({"clearance_m", "m", "peak of the swing-foot parabola"}, d.start.clearance_m, at_least(0.0, 10.0));
        s.number({"torso_angle_rad", "rad", "torso angle from the upward vertical"}, d.start.torso_angle_rad,
                 yaml::between_open(-1.2, 1.2));
      });
  v.section({"solver", "", "IPOPT (L-BFGS Hessian, exact first derivatives)"}, [&](schema::Visitor& s) {
    s.integer({"max_iterations", "", "iteration limit"}, d.max_iterations, 1, 100000);
    s.number({"tolerance", "", "IPOPT's tol"}, d.tolerance, above(0.0, 1.0));
    s.number({"max_time_s", "s", "CPU time limit"}, d.max_time_s, above(0.0, 86400.0));
    s.integer({"print_level", "", "IPOPT's output on stdout (0: none, 5: per iteration)"}, d.print_level, 0, 12);
  });
}

namespace {
void describe_walk(schema::Visitor& w, DesignScenario& sc) {
  w.integer({"steps", "", "steps of the designed gait's walk"}, sc.walk_steps, 1, 100000);
  w.number({"mu", "", "the walk's friction coefficient (>= the design's)"}, sc.walk_mu, above(0.0, 2.0));
  if (w.reading() && sc.walk_mu < sc.spec.mu)
    w.problem("mu", fmt::format("must be >= design.constraints.mu = {}, got {}", sc.spec.mu, sc.walk_mu));
}
void describe_sweep(schema::Visitor& w, DesignSweep& sw) {
  w.choice({"key", "", "the design key swept: step_length_m (m) or speed_mps (m/s)"}, sw.key,
           {"step_length_m", "speed_mps"});
  w.number_list({"values", "", "its values, designed in this order, each from the previous one's solution (1..50)"},
                sw.values, 50, above(0.0, 10.0));
}
void describe_starts(schema::Visitor& w, DesignStarts& st) {
  w.integer({"count", "", "starts beside design.start, each solved (0: design.start alone)"}, st.count, 0, 100);
  w.u64({"seed", "", "start k's draws come from (seed, k): the same starts for the same seed"}, st.seed);
  w.number({"torso_angle_spread_rad", "rad", "start k's torso angle: design.start's +- up to this, uniform"},
           st.torso_angle_spread_rad, at_least(0.0, 1.0));
  w.number({"hip_height_spread_m", "m", "start k's hip height: design.start's +- up to this, uniform"},
           st.hip_height_spread_m, at_least(0.0, 0.5));
}
}  // namespace

DesignSpec sweep_spec(const DesignSpec& spec, const DesignSweep& sweep, std::size_t i) {
  DesignSpec s = spec;
  if (!sweep.active()) return s;
  (sweep.key == "speed_mps" ? s.speed_mps : s.step_length_m) = sweep.values.at(i);
  return s;
}

std::string sweep_folder_name(const DesignSweep& sweep, std::size_t i) {
  return fmt::format("{}_{}", sweep.key, sweep.values.at(i));
}

void describe(schema::Visitor& v, DesignScenario& sc) {
  v.text({"name", "", "names the design"}, sc.name);
  v.text({"description", "", "free text"}, sc.description);
  static const std::string kModelDoc = "the robot: " + model_preset_list(false) + " or a map, as in every scenario";
  v.section(
      {"model", "", kModelDoc.c_str()}, [&](schema::Visitor& m) { schema::describe(m, sc.spec.model); }, "base");
  v.section({"design", "", "the gait design (docs/DESIGN.md)"}, [&](schema::Visitor& d) { describe(d, sc.spec); });
  v.controllers({"controllers", "", "walk.yaml's controllers (default: ctc, smc, hybrid_smc, super_twisting)"},
                sc.controllers);
  v.section({"walk", "", "walk.yaml's walk"}, [&](schema::Visitor& w) { describe_walk(w, sc); });
  v.section({"sweep", "", "one design per value of a design key, warm-started along the list (docs/DESIGN.md)"},
            [&](schema::Visitor& w) { describe_sweep(w, sc.sweep); });
  // Written out only when asked, so the resolved dump of a one-start design is what it always was.
  v.section({"starts", "", "several starts of one design, the best kept (docs/DESIGN.md §12)", sc.starts.active()},
            [&](schema::Visitor& w) { describe_starts(w, sc.starts); });
}

bool is_design_scenario(const YAML::Node& root) { return root.IsMap() && root["design"]; }

DesignScenario design_scenario_from_yaml(const YAML::Node& root, const std::string& source) {
  DesignScenario sc;
  yaml::Problems p;
  schema::read_yaml(p, root, "", [&](schema::Visitor& v) { describe(v, sc); });
  if (!root.IsMap()) p.raise(source);
  p.throw_if_any(source);
  if (sc.controllers.empty()) p.add("controllers", "at least one controller is required");
  for (const auto& s : sc.spec.problems()) p.add_line(s);
  for (std::size_t i = 0; i < sc.sweep.values.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k)
      if (sc.sweep.values[k] == sc.sweep.values[i])
        p.add(fmt::format("sweep.values[{}]", i), fmt::format("duplicate value {}", sc.sweep.values[i]));
    for (const auto& s : sweep_spec(sc.spec, sc.sweep, i).problems())
      if (s.starts_with("design." + sc.sweep.key + ":"))
        p.add(fmt::format("sweep.values[{}]", i), s.substr(s.find(':') + 2));
  }
  if (sc.starts.active() && sc.sweep.active())
    p.add("starts.count", "several starts apply to one design, not a sweep (a sweep warm-starts each value)");
  // The start must be a gait the legs can follow.
  PhaseGaitParams st = sc.spec.start;
  st.step_length_m = sc.spec.step_length_m;
  try {
    PhaseGait g(st, sc.spec.model);
  } catch (const std::exception& e) {
    p.add("design.start", e.what());
  }
  p.throw_if_any(source);
  return sc;
}

DesignScenario load_design_scenario(const std::filesystem::path& path) { return load_design_scenario(path, {}); }

DesignScenario load_design_scenario(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const std::string source = io::display_path(path);
  YAML::Node root = io::load_yaml_file(path);
  if (!overrides.empty()) {
    // The paths against a design file's defaults (its keys, the model's shorthand), as `biped run --set` does.
    const YAML::Node defaults = YAML::Load(design_scenario_to_yaml_text(DesignScenario{}));
    io::apply_each_override(root, overrides, source,
                            [&defaults](YAML::Node& r, const std::string& o) { io::apply_override(r, o, defaults); });
  }
  return design_scenario_from_yaml(root, source);
}

std::string design_scenario_to_yaml_text(const DesignScenario& sc) {
  DesignScenario copy = sc;
  YAML::Emitter e;
  schema::emit_yaml(e, schema::write_yaml([&](schema::Visitor& v) { describe(v, copy); }));
  return std::string(e.c_str()) + "\n";
}

std::string design_schema_markdown() {
  DesignScenario sc;
  // describe(DesignScenario) without model: and controllers:, which are a scenario's (docs/SCENARIO.md).
  return schema::markdown([&](schema::Visitor& v) {
    v.text({"name", "", "names the design"}, sc.name);
    v.text({"description", "", "free text"}, sc.description);
    v.section({"design", "", "the gait design (docs/DESIGN.md)"}, [&](schema::Visitor& d) { describe(d, sc.spec); });
    v.section({"walk", "", "walk.yaml's walk"}, [&](schema::Visitor& w) { describe_walk(w, sc); });
    v.section({"sweep", "", "one design per value of a design key, warm-started along the list (docs/DESIGN.md)"},
              [&](schema::Visitor& w) { describe_sweep(w, sc.sweep); });
    v.section({"starts", "", "several starts of one design, the best kept (docs/DESIGN.md §12)"},
              [&](schema::Visitor& w) { describe_starts(w, sc.starts); });
  });
}

WalkScenario designed_walk(const DesignScenario& sc, const DesignResult& r) {
  WalkScenario w;
  w.name = sc.name + "_walk";
  w.description =
      fmt::format("the gait designed by biped design ({}), nominal robot, {} steps", sc.name, sc.walk_steps);
  w.model = sc.spec.model;
  w.reference = ReferenceKind::Bezier;
  w.bezier_gait = r.gait;
  w.initial_phase_rate_per_s = r.summary.zd.sdot_plus > 0.0 ? r.summary.zd.sdot_plus : 1.0;
  w.controllers = sc.controllers;
  w.walk.max_steps = sc.walk_steps;
  w.walk.mu = sc.walk_mu;
  w.walk.max_time_s = std::max(60.0, 2.0 * sc.walk_steps * r.summary.step_time_s);
  return w;
}

std::string gait_yaml_text(const BezierGaitParams& g) {
  BezierGaitParams copy = g;
  YAML::Node gait = schema::write_yaml([&](schema::Visitor& v) { schema::describe(v, copy); });
  YAML::Node root(YAML::NodeType::Map);
  YAML::Node with_kind(YAML::NodeType::Map);
  with_kind["kind"] = "bezier";
  for (auto it = gait.begin(); it != gait.end(); ++it) with_kind[it->first] = it->second;
  root["gait"] = with_kind;
  YAML::Emitter e;
  schema::emit_yaml(e, root);
  return std::string(e.c_str()) + "\n";
}

std::string design_summary_json(const DesignScenario& sc, const DesignResult& r, const MultistartDesign* starts) {
  const DesignSummary& s = r.summary;
  const ZeroDynamics& z = s.zd;
  nlohmann::json j;
  j["design"] = {{"name", sc.name},
                 {"converged", r.converged},
                 {"status", r.status},
                 {"worst_violated_constraint", r.worst},
                 {"ipopt_iterations", r.iterations},
                 {"time_s", r.time_s},
                 {"derivative_time_s", r.derivative_time_s},
                 {"function_evaluations", r.evaluations},
                 {"derivative_evaluations", r.derivative_evaluations},
                 {"hessian", "limited-memory (L-BFGS)"},
                 {"degree", sc.spec.degree},
                 {"intervals", sc.spec.intervals}};
  j["orbit"] = {{"cost", s.cost},
                {"torque_sq_per_m", s.torque_sq_per_m},
                {"peak_torque_Nm", s.peak_torque_Nm},
                {"cost_of_transport", s.cost_of_transport},
                {"step_length_m", s.step_length_m},
                {"step_time_s", s.step_time_s},
                {"speed_mps", s.speed_mps},
                {"min_normal_force_N", s.min_normal_force_N},
                {"max_friction_ratio", s.max_friction_ratio},
                {"impact_impulse_y_Ns", s.impact_impulse_y_Ns},
                {"impact_friction_ratio", s.impact_friction_ratio},
                {"old_stance_foot_lift_mps", s.old_foot_lift_mps}};
  j["between_nodes"] = {{"grid", "8 x the nodes"},
                        {"cost", s.fine_cost},
                        {"max_constraint_violation", s.max_violation},
                        {"where", s.max_violation_where}};
  j["restricted_poincare_map"] = {{"fixed_point_zeta_minus", z.zeta_minus},
                                  {"slope", z.slope},
                                  {"delta", z.delta},
                                  {"V_end", z.V_end},
                                  {"V_max", z.V_max},
                                  {"sdot_minus", z.sdot_minus},
                                  {"sdot_plus", z.sdot_plus},
                                  {"step_time_s", z.step_time_s},
                                  {"exists", z.exists},
                                  {"impact_invariance_position_defect", z.position_defect},
                                  {"impact_invariance_velocity_defect", z.velocity_defect}};
  if (starts) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t k = 0; k < starts->starts.size(); ++k) {
      const StartOutcome& o = starts->starts[k];
      nlohmann::json e = {{"start", k},
                          {"torso_angle_rad", o.start.torso_angle_rad},
                          {"hip_height_m", o.start.hip_height_m},
                          {"solved", o.solved}};
      if (o.solved) {
        e["converged"] = o.result.converged;
        e["status"] = o.result.status;
        e["cost"] = o.result.summary.cost;
        e["slope"] = o.result.summary.zd.slope;
        e["ipopt_iterations"] = o.result.iterations;
        e["time_s"] = o.result.time_s;
      } else {
        e["problem"] = o.problem;
      }
      rows.push_back(e);
    }
    j["starts"] = {{"count", sc.starts.count},
                   {"seed", sc.starts.seed},
                   {"torso_angle_spread_rad", sc.starts.torso_angle_spread_rad},
                   {"hip_height_spread_m", sc.starts.hip_height_spread_m},
                   {"best", starts->best},
                   {"per_start", rows}};
  }
  return j.dump(2) + "\n";
}

}  // namespace biped
