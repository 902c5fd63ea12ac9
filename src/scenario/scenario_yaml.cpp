// Scenario files (YAML) <-> Scenario; the format is documented key by key in
// docs/SCENARIO.md. Loading never stops at the first problem: every reader
// records "path: message, got value" (the path of the key the user wrote, the
// value as written) and carries on with the default, so a user sees everything
// that is wrong with a file at once.
#include "biped/scenario/scenario_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "biped/io/output.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/schema_yaml.hpp"
#include <yaml-cpp/depthguard.h>

namespace biped::io {

namespace {

using yaml::describe;
using yaml::index;
using yaml::join;
using yaml::MapReader;
using yaml::Problems;
using yaml::Range;
using yaml::written;
namespace limits = yaml::limits;

// Bounds that keep a scenario runnable in memory and time (and the loader
// itself bounded: the gait check samples every millisecond of the period).
constexpr double kMaxSteps = 1e7;  // per controller, all trials together
constexpr double kMaxRecordedSamples = 1e6;
// The hip profile is sinh(w (t - T/2)) / sinh(w T / 2), w = sqrt(g / l): w T / 2
// beyond this overflows a double.
constexpr double kMaxHipProfileExponent = 700.0;
constexpr std::size_t kMaxOverrideSegments = 32;
constexpr std::size_t kMaxListAppend = 64;

const char* const kLinkNames[5] = {"stance_shank", "stance_thigh", "torso", "swing_thigh", "swing_shank"};

}  // namespace

// "invalid gait:\n  gait.x: ..." or "invalid gait: the stance leg ..." -> "gait: ..." lines.
void add_exception_lines(Problems& p, const std::string& what, const std::string& header, const std::string& path) {
  std::istringstream is(what);
  std::string line;
  while (std::getline(is, line)) {
    const auto b = line.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    line = line.substr(b);
    if (line == header + ":") continue;
    if (line.rfind(header + ": ", 0) == 0) line = line.substr(header.size() + 2);
    if (line.rfind(path + ".", 0) == 0 || line.rfind(path + ":", 0) == 0)
      p.add_line(line);
    else
      p.add(path, line);
  }
}

bool read_clock_gait(Problems& p, const YAML::Node& n, const std::string& path, GaitParams& g) {
  const std::size_t before = p.count();
  schema::read_yaml(p, n, path, [&](schema::Visitor& v) { schema::describe(v, g); });
  return p.count() == before;
}

void check_clock_gait(Problems& p, const GaitParams& g, const ModelParams& m, const std::string& path) {
  const double w_half = std::sqrt(m.gravity_mps2 / g.pendulum_length_m) * g.period_s / 2.0;
  if (!(w_half <= kMaxHipProfileExponent)) {
    p.add(path + ".pendulum_length_m",
          fmt::format("too short for {}.period_s = {} and model.gravity_mps2 = {}: sqrt(g / l) * period_s / 2 must "
                      "be <= {} (the hip profile's sinh overflows), got {}",
                      path, g.period_s, m.gravity_mps2, kMaxHipProfileExponent, g.pendulum_length_m));
    return;
  }
  // Whether ClockGait builds, and why not, depends on (g, m) alone: a campaign
  // checks every sample, and its samples mostly share them, so the last answer
  // of this thread is kept (building the gait was 6% of a paper_mc sample).
  struct Last {
    GaitParams g;
    ModelParams m;
    std::optional<std::string> error;  // the exception's text, nullopt when it builds
  };
  // Compared bit for bit (a message may print -0 where 0 == -0): the structs are doubles only, no padding.
  static_assert(sizeof(GaitParams) == 6 * sizeof(double) && sizeof(ModelParams) == 23 * sizeof(double));
  thread_local std::optional<Last> last;
  if (!last || std::memcmp(&last->g, &g, sizeof g) != 0 || std::memcmp(&last->m, &m, sizeof m) != 0) {
    std::optional<std::string> error;
    try {
      ClockGait gait(g, m);
    } catch (const std::exception& e) {
      error = e.what();
    }
    last = Last{g, m, std::move(error)};
  }
  if (last->error) {
    std::string what = *last->error;
    // ClockGait names its keys "gait.": here they are under `path`.
    for (std::size_t at = 0; path != "gait" && (at = what.find("gait.", at)) != std::string::npos; at += path.size())
      what.replace(at, 4, path);
    add_exception_lines(p, what, "invalid gait", path);
  }
}

void check_true_plant(Problems& p, const ModelParams& m, const UncertaintyLaw& law, const std::string& path) {
  try {
    TruePlant plant(m, law);
  } catch (const std::exception& e) {
    add_exception_lines(p, e.what(), "invalid uncertainty law", path);
  }
}

std::optional<ControllerSpec> read_one_controller(yaml::Problems& p, const YAML::Node& c, const std::string& path) {
  return schema::read_controller(p, c, path);
}

namespace {

YAML::Node find_key(const YAML::Node& n, const std::string& key);

// Checks that involve several keys. `gait_ok` / `model_ok`: no problem in those sections.
void cross_checks(Problems& p, const Scenario& sc, const YAML::Node& root, bool gait_ok, bool model_ok) {
  const SimOptions& s = sc.sim;
  // Where each sim key was written (a check on two keys reports on the one the file gave).
  struct {
    std::optional<YAML::Node> dt, duration, lower, upper;
  } keys;
  const YAML::Node sim = find_key(root, "sim"), limits = find_key(sim, "joint_limits");
  auto at = [](const YAML::Node& map, const char* key) {
    const YAML::Node n = find_key(map, key);
    return n.IsDefined() ? std::optional<YAML::Node>(n) : std::nullopt;
  };
  keys.dt = at(sim, "dt_s");
  keys.duration = at(sim, "duration_s");
  keys.lower = at(limits, "lower");
  keys.upper = at(limits, "upper");
  for (int i = 0; i < 5; ++i)
    if (!(s.limits.lower[i] < s.limits.upper[i])) {
      const bool on_upper = keys.upper.has_value() || !keys.lower.has_value();
      const auto k = static_cast<std::size_t>(i);
      p.add(on_upper ? index("sim.joint_limits.upper", k) : index("sim.joint_limits.lower", k),
            on_upper ? fmt::format("must be > lower[{}] = {}, got {}", i, s.limits.lower[i], s.limits.upper[i])
                     : fmt::format("must be < upper[{}] = {}, got {}", i, s.limits.upper[i], s.limits.lower[i]));
    }
  const bool times_ok = std::isfinite(s.dt_s) && s.dt_s > 0 && std::isfinite(s.duration_s) && s.duration_s > 0;
  const double period = sc.gait.period_s;
  if (times_ok && gait_ok && s.duration_s > period) {
    p.add("sim.duration_s",
          fmt::format(
              "must be <= gait.period_s = {} s (the reference covers one step), got {}", period,
              keys.duration && keys.duration->IsScalar() ? written(*keys.duration) : fmt::format("{}", s.duration_s)));
  } else if (times_ok && s.dt_s > s.duration_s) {
    p.add("sim.dt_s", fmt::format("must not exceed duration_s = {}, got {}", s.duration_s,
                                  keys.dt && keys.dt->IsScalar() ? written(*keys.dt) : fmt::format("{}", s.dt_s)));
  } else if (times_ok) {
    const double per_run = s.duration_s / s.dt_s * (s.mode == SimMode::Sampled ? s.substeps : 1);
    const std::string what = s.mode == SimMode::Sampled ? "duration_s / dt_s * substeps" : "duration_s / dt_s";
    if (per_run > kMaxSteps)
      p.add("sim.duration_s", fmt::format("at most {:g} integration steps per run ({}), got duration_s = {} with "
                                          "dt_s = {}",
                                          kMaxSteps, what, s.duration_s, s.dt_s));
    else if (per_run * sc.trials > kMaxSteps)
      p.add("trials", fmt::format("at most {:g} integration steps per controller (trials * {}), got {} trials of {:g} "
                                  "steps",
                                  kMaxSteps, what, sc.trials, std::round(per_run)));
    else if (s.duration_s / s.dt_s / s.record_every > kMaxRecordedSamples)
      p.add("sim.record_every", fmt::format("at most {:g} recorded samples per run (duration_s / dt_s / "
                                            "record_every); raise record_every, got {}",
                                            kMaxRecordedSamples, s.record_every));
  }
  if (gait_ok && model_ok) check_clock_gait(p, sc.gait, sc.model, "gait");
  if (model_ok) check_true_plant(p, sc.model, sc.uncertainty, "uncertainty");
}

// The structs' own checks, after the loader's: anything they find that the
// loader did not is reported too (mapped to the YAML path where the names
// differ), so a rule added to a struct is never silently skipped by the loader.
// ModelParams::problems at the file's paths (link[i] is links[i] there).
std::vector<std::string> model_problems(const ModelParams& model) {
  std::vector<std::string> out = model.problems("model.");
  for (auto& m : out)
    if (m.rfind("model.link[", 0) == 0) m = "model.links[" + m.substr(std::string("model.link[").size());
  return out;
}

void struct_checks(Problems& p, const Scenario& sc) {
  std::vector<std::string> all;
  auto add = [&](const std::vector<std::string>& v) { all.insert(all.end(), v.begin(), v.end()); };
  add(model_problems(sc.model));
  add(sc.uncertainty.problems("uncertainty."));
  add(sc.gait.problems("gait."));
  std::vector<std::string> sim = sc.sim.problems("sim.");
  for (auto& m : sim)
    if (m.rfind("sim.limits[", 0) == 0) m = "sim.joint_limits" + m.substr(std::string("sim.limits").size());
  add(sim);
  for (std::size_t i = 0; i < sc.controllers.size(); ++i) {
    const auto& c = sc.controllers[i];
    add(c.problems(fmt::format("controllers[{}].{}.", i, c.type().params_key)));
  }
  for (const auto& m : all) p.add_line(m);
}

// ---------------------------------------------------------------------------
// Writing.

YAML::Node controller_yaml(const ControllerSpec& c) { return schema::controller_yaml(c); }

void emit(YAML::Emitter& e, const YAML::Node& n) { schema::emit_yaml(e, n); }

// ---------------------------------------------------------------------------
// Overrides.

struct Segment {
  bool is_index = false;
  std::string key;
  std::size_t idx = 0;
};

std::string segments_text(const std::vector<Segment>& segs, std::size_t upto) {
  std::string s;
  for (std::size_t i = 0; i < upto && i < segs.size(); ++i)
    s += segs[i].is_index ? fmt::format("[{}]", segs[i].idx) : (s.empty() ? "" : ".") + segs[i].key;
  return s;
}

// "a.b[2].c" -> segments; empty on a malformed path (message in err).
std::vector<Segment> parse_path(const std::string& path, std::string& err) {
  std::vector<Segment> segs;
  std::size_t i = 0;
  bool expect_key = true;
  while (i < path.size()) {
    if (segs.size() >= kMaxOverrideSegments) {
      err = fmt::format("path has more than {} parts", kMaxOverrideSegments);
      return {};
    }
    if (path[i] == '[') {
      if (segs.empty()) {
        err = "path must start with a key";
        return {};
      }
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) {
        err = fmt::format("malformed index at column {}", i + 1);
        return {};
      }
      const std::string num_text = path.substr(i + 1, close - i - 1);
      std::size_t v = 0;
      const auto r = std::from_chars(num_text.data(), num_text.data() + num_text.size(), v);
      if (r.ec != std::errc() || r.ptr != num_text.data() + num_text.size() || v > 100000) {
        err = fmt::format("index must be a non-negative integer, got '[{}]'", num_text);
        return {};
      }
      segs.push_back({true, "", v});
      i = close + 1;
      expect_key = false;
      continue;
    }
    if (path[i] == '.') {
      if (segs.empty() || expect_key) {
        err = fmt::format("empty key at column {}", i + 1);
        return {};
      }
      ++i;
      expect_key = true;
      continue;
    }
    if (!expect_key) {
      err = fmt::format("expected '.' or '[' at column {}", i + 1);
      return {};
    }
    std::size_t j = i;
    while (j < path.size() && (std::isalnum(static_cast<unsigned char>(path[j])) || path[j] == '_')) ++j;
    if (j == i) {
      err = fmt::format("unexpected character '{}' at column {} (keys are letters, digits and '_')",
                        yaml::quoted(std::string(1, path[i])), i + 1);
      return {};
    }
    segs.push_back({false, path.substr(i, j - i), 0});
    i = j;
    expect_key = false;
  }
  if (segs.empty() || expect_key) {
    err = "path is empty or ends with '.'";
    return {};
  }
  return segs;
}

// A default that can stand in for a missing node (not null, not undefined).
bool usable(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

YAML::Node child_of_default(const YAML::Node& def, const Segment& s) {
  if (!usable(def)) return YAML::Node();
  if (s.is_index) {
    if (def.IsSequence() && s.idx < def.size()) return def[s.idx];
    return YAML::Node();
  }
  if (def.IsMap()) {
    for (auto it = def.begin(); it != def.end(); ++it)
      if (it->first.Scalar() == s.key) return it->second;
  }
  return YAML::Node();
}

YAML::Node default_controller_yaml(const YAML::Node& elem, const YAML::Node& fallback) {
  if (elem.IsMap()) {
    for (auto it = elem.begin(); it != elem.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == "kind" && it->second.IsScalar() &&
          find_controller_type(it->second.Scalar()))
        return controller_yaml(ControllerSpec::of_kind(it->second.Scalar()));
  }
  return fallback;
}

// The value of `key` in map `n` (undefined when absent), without creating it.
YAML::Node find_key(const YAML::Node& n, const std::string& key) {
  if (n.IsMap())
    for (auto it = n.begin(); it != n.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return YAML::Node(YAML::NodeType::Undefined);
}

// `model.links.torso...`: a link named in a path reaches the links however the
// file wrote them; unless the file has them as a map by name, the name becomes
// its index (the defaults, and lists, are in chain order).
void links_by_index(const YAML::Node& root, std::vector<Segment>& segs) {
  if (segs.size() < 3 || segs[0].is_index || segs[0].key != "model" || segs[1].is_index || segs[1].key != "links" ||
      segs[2].is_index)
    return;
  const auto name = std::find(std::begin(kLinkNames), std::end(kLinkNames), segs[2].key);
  if (name == std::end(kLinkNames)) return;
  if (find_key(find_key(root, "model"), "links").IsMap()) return;
  segs[2] = {true, "", static_cast<std::size_t>(name - std::begin(kLinkNames))};
}

}  // namespace

// ---------------------------------------------------------------------------

Scenario scenario_from_yaml(const YAML::Node& root, const std::string& source) {
  Problems p;
  Scenario sc = Scenario::paper();
  sc.description.clear();
  std::map<std::string, std::size_t> in_section;
  schema::read_yaml(
      p, root, "", [&](schema::Visitor& v) { schema::describe(v, sc); }, nullptr, {}, &in_section);
  if (!root.IsMap()) p.raise(source);
  const bool gait_ok = in_section["gait"] == 0;
  const bool model_ok =
      in_section["model"] == 0 && in_section["uncertainty"] == 0;  // the model and the true robot's law
  cross_checks(p, sc, root, gait_ok, model_ok);
  if (p.empty()) struct_checks(p, sc);
  p.throw_if_any(source);
  return sc;
}

void check_scenario(const Scenario& sc, const YAML::Node& root, const std::string& source) {
  Problems p;
  cross_checks(p, sc, root, true, true);
  if (p.empty()) struct_checks(p, sc);
  p.throw_if_any(source);
}

Scenario load_scenario_file(const std::filesystem::path& path) { return load_scenario_file(path, {}); }

Scenario load_scenario_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const std::string source = display_path(path);
  YAML::Node root = load_yaml_file(path);
  apply_each_override(root, overrides, source, [](YAML::Node& r, const std::string& o) { apply_override(r, o); });
  // A file without a name is named after the file (so its outputs do not land in out/paper).
  const bool has_name = find_key(root, "name").IsDefined();
  Scenario sc = scenario_from_yaml(root, source);
  if (!has_name) {
    sc.name = name_from_file(path);
  }
  return sc;
}

YAML::Node controller_to_yaml(const ControllerSpec& c) { return controller_yaml(c); }

void emit_yaml(YAML::Emitter& e, const YAML::Node& n) { emit(e, n); }

std::string name_from_file(const std::filesystem::path& path) {
  const std::string stem = path.stem().string();
  return yaml::valid_name(stem) ? stem : "scenario";
}

void apply_each_override(YAML::Node& root, const std::vector<std::string>& overrides, const std::string& source,
                         const std::function<void(YAML::Node&, const std::string&)>& apply_one) {
  Problems p;
  for (const auto& o : overrides) {
    try {
      apply_one(root, o);
    } catch (const ScenarioError& e) {
      for (const auto& line : e.problems()) p.add_line(line);
    }
  }
  p.throw_if_any(source);
}

void apply_override(YAML::Node& root, const std::string& assignment) {
  apply_override(root, assignment, scenario_to_yaml(Scenario::paper()));
}

void apply_override(YAML::Node& root, const std::string& assignment, const YAML::Node& defaults) {
  const std::string src = "--set";
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ScenarioError(src, {fmt::format("{}: must be path=value (e.g. sim.dt_s=0.0005)", yaml::quoted(assignment))});
  const std::string path_text = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  std::string err;
  auto segs = parse_path(path_text, err);
  if (segs.empty()) throw ScenarioError(src, {fmt::format("{}: bad path: {}", yaml::quoted(path_text), err)});
  const std::string where = segments_text(segs, segs.size());
  if (value_text.find_first_not_of(" \t") == std::string::npos)
    throw ScenarioError(src, {where + ": missing value after '='"});
  if (const std::string bad = control_character_problem(value_text, where + ": value"); !bad.empty())
    throw ScenarioError(src, {bad});
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::DeepRecursion&) {
    throw ScenarioError(src, {fmt::format("{}: value {}: nested more than {} levels deep", where,
                                          yaml::quoted(value_text), kMaxYamlDepth)});
  } catch (const YAML::Exception& e) {
    throw ScenarioError(src,
                        {fmt::format("{}: value {} is not valid YAML: {}", where, yaml::quoted(value_text), e.msg)});
  }
  if (const std::string b = yaml_bound_problem(value); !b.empty())
    throw ScenarioError(src, {fmt::format("{}: value {}: {}", where, yaml::quoted(value_text), b)});
  if (!value || value.IsNull()) throw ScenarioError(src, {where + ": missing value (got null)"});
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ScenarioError(src, {where + ": the scenario's top level is not a map"});
  links_by_index(root, segs);

  // Walk (creating maps as needed) with the defaults alongside, so an index into a
  // list the file left out (the paper's controllers, a 4-gain vector given as one
  // number) starts from what the loader would have used.
  const Scenario paper = Scenario::paper();
  YAML::Node def;
  def.reset(defaults);
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& s = segs[i];
    const bool last = i + 1 == segs.size();
    const std::string here = segments_text(segs, i + 1);
    YAML::Node next_def = child_of_default(def, s);
    if (i == 1 && segs[0].key == "controllers" && s.is_index)
      next_def = default_controller_yaml(cur.IsSequence() && s.idx < cur.size() ? cur[s.idx] : YAML::Node(), next_def);
    if (s.is_index) {
      double ignored = 0.0;
      const bool def_is_list = usable(def) && def.IsSequence();
      const bool def_is_vec4_number =
          usable(def) && def.IsScalar() && def.Tag() != "!" && yaml::parse_number(def.Scalar(), ignored);
      if (cur.IsScalar() && (def_is_list || def_is_vec4_number)) {
        // One number standing for all entries (a vec4 written as one number): expand it first.
        const YAML::Node one = YAML::Clone(cur);
        YAML::Node seq(YAML::NodeType::Sequence);
        const std::size_t n = def_is_list ? def.size() : 4;
        for (std::size_t k = 0; k < n; ++k) seq.push_back(YAML::Clone(one));
        seq.SetStyle(YAML::EmitterStyle::Flow);
        cur = seq;
      }
      if (!cur.IsSequence())
        throw ScenarioError(
            src, {fmt::format("{}: cannot index {}, it is {}", here, segments_text(segs, i), describe(cur))});
      if (s.idx > cur.size() || (s.idx == cur.size() && cur.size() >= kMaxListAppend))
        throw ScenarioError(src, {fmt::format("{}: index out of range (the list has {} item{}; use [{}] to append)",
                                              here, cur.size(), cur.size() == 1 ? "" : "s", cur.size())});
      if (s.idx == cur.size()) cur.push_back(YAML::Node(YAML::NodeType::Null));
      if (last) {
        cur[s.idx] = value;
        return;
      }
      YAML::Node child;
      child.reset(cur[s.idx]);
      if (!child || child.IsNull()) {
        cur[s.idx] = usable(next_def)
                         ? YAML::Clone(next_def)
                         : YAML::Node(segs[i + 1].is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
        child.reset(cur[s.idx]);
      }
      cur.reset(child);
    } else {
      if (cur.IsScalar() && i == 1 && segs[0].key == "uncertainty" &&
          (cur.Scalar() == "none" || cur.Scalar() == "paper")) {
        // `uncertainty: none` then a single field: start from that law, written out.
        Scenario base = paper;
        if (cur.Scalar() == "none") base.uncertainty = UncertaintyLaw::none();
        cur = YAML::Clone(scenario_to_yaml(base)["uncertainty"]);
      }
      const auto& presets = ModelParams::preset_names();
      if (cur.IsScalar() && i == 1 && segs[0].key == "model" &&
          std::find(presets.begin(), presets.end(), cur.Scalar()) != presets.end()) {
        // `model: rabbit` then a single field: start from that robot, written out.
        Scenario base = paper;
        base.model = ModelParams::preset(cur.Scalar());
        cur = YAML::Clone(scenario_to_yaml(base)["model"]);
      }
      if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);
      if (!cur.IsMap())
        throw ScenarioError(src, {fmt::format("{}: cannot set key '{}', {} is {}", here, s.key, segments_text(segs, i),
                                              describe(cur))});
      YAML::Node found;
      bool have = false;
      for (auto it = cur.begin(); it != cur.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == s.key) {
          found.reset(it->second);
          have = true;
        }
      if (last) {
        cur[s.key] = value;
        return;
      }
      if (!have || !found || found.IsNull()) {
        const bool next_is_index = segs[i + 1].is_index;
        cur[s.key] = usable(next_def) ? YAML::Clone(next_def)
                                      : YAML::Node(next_is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map);
        found.reset(cur[s.key]);
      }
      cur.reset(found);
    }
    def.reset(next_def);
  }
}

ModelParams model_from_yaml(const YAML::Node& model, const std::vector<std::string>& overrides,
                            const std::string& source) {
  YAML::Node root(YAML::NodeType::Map);
  if (model && !model.IsNull()) root["model"] = YAML::Clone(model);
  Problems p;
  for (const auto& o : overrides) {
    const std::string path = o.substr(0, o.find('='));
    if (path != "model" && path.rfind("model.", 0) != 0) {
      p.add_line(
          fmt::format("{}: not a model key (only model.* keys set the robot here, e.g. "
                      "model.rotor.gear_ratio=50)",
                      yaml::quoted(path)));
      continue;
    }
    try {
      apply_override(root, o);
    } catch (const ScenarioError& e) {
      for (const auto& line : e.problems()) p.add_line(line);
    }
  }
  auto raise_if_any = [&] {  // "SOURCE: invalid model (N problems): ..."
    if (!p.empty()) throw ScenarioError(source, p.list(), p.omitted(), "model");
  };
  raise_if_any();
  // The scenario's own `model` key (its shorthand and checks), on its own.
  ModelParams out = ModelParams::paper();
  schema::read_yaml(p, root, "", [&](schema::Visitor& v) {
    v.section(
        {"model", "", ""}, [&](schema::Visitor& m) { schema::describe(m, out); }, "base");
  });
  if (p.empty())
    for (const auto& line : model_problems(out)) p.add_line(line);
  raise_if_any();
  return out;
}

YAML::Node scenario_to_yaml(const Scenario& sc) {
  Scenario copy = sc;
  return schema::write_yaml([&](schema::Visitor& v) { schema::describe(v, copy); });
}

std::string scenario_to_yaml_text(const Scenario& sc) {
  YAML::Emitter e;
  e.SetIndent(2);
  emit(e, scenario_to_yaml(sc));
  return "# Resolved scenario: every key, defaults included (docs/SCENARIO.md).\n"
         "# `biped run` on this file reproduces the run exactly.\n" +
         std::string(e.c_str()) + "\n";
}

}  // namespace biped::io
