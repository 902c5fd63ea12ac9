#include "biped/scenario/walk_scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "biped/io/output.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/schema_yaml.hpp"

namespace biped {
namespace {

namespace yaml = io::yaml;
namespace limits = io::yaml::limits;
using yaml::MapReader;
using yaml::Problems;
using yaml::Range;

// Bounds that keep a walk finite in time and memory, whatever the file says.
constexpr double kMinDt = schema::kMinWalkDt, kMaxDt = schema::kMaxWalkDt;
constexpr double kMaxWalkSteps = 1e7;  // RK4 steps per walk
constexpr double kMaxWalkRows = 1e6;   // recorded rows (run.csv)

// The walk's length in RK4 steps and recorded rows, bounded: it ends at
// `steps` steps, each at most max_step_time_s long, or at max_time_s.
std::vector<std::string> walk_bound_problems(const WalkOptions& o) {
  std::vector<std::string> out;
  if (!(o.sim.dt_s >= kMinDt) || !(o.sim.dt_s <= kMaxDt) || !(o.max_time_s > 0) || !(o.max_step_time_s > 0) ||
      o.max_steps < 1 || o.record_every < 1)
    return out;  // reported by the range checks
  const double t = std::min(o.max_time_s, o.max_steps * o.max_step_time_s);
  const int sub = o.sim.mode == SimMode::Sampled ? std::max(o.sim.substeps, 1) : 1;
  const double steps = t / o.sim.dt_s;
  if (steps * sub > kMaxWalkSteps)
    out.push_back(
        fmt::format("walk.dt_s: at most {:g} integration steps per walk (min(max_time_s, steps * "
                    "max_step_time_s) / dt_s{}); raise dt_s or lower max_time_s, got dt_s = {} for {} s",
                    kMaxWalkSteps, sub > 1 ? " * substeps" : "", o.sim.dt_s, t));
  else if (steps / o.record_every > kMaxWalkRows)
    out.push_back(
        fmt::format("walk.record_every: at most {:g} recorded rows per walk (min(max_time_s, steps * "
                    "max_step_time_s) / dt_s / record_every); raise record_every, got {}",
                    kMaxWalkRows, o.record_every));
  return out;
}

// The gaits and the true robot, built as a run builds them.
void cross_checks(Problems& p, const WalkScenario& sc) {
  if (sc.reference == ReferenceKind::Phase) {
    try {
      PhaseGait g(sc.phase_gait, sc.model);
    } catch (const std::exception& e) {
      io::add_exception_lines(p, e.what(), "invalid phase gait", "gait");
    }
  } else if (sc.reference == ReferenceKind::Bezier) {
    try {
      BezierGait g(sc.bezier_gait);
    } catch (const std::exception& e) {
      io::add_exception_lines(p, e.what(), "invalid bezier gait", "gait");
    }
  } else {
    io::check_clock_gait(p, sc.clock_gait, sc.model, "gait");
  }
  io::check_true_plant(p, sc.model, sc.uncertainty, "uncertainty");
}

}  // namespace

std::vector<std::string> WalkScenario::problems() const {
  std::vector<std::string> out;
  for (auto&& v : {model.problems("model."), uncertainty.problems("uncertainty."),
                   reference == ReferenceKind::Phase   ? phase_gait.problems("gait.")
                   : reference == ReferenceKind::Clock ? clock_gait.problems("gait.")
                                                       : bezier_gait.problems("gait."),
                   walk.problems("walk."), walk_bound_problems(walk)})
    out.insert(out.end(), v.begin(), v.end());
  if (controllers.empty()) out.push_back("controllers: at least one controller is required");
  for (std::size_t i = 0; i < controllers.size(); ++i)
    for (const auto& s :
         controllers[i].problems(fmt::format("controllers[{}].{}.", i, controllers[i].type().params_key)))
      out.push_back(s);
  if (reference == ReferenceKind::Phase && phase_gait.double_support_fraction > 0.0) {
    if (walk.sim.mode == SimMode::Sampled)
      out.push_back(
          "walk.mode: sampled needs gait.double_support_fraction = 0 (double support runs the controller "
          "continuously)");
    // Force pulses act in double support too; the ground's shape and impulses in single support only.
    if (walk.environment.ground_active())
      out.push_back(
          "environment: slope_rad, step and terrain need gait.double_support_fraction = 0 (the ground's shape "
          "acts in single support only)");
    for (std::size_t i = 0; i < walk.environment.pushes.size(); ++i)
      if (walk.environment.pushes[i].impulse_Ns > 0.0)
        out.push_back(fmt::format(
            "environment.pushes[{}].impulse_Ns: needs gait.double_support_fraction = 0 (an impulse acts in single "
            "support only; a force pulse, magnitude_N, acts in double support too)",
            i));
  }
  if (!std::isfinite(initial_phase_rate_per_s) || !(initial_phase_rate_per_s > 0.0))
    out.push_back(fmt::format("initial.phase_rate_per_s: must be > 0, got {}", initial_phase_rate_per_s));
  return out;
}

WalkScenario WalkScenario::only(std::size_t i) const {
  WalkScenario one = *this;
  one.controllers = {controllers.at(i)};
  return one;
}

WalkScenario walk_scenario_from_yaml(const YAML::Node& root, const std::string& source) {
  WalkScenario sc;
  Problems p;
  schema::read_yaml(p, root, "", [&](schema::Visitor& v) { describe(v, sc); });
  if (!root.IsMap()) p.raise(source);
  p.throw_if_any(source);
  check_walk_scenario(sc, source);
  return sc;
}

void check_walk_scenario(const WalkScenario& sc, const std::string& source) {
  Problems p;
  for (const auto& s : walk_bound_problems(sc.walk)) p.add_line(s);
  if (p.empty()) cross_checks(p, sc);
  if (p.empty())
    for (const auto& s : sc.problems()) p.add_line(s);
  p.throw_if_any(source);
}

void apply_walk_override(YAML::Node& root, const std::string& assignment) {
  WalkScenario defaults;
  YAML::Node def = schema::write_yaml([&](schema::Visitor& v) { describe(v, defaults); });
  // The gait's keys depend on its kind: a missing gait starts as {kind: phase}, so `gait.kind=clock` switches it.
  YAML::Node gait(YAML::NodeType::Map);
  gait["kind"] = "phase";
  def["gait"] = gait;
  io::apply_override(root, assignment, def);
}

void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides, const std::string& source) {
  const bool walking = is_walking_scenario(root);
  io::apply_each_override(root, overrides, source, [walking](YAML::Node& r, const std::string& o) {
    if (walking)
      apply_walk_override(r, o);
    else
      io::apply_override(r, o);
  });
}

WalkScenario load_walk_scenario(const std::filesystem::path& path) { return load_walk_scenario(path, {}); }

WalkScenario load_walk_scenario(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const std::string source = io::display_path(path);
  YAML::Node root = io::load_yaml_file(path);
  io::apply_each_override(root, overrides, source, apply_walk_override);
  return walk_scenario_from_yaml(root, source);
}

std::string walk_scenario_to_yaml_text(const WalkScenario& sc) {
  WalkScenario copy = sc;
  YAML::Emitter e;
  schema::emit_yaml(e, schema::write_yaml([&](schema::Visitor& v) { describe(v, copy); }));
  return std::string(e.c_str()) + "\n";
}

void describe(schema::Visitor& v, WalkScenario& sc) {
  v.text({"name", "", "names the walk"}, sc.name);
  v.text({"description", "", "free text"}, sc.description);
  static const std::string kModelDoc =
      "the nominal robot, as in a single-step scenario: " + model_preset_list(false) + " or a map";
  v.section(
      {"model", "", kModelDoc.c_str()}, [&](schema::Visitor& m) { schema::describe(m, sc.model); }, "base");
  // `none` (the default) and `paper` are the two laws; a map starts from none.
  v.section(
      {"uncertainty", "", "how the true robot differs (`none`, `paper` or a map)"},
      [&](schema::Visitor& u) { schema::describe(u, sc.uncertainty); }, "base");
  if (v.reading() && v.given("uncertainty")) {
    const std::string as_written = v.as_written("uncertainty", 0.0);
    sc.uncertainty_preset = as_written == "none" || as_written == "paper" ? as_written : "custom";
  }
  // The kind first: it decides which keys the section has.
  v.section({"gait", "", "the reference the controllers track: a phase gait (the keys below) or a clock gait"},
            [&](schema::Visitor& g) {
              schema::enumeration(g,
                                  {"kind", "",
                                   "phase: indexed by the hip's progress; clock: by time, with the keys "
                                   "of a single-step scenario's gait; bezier: virtual constraints, "
                                   "Bezier polynomials of a phase variable (biped design writes them)"},
                                  sc.reference, {"phase", "clock", "bezier"});
              if (sc.reference == ReferenceKind::Phase)
                schema::describe(g, sc.phase_gait);
              else if (sc.reference == ReferenceKind::Clock)
                schema::describe(g, sc.clock_gait);
              else
                schema::describe(g, sc.bezier_gait);
            });
  v.section({"initial", "", "the initial state"}, [&](schema::Visitor& i) {
    i.number({"phase_rate_per_s", "1/s", "tau_dot at the start (phase reference)"}, sc.initial_phase_rate_per_s,
             yaml::above(0.0, 100.0));
  });
  v.controllers({"controllers", "", "the controllers, each walked on the same robot (default: hybrid_smc)"},
                sc.controllers);
  v.section({"walk", "", "steps, integration, falls, impacts"},
            [&](schema::Visitor& w) { schema::describe(w, sc.walk); });
  // Written out only when set, so the resolved dump of an exact-sensing walk is what it always was.
  v.section({"sensing", "",
             "what the controller sees, in the step's coordinates: encoders, noise, velocity estimate, delay "
             "(walk.mode sampled; docs/MODEL.md §7)",
             sc.walk.sim.sensing.active() || sc.walk.sim.noise_seed != SimOptions{}.noise_seed},
            [&](schema::Visitor& s) { schema::describe(s, sc.walk.sim.sensing, sc.walk.sim.noise_seed); });
  v.section({"actuation", "",
             "what the motors deliver: rate limit, bandwidth, joint friction, torque noise (docs/MODEL.md §7)",
             sc.walk.sim.actuation.active()},
            [&](schema::Visitor& a) { schema::describe(a, sc.walk.sim.actuation); });
  // Written out only when set, so the resolved dump of a walk on flat, quiet ground is what it always was.
  v.section({"environment", "", "pushes on the torso, slope, a step, random terrain (docs/MODEL.md §7, Environment)",
             sc.walk.environment.active() || sc.walk.environment.terrain_seed != EnvironmentOptions{}.terrain_seed},
            [&](schema::Visitor& e) { schema::describe(e, sc.walk.environment); });
}

bool is_walking_scenario(const YAML::Node& root) {
  if (!root.IsMap()) return false;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string& key = it->first.Scalar();
    if (key == "walk" || key == "controller" || key == "reference" || key == "clock_gait") return true;
    if (key == "gait" && it->second.IsMap()) {
      const YAML::Node kind = it->second["kind"];
      if (kind && kind.IsScalar() && (kind.Scalar() == "phase" || kind.Scalar() == "bezier")) return true;
    }
  }
  return false;
}

ControllerSpec default_walk_controller() { return ControllerSpec::of_kind("hybrid_smc"); }

bool set_walk_controller_kind(WalkScenario& sc, const std::string& kind) {
  const ControllerType* t = find_controller_type(kind);
  if (!t) return false;
  for (const auto& c : sc.controllers)
    if (c.kind == kind) {
      const ControllerSpec keep = c;
      sc.controllers = {keep};
      return true;
    }
  // Parameters of the same struct are kept (smc <-> hybrid_smc); another struct starts at its defaults.
  const ControllerSpec& first = sc.controllers.at(0);
  std::any params = t->defaults.type() == first.params.type() ? first.params : t->defaults;
  sc.controllers = {ControllerSpec{t->kind, t->kind, std::move(params)}};
  return true;
}

WalkRig::WalkRig(const WalkScenario& sc, std::size_t controller_index)
    : nominal(sc.model),
      plant(sc.model, sc.uncertainty),
      controller(sc.controllers.at(controller_index).build()),
      reference(sc.reference) {
  if (sc.reference == ReferenceKind::Phase)
    phase.emplace(sc.phase_gait, sc.model);
  else if (sc.reference == ReferenceKind::Clock)
    clock.emplace(sc.clock_gait, sc.model);
  else
    bezier.emplace(sc.bezier_gait);
}

WalkSetup WalkRig::setup() const {
  WalkSetup s;
  s.nominal = &nominal;
  s.plant = &plant;
  s.controller = controller.get();
  s.reference = reference;
  s.phase = phase ? &*phase : nullptr;
  s.clock = clock ? &*clock : nullptr;
  s.bezier = bezier ? &*bezier : nullptr;
  return s;
}

WalkRun run_walk(const WalkScenario& sc, std::size_t controller) {
  const WalkRig rig(sc, controller);
  const WalkSetup s = rig.setup();
  WalkRun run;
  initial_state_for_walk(s, sc.initial_phase_rate_per_s, run.q0, run.dq0);
  run.result = simulate_walk(s, run.q0, run.dq0, sc.walk);
  return run;
}

}  // namespace biped
