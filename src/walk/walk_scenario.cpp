#include "biped/walk/walk_scenario.hpp"

#include <fmt/format.h>
#include <set>
#include <sstream>
#include <stdexcept>

namespace biped {
namespace {

// Strict reader: every key read is marked; the rest are reported as unknown.
class Reader {
 public:
  std::vector<std::string> problems;

  bool is_map(const YAML::Node& n, const std::string& path) {
    if (!n || n.IsNull()) return false;
    if (!n.IsMap()) {
      problems.push_back(fmt::format("{}: must be a mapping", path));
      return false;
    }
    return true;
  }
  void keys(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> allowed) {
    if (!n.IsMap()) return;
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!ok.count(k)) {
        std::string list;
        for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        problems.push_back(fmt::format("{}{}: unknown key (allowed: {})", path.empty() ? "" : path + ".", k, list));
      }
    }
  }
  void num(const YAML::Node& n, const std::string& key, const std::string& path, double& out) {
    const YAML::Node v = n[key];
    if (!v) return;
    try {
      if (!v.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
      out = v.as<double>();
    } catch (const YAML::Exception&) {
      problems.push_back(fmt::format("{}.{}: must be a number, got '{}'", path, key, dump(v)));
    }
  }
  void integer(const YAML::Node& n, const std::string& key, const std::string& path, int& out) {
    const YAML::Node v = n[key];
    if (!v) return;
    try {
      out = v.as<int>();
    } catch (const YAML::Exception&) {
      problems.push_back(fmt::format("{}.{}: must be an integer, got '{}'", path, key, dump(v)));
    }
  }
  void boolean(const YAML::Node& n, const std::string& key, const std::string& path, bool& out) {
    const YAML::Node v = n[key];
    if (!v) return;
    try {
      out = v.as<bool>();
    } catch (const YAML::Exception&) {
      problems.push_back(fmt::format("{}.{}: must be true or false, got '{}'", path, key, dump(v)));
    }
  }
  void str(const YAML::Node& n, const std::string& key, const std::string& path, std::string& out) {
    const YAML::Node v = n[key];
    if (!v) return;
    if (!v.IsScalar()) {
      problems.push_back(fmt::format("{}.{}: must be a string", path, key));
      return;
    }
    out = v.as<std::string>();
  }
  // A scalar (applied to all) or a list of exactly N numbers.
  template <int N>
  void vec(const YAML::Node& n, const std::string& key, const std::string& path, Eigen::Matrix<double, N, 1>& out) {
    const YAML::Node v = n[key];
    if (!v) return;
    try {
      if (v.IsScalar()) {
        out.setConstant(v.as<double>());
      } else if (v.IsSequence() && static_cast<int>(v.size()) == N) {
        for (int i = 0; i < N; ++i) out[i] = v[i].as<double>();
      } else {
        throw YAML::Exception(YAML::Mark(), "");
      }
    } catch (const YAML::Exception&) {
      problems.push_back(fmt::format("{}.{}: must be a number or a list of {} numbers, got '{}'", path, key, N, dump(v)));
    }
  }
  void arr5(const YAML::Node& n, const std::string& key, const std::string& path, std::array<double, 5>& out) {
    Vec5 v = Vec5::Map(out.data());
    vec<5>(n, key, path, v);
    for (int i = 0; i < 5; ++i) out[i] = v[i];
  }
  static std::string dump(const YAML::Node& v) {
    YAML::Emitter e;
    e << YAML::Flow << v;
    return e.c_str();
  }
};

}  // namespace

std::vector<std::string> WalkScenario::problems() const {
  std::vector<std::string> out;
  for (auto&& v : {model.problems("model."), uncertainty.problems("uncertainty."), phase_gait.problems("gait."),
                   clock_gait.problems("clock_gait."), controller.problems("controller."), walk.problems("walk.")})
    out.insert(out.end(), v.begin(), v.end());
  if (!std::isfinite(initial_phase_rate_per_s) || !(initial_phase_rate_per_s > 0.0))
    out.push_back(fmt::format("initial.phase_rate_per_s: must be > 0, got {}", initial_phase_rate_per_s));
  return out;
}

WalkScenario walk_scenario_from_yaml(const YAML::Node& root, const std::string& source) {
  WalkScenario sc;
  Reader r;
  if (!root.IsMap()) throw std::invalid_argument(source + ": a walk scenario must be a YAML mapping");
  r.keys(root, "", {"name", "description", "model", "uncertainty", "reference", "gait", "clock_gait", "initial",
                    "controller", "walk"});
  r.str(root, "name", "", sc.name);
  r.str(root, "description", "", sc.description);
  if (const YAML::Node m = root["model"]; r.is_map(m, "model")) {
    r.keys(m, "model", {"gravity_mps2", "mass_kg", "length_m", "com_m", "inertia_kgm2"});
    r.num(m, "gravity_mps2", "model", sc.model.gravity_mps2);
    std::array<double, 5> a{};
    const char* names[4] = {"mass_kg", "length_m", "com_m", "inertia_kgm2"};
    for (int f = 0; f < 4; ++f) {
      for (int i = 0; i < 5; ++i) {
        const LinkParams& L = sc.model.link[i];
        a[i] = f == 0 ? L.mass_kg : f == 1 ? L.length_m : f == 2 ? L.com_m : L.inertia_kgm2;
      }
      r.arr5(m, names[f], "model", a);
      for (int i = 0; i < 5; ++i) {
        LinkParams& L = sc.model.link[i];
        (f == 0 ? L.mass_kg : f == 1 ? L.length_m : f == 2 ? L.com_m : L.inertia_kgm2) = a[i];
      }
    }
  }
  if (const YAML::Node u = root["uncertainty"]; u) {
    if (u.IsScalar()) {
      const std::string s = u.as<std::string>();
      if (s == "none") sc.uncertainty = UncertaintyLaw::none(), sc.uncertainty_preset = "none";
      else if (s == "paper") sc.uncertainty = UncertaintyLaw::paper(), sc.uncertainty_preset = "paper";
      else r.problems.push_back(fmt::format("uncertainty: must be none, paper or a mapping, got '{}'", s));
    } else if (r.is_map(u, "uncertainty")) {
      r.keys(u, "uncertainty", {"preset", "mass_factor", "length_factor", "torso_mass_amplitude",
                                "torso_mass_period_s", "disturbance", "disturbance_scale"});
      std::string preset = "none";
      r.str(u, "preset", "uncertainty", preset);
      if (preset == "paper") sc.uncertainty = UncertaintyLaw::paper();
      else if (preset != "none") r.problems.push_back(fmt::format("uncertainty.preset: must be none or paper, got '{}'", preset));
      sc.uncertainty_preset = "custom";
      r.arr5(u, "mass_factor", "uncertainty", sc.uncertainty.mass_factor);
      r.arr5(u, "length_factor", "uncertainty", sc.uncertainty.length_factor);
      r.num(u, "torso_mass_amplitude", "uncertainty", sc.uncertainty.torso_mass_amplitude);
      r.num(u, "torso_mass_period_s", "uncertainty", sc.uncertainty.torso_mass_period_s);
      // The full disturbance (what scenario.resolved.yaml writes): five rows q0..q4,
      // each {amplitude_Nm, omega_radps, phase_rad}; it replaces the preset's.
      if (const YAML::Node d = u["disturbance"]; d) {
        if (!d.IsSequence() || d.size() != 5) {
          r.problems.push_back(fmt::format("uncertainty.disturbance: must be a list of 5 rows {{amplitude_Nm, "
                                           "omega_radps, phase_rad}}, got '{}'",
                                           Reader::dump(d)));
        } else {
          for (std::size_t i = 0; i < 5; ++i) {
            const std::string path = fmt::format("uncertainty.disturbance[{}]", i);
            if (!r.is_map(d[i], path)) {
              if (!d[i] || d[i].IsNull()) r.problems.push_back(path + ": must be a mapping");
              continue;
            }
            r.keys(d[i], path, {"amplitude_Nm", "omega_radps", "phase_rad"});
            Sinusoid& sn = sc.uncertainty.disturbance[i];
            r.num(d[i], "amplitude_Nm", path, sn.amplitude);
            r.num(d[i], "omega_radps", path, sn.omega_radps);
            r.num(d[i], "phase_rad", path, sn.phase_rad);
          }
        }
      }
      double ds = 1.0;
      r.num(u, "disturbance_scale", "uncertainty", ds);
      if (!std::isfinite(ds) || ds < 0.0)
        r.problems.push_back(fmt::format("uncertainty.disturbance_scale: must be >= 0, got {}", ds));
      for (auto& d : sc.uncertainty.disturbance) d.amplitude *= ds;
    }
  }
  if (const YAML::Node ref = root["reference"]; ref) {
    const std::string s = ref.IsScalar() ? ref.as<std::string>() : "?";
    if (s == "phase") sc.reference = ReferenceKind::Phase;
    else if (s == "clock") sc.reference = ReferenceKind::Clock;
    else r.problems.push_back(fmt::format("reference: must be phase or clock, got '{}'", Reader::dump(ref)));
  }
  if (const YAML::Node g = root["gait"]; r.is_map(g, "gait")) {
    r.keys(g, "gait", {"step_length_m", "hip_height_m", "clearance_m", "torso_angle_rad", "hip_bob_m"});
    r.num(g, "hip_bob_m", "gait", sc.phase_gait.hip_bob_m);
    r.num(g, "step_length_m", "gait", sc.phase_gait.step_length_m);
    r.num(g, "hip_height_m", "gait", sc.phase_gait.hip_height_m);
    r.num(g, "clearance_m", "gait", sc.phase_gait.clearance_m);
    r.num(g, "torso_angle_rad", "gait", sc.phase_gait.torso_angle_rad);
  }
  if (const YAML::Node g = root["clock_gait"]; r.is_map(g, "clock_gait")) {
    r.keys(g, "clock_gait", {"step_length_m", "period_s", "hip_height_m", "clearance_m", "torso_angle_rad",
                             "pendulum_length_m"});
    r.num(g, "step_length_m", "clock_gait", sc.clock_gait.step_length_m);
    r.num(g, "period_s", "clock_gait", sc.clock_gait.period_s);
    r.num(g, "hip_height_m", "clock_gait", sc.clock_gait.hip_height_m);
    r.num(g, "clearance_m", "clock_gait", sc.clock_gait.clearance_m);
    r.num(g, "torso_angle_rad", "clock_gait", sc.clock_gait.torso_angle_rad);
    r.num(g, "pendulum_length_m", "clock_gait", sc.clock_gait.pendulum_length_m);
  }
  if (const YAML::Node i = root["initial"]; r.is_map(i, "initial")) {
    r.keys(i, "initial", {"phase_rate_per_s"});
    r.num(i, "phase_rate_per_s", "initial", sc.initial_phase_rate_per_s);
  }
  if (const YAML::Node c = root["controller"]; r.is_map(c, "controller")) {
    r.keys(c, "controller", {"kind", "ctc", "smc"});
    std::string kind = to_string(sc.controller.law);
    r.str(c, "kind", "controller", kind);
    if (!tracking_law_from_string(kind, sc.controller.law))
      r.problems.push_back(fmt::format("controller.kind: must be ctc, smc or hybrid_smc, got '{}'", kind));
    if (const YAML::Node k = c["ctc"]; r.is_map(k, "controller.ctc")) {
      r.keys(k, "controller.ctc", {"kp", "kd"});
      r.vec<4>(k, "kp", "controller.ctc", sc.controller.pd.kp);
      r.vec<4>(k, "kd", "controller.ctc", sc.controller.pd.kd);
    }
    if (const YAML::Node k = c["smc"]; r.is_map(k, "controller.smc")) {
      r.keys(k, "controller.smc", {"lambda1", "lambda2", "k", "phi", "lambda_c", "lambda_e", "wnn_seed", "wnn_nodes"});
      SmcParams& s = sc.controller.smc;
      r.vec<4>(k, "lambda1", "controller.smc", s.lambda1);
      r.vec<4>(k, "lambda2", "controller.smc", s.lambda2);
      r.vec<4>(k, "k", "controller.smc", s.k);
      r.num(k, "phi", "controller.smc", s.phi);
      r.vec<4>(k, "lambda_c", "controller.smc", s.lambda_c);
      r.vec<4>(k, "lambda_e", "controller.smc", s.lambda_e);
      int seed = static_cast<int>(s.wnn.seed);
      r.integer(k, "wnn_seed", "controller.smc", seed);
      s.wnn.seed = static_cast<std::uint64_t>(seed);
      r.integer(k, "wnn_nodes", "controller.smc", s.wnn.nodes);
    }
  }
  if (const YAML::Node w = root["walk"]; r.is_map(w, "walk")) {
    r.keys(w, "walk", {"steps", "max_time_s", "dt_s", "mu", "min_hip_height_m", "knee_min_rad", "scuff_report_m",
                       "scuff_fall_m", "max_step_time_s", "event_tol_s", "reset_integral_at_impact",
                       "stop_on_invalid_impact", "stop_on_contact_violation", "record_every",
                       "post_impact_blend_tau"});
    WalkOptions& o = sc.walk;
    r.integer(w, "steps", "walk", o.max_steps);
    r.num(w, "max_time_s", "walk", o.max_time_s);
    r.num(w, "dt_s", "walk", o.dt_s);
    r.num(w, "mu", "walk", o.mu);
    r.num(w, "min_hip_height_m", "walk", o.min_hip_height_m);
    r.num(w, "knee_min_rad", "walk", o.knee_min_rad);
    r.num(w, "scuff_report_m", "walk", o.scuff_report_m);
    r.num(w, "scuff_fall_m", "walk", o.scuff_fall_m);
    r.num(w, "max_step_time_s", "walk", o.max_step_time_s);
    r.num(w, "event_tol_s", "walk", o.event_tol_s);
    r.boolean(w, "reset_integral_at_impact", "walk", o.reset_integral_at_impact);
    r.boolean(w, "stop_on_invalid_impact", "walk", o.stop_on_invalid_impact);
    r.boolean(w, "stop_on_contact_violation", "walk", o.stop_on_contact_violation);
    r.integer(w, "record_every", "walk", o.record_every);
    r.num(w, "post_impact_blend_tau", "walk", o.post_impact_blend_tau);
  }
  if (r.problems.empty()) {
    auto more = sc.problems();
    r.problems.insert(r.problems.end(), more.begin(), more.end());
  }
  if (!r.problems.empty()) {
    std::string msg = fmt::format("{}: {} problem(s):", source, r.problems.size());
    for (const auto& p : r.problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }
  return sc;
}

WalkScenario load_walk_scenario(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("{}: cannot read YAML: {}", path.string(), e.what()));
  }
  return walk_scenario_from_yaml(root, path.string());
}

std::string walk_scenario_to_yaml_text(const WalkScenario& sc) {
  YAML::Emitter e;
  auto v4 = [&](const Vec4& v) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 4; ++i) e << v[i];
    e << YAML::EndSeq;
  };
  auto a5 = [&](const std::array<double, 5>& v) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double x : v) e << x;
    e << YAML::EndSeq;
  };
  e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << sc.name;
  e << YAML::Key << "description" << YAML::Value << sc.description;
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "gravity_mps2" << YAML::Value << sc.model.gravity_mps2;
  std::array<double, 5> a{};
  const char* names[4] = {"mass_kg", "length_m", "com_m", "inertia_kgm2"};
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 5; ++i) {
      const LinkParams& L = sc.model.link[i];
      a[i] = f == 0 ? L.mass_kg : f == 1 ? L.length_m : f == 2 ? L.com_m : L.inertia_kgm2;
    }
    e << YAML::Key << names[f] << YAML::Value;
    a5(a);
  }
  e << YAML::EndMap;
  e << YAML::Key << "uncertainty" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mass_factor" << YAML::Value;
  a5(sc.uncertainty.mass_factor);
  e << YAML::Key << "length_factor" << YAML::Value;
  a5(sc.uncertainty.length_factor);
  e << YAML::Key << "torso_mass_amplitude" << YAML::Value << sc.uncertainty.torso_mass_amplitude;
  e << YAML::Key << "torso_mass_period_s" << YAML::Value << sc.uncertainty.torso_mass_period_s;
  // Written as the loader reads it (this file must load back to the same scenario).
  e << YAML::Key << "disturbance" << YAML::Value << YAML::BeginSeq;
  for (const auto& d : sc.uncertainty.disturbance)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "amplitude_Nm" << YAML::Value << d.amplitude << YAML::Key
      << "omega_radps" << YAML::Value << d.omega_radps << YAML::Key << "phase_rad" << YAML::Value << d.phase_rad
      << YAML::EndMap;
  e << YAML::EndSeq << YAML::EndMap;
  e << YAML::Key << "reference" << YAML::Value << to_string(sc.reference);
  e << YAML::Key << "gait" << YAML::Value << YAML::BeginMap << YAML::Key << "step_length_m" << YAML::Value
    << sc.phase_gait.step_length_m << YAML::Key << "hip_height_m" << YAML::Value << sc.phase_gait.hip_height_m
    << YAML::Key << "clearance_m" << YAML::Value << sc.phase_gait.clearance_m << YAML::Key << "torso_angle_rad"
    << YAML::Value << sc.phase_gait.torso_angle_rad << YAML::Key << "hip_bob_m" << YAML::Value
    << sc.phase_gait.hip_bob_m << YAML::EndMap;
  const GaitParams& cg = sc.clock_gait;
  e << YAML::Key << "clock_gait" << YAML::Value << YAML::BeginMap << YAML::Key << "step_length_m" << YAML::Value
    << cg.step_length_m << YAML::Key << "period_s" << YAML::Value << cg.period_s << YAML::Key << "hip_height_m"
    << YAML::Value << cg.hip_height_m << YAML::Key << "clearance_m" << YAML::Value << cg.clearance_m << YAML::Key
    << "torso_angle_rad" << YAML::Value << cg.torso_angle_rad << YAML::Key << "pendulum_length_m" << YAML::Value
    << cg.pendulum_length_m << YAML::EndMap;
  e << YAML::Key << "initial" << YAML::Value << YAML::BeginMap << YAML::Key << "phase_rate_per_s" << YAML::Value
    << sc.initial_phase_rate_per_s << YAML::EndMap;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap << YAML::Key << "kind" << YAML::Value
    << to_string(sc.controller.law);
  e << YAML::Key << "ctc" << YAML::Value << YAML::BeginMap << YAML::Key << "kp" << YAML::Value;
  v4(sc.controller.pd.kp);
  e << YAML::Key << "kd" << YAML::Value;
  v4(sc.controller.pd.kd);
  e << YAML::EndMap << YAML::Key << "smc" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "lambda1" << YAML::Value;
  v4(sc.controller.smc.lambda1);
  e << YAML::Key << "lambda2" << YAML::Value;
  v4(sc.controller.smc.lambda2);
  e << YAML::Key << "k" << YAML::Value;
  v4(sc.controller.smc.k);
  e << YAML::Key << "phi" << YAML::Value << sc.controller.smc.phi;
  e << YAML::Key << "lambda_c" << YAML::Value;
  v4(sc.controller.smc.lambda_c);
  e << YAML::Key << "lambda_e" << YAML::Value;
  v4(sc.controller.smc.lambda_e);
  e << YAML::Key << "wnn_seed" << YAML::Value << static_cast<long long>(sc.controller.smc.wnn.seed);
  e << YAML::Key << "wnn_nodes" << YAML::Value << sc.controller.smc.wnn.nodes;
  e << YAML::EndMap << YAML::EndMap;
  const WalkOptions& o = sc.walk;
  e << YAML::Key << "walk" << YAML::Value << YAML::BeginMap << YAML::Key << "steps" << YAML::Value << o.max_steps
    << YAML::Key << "max_time_s" << YAML::Value << o.max_time_s << YAML::Key << "dt_s" << YAML::Value << o.dt_s
    << YAML::Key << "mu" << YAML::Value << o.mu << YAML::Key << "min_hip_height_m" << YAML::Value
    << o.min_hip_height_m << YAML::Key << "knee_min_rad" << YAML::Value << o.knee_min_rad << YAML::Key
    << "scuff_report_m" << YAML::Value << o.scuff_report_m << YAML::Key << "scuff_fall_m" << YAML::Value
    << o.scuff_fall_m << YAML::Key << "max_step_time_s" << YAML::Value << o.max_step_time_s << YAML::Key
    << "event_tol_s" << YAML::Value << o.event_tol_s << YAML::Key
    << "reset_integral_at_impact" << YAML::Value << o.reset_integral_at_impact << YAML::Key
    << "stop_on_invalid_impact" << YAML::Value << o.stop_on_invalid_impact << YAML::Key
    << "stop_on_contact_violation" << YAML::Value << o.stop_on_contact_violation << YAML::Key << "record_every"
    << YAML::Value << o.record_every << YAML::Key << "post_impact_blend_tau" << YAML::Value
    << o.post_impact_blend_tau << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

WalkRig::WalkRig(const WalkScenario& sc)
    : nominal(sc.model),
      plant(sc.model, sc.uncertainty),
      controller(sc.controller),
      phase(sc.phase_gait, sc.model),
      clock(sc.clock_gait, sc.model) {}

WalkSetup WalkRig::setup() const {
  WalkSetup s;
  s.nominal = &nominal;
  s.plant = &plant;
  s.controller = &controller;
  s.phase = &phase;
  s.clock = &clock;
  return s;
}

WalkRun run_walk(const WalkScenario& sc) {
  const WalkRig rig(sc);
  WalkSetup s = rig.setup();
  s.reference = sc.reference;
  WalkRun run;
  initial_state_for_walk(s, sc.initial_phase_rate_per_s, run.q0, run.dq0);
  run.result = simulate_walk(s, run.q0, run.dq0, sc.walk);
  return run;
}

}  // namespace biped
