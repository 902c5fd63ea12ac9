#include "biped/tune/tune_spec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <regex>

#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"
#include "biped/scenario/walk_scenario.hpp"

namespace biped::tune {

namespace {
using io::yaml::MapReader;
using io::yaml::Problems;

constexpr std::uint64_t kMaxRobots = 100000;
constexpr std::uint64_t kMaxBudget = 10000000;
constexpr std::uint64_t kMaxPopulation = 10000;

const std::vector<std::string> kAlgorithms = {"pso", "cmaes", "sade", "nsga2"};
const std::vector<std::string> kStatistics = {"mean", "p50", "p95", "max"};

bool metric_known(const std::string& name) {
  for (const auto& m : metrics())
    if (m.name == name) return true;
  return false;
}
bool per_joint(const std::string& name) {
  return name == "max_abs_error" || name == "rms_error" || name == "final_abs_error" || name == "max_abs_torque" ||
         name == "chattering";
}
std::vector<std::string> metric_names() {
  std::vector<std::string> v;
  for (const auto& m : metrics()) v.push_back(m.name);
  return v;
}

// "p95(max_abs_error)", "mean(chattering)", "max(max_abs_error[2])".
void read_objective(Problems& p, const YAML::Node& n, const std::string& path, std::vector<Objective>& out) {
  std::string text;
  if (!io::yaml::read_string(p, n, path, text)) return;
  static const std::regex form(R"(^\s*([A-Za-z0-9]+)\s*\(\s*([A-Za-z0-9_]+)(?:\[([0-3])\])?\s*\)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) {
    p.add(path,
          "must be STATISTIC(METRIC) or STATISTIC(METRIC[j]), e.g. p95(max_abs_error), got " + io::yaml::quoted(text));
    return;
  }
  Objective o;
  const std::string stat = m[1], metric = m[2];
  if (stat == "mean")
    o.statistic = Statistic::Mean;
  else if (stat == "p50")
    o.statistic = Statistic::P50;
  else if (stat == "p95")
    o.statistic = Statistic::P95;
  else if (stat == "max")
    o.statistic = Statistic::Max;
  else {
    p.add(path, fmt::format("unknown statistic '{}'{} (expected {})", stat, io::yaml::suggestion(stat, kStatistics),
                            io::yaml::list_of(kStatistics)));
    return;
  }
  if (!metric_known(metric)) {
    p.add(path, fmt::format("unknown metric '{}'{} (expected {})", metric, io::yaml::suggestion(metric, metric_names()),
                            io::yaml::list_of(metric_names())));
    return;
  }
  o.metric = metric;
  if (m[3].matched) {
    if (!per_joint(metric)) {
      p.add(path, fmt::format("'{}' is one number per run, not per joint: drop the [j]", metric));
      return;
    }
    o.joint = std::stoi(m[3]);
  }
  out.push_back(o);
}

// The number at `key` inside a controller's resolved entry ("smc.k[2]",
// "smc.lambda1"); a per-joint list without [j] must hold one value.
bool initial_value(const YAML::Node& entry, const std::string& key, double& out, std::string& why) {
  static const std::regex item(R"(^(.*)\[([0-9]+)\]$)");
  std::smatch m;
  std::string base = key;
  int index = -1;
  if (std::regex_match(key, m, item)) {
    base = m[1];
    const std::string digits = m[2];
    if (digits.size() > 6) {  // no list of the schema is that long (and stoi would overflow)
      why = fmt::format("index {} out of range", digits);
      return false;
    }
    index = std::stoi(digits);
  }
  YAML::Node n = YAML::Clone(entry);
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = base.find('.', start);
    const std::string part = base.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!n.IsMap() || !n[part]) {
      why = "not a number key of the controller's parameters";
      return false;
    }
    n = n[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (n.IsSequence()) {
    if (index < 0) {
      for (std::size_t i = 1; i < n.size(); ++i)
        if (n[i].as<double>() != n[0].as<double>()) {
          why = fmt::format("differs per joint in the file: tune one joint at a time ({}[0] .. {}[{}])", base, base,
                            n.size() - 1);
          return false;
        }
      index = 0;
    }
    if (static_cast<std::size_t>(index) >= n.size()) {
      why = fmt::format("index {} out of range: the list has {} items", index, n.size());
      return false;
    }
    n = n[static_cast<std::size_t>(index)];
  } else if (index >= 0 && !n.IsScalar()) {
    why = "not a list: drop the [j]";
    return false;
  }  // a per-joint list written as one number for all joints: its joint j is that number
  if (!n.IsScalar() || !io::yaml::parse_number(n.Scalar(), out)) {
    why = "not a number key of the controller's parameters";
    return false;
  }
  return true;
}

void read_parameter(Problems& p, const std::string& key, const YAML::Node& n, const std::string& path,
                    const YAML::Node& entry, const Scenario& base, std::vector<Parameter>& out) {
  MapReader r(p, n, path, {"min", "max", "scale"});
  if (!r.ok()) return;
  Parameter par;
  par.key = key;
  bool ok = true;
  for (const char* k : {"min", "max"}) {
    const auto v = r.get(k);
    if (!v) {
      p.add(r.sub(k), "required");
      ok = false;
    } else {
      ok =
          io::yaml::read_number(p, *v, r.sub(k), io::yaml::finite(), std::string(k) == "min" ? par.min : par.max) && ok;
    }
  }
  if (const auto s = r.get("scale")) {
    std::string text;
    if (io::yaml::read_string(p, *s, r.sub("scale"), text)) {
      if (text == "log")
        par.scale = Scale::Log;
      else if (text != "linear") {
        p.add(r.sub("scale"), "must be linear or log, got " + io::yaml::quoted(text));
        ok = false;
      }
    }
  }
  r.finish();
  if (!ok) return;
  if (!(par.min < par.max)) {
    p.add(path, fmt::format("min must be < max, got min {} and max {}", par.min, par.max));
    return;
  }
  if (par.scale == Scale::Log && !(par.min > 0)) {
    p.add(r.sub("min"), fmt::format("must be > 0 for scale log, got {}", par.min));
    return;
  }
  std::string why;
  if (!initial_value(entry, key, par.initial, why)) {
    p.add(path, why);
    return;
  }
  if (par.initial < par.min || par.initial > par.max) {
    p.add(path, fmt::format("the file's value {} lies outside [min, max] = [{}, {}]: the search starts from it",
                            par.initial, par.min, par.max));
    return;
  }
  // Both ends must be values the controller accepts (the schema's own ranges). A
  // count is searched as a real number and rounded: its bounds must be counts.
  for (const double v : {par.min, par.max}) {
    Scenario sc = base;
    const std::string problem = schema::set_number([&](schema::Visitor& vis) { schema::describe(vis, sc); },
                                                   "controllers[0]." + key, v, &par.integer);
    if (par.integer && v != std::round(v)) {
      p.add(path, fmt::format("{} is an integer: min and max must be integers, got min {} and max {}", key, par.min,
                              par.max));
      return;
    }
    if (!problem.empty()) {
      p.add(path, problem);
      return;
    }
  }
  out.push_back(par);
}

void read_constraints(Problems& p, const YAML::Node& n, const std::string& path, Constraints& c) {
  MapReader r(p, n, path, {"contact_valid", "max_torque_Nm"});
  if (!r.ok()) return;
  if (const auto v = r.get("contact_valid")) io::yaml::read_bool(p, *v, r.sub("contact_valid"), c.contact_valid);
  if (const auto v = r.get("max_torque_Nm"))
    io::yaml::read_number(p, *v, r.sub("max_torque_Nm"), io::yaml::above(0.0), c.max_torque_Nm);
  r.finish();
}

void read_count(Problems& p, const MapReader& r, const char* key, std::uint64_t lo, std::uint64_t hi,
                std::uint64_t& out) {
  const auto v = r.get(key);
  if (!v) return;
  std::uint64_t x = 0;
  if (!io::yaml::read_u64(p, *v, r.sub(key), x)) return;
  if (x < lo || x > hi) {
    p.add(r.sub(key), fmt::format("must lie in {}..{}, got {}", lo, hi, x));
    return;
  }
  out = x;
}

}  // namespace

const char* to_string(Scale s) { return s == Scale::Log ? "log" : "linear"; }
const char* to_string(Statistic s) {
  switch (s) {
    case Statistic::Mean: return "mean";
    case Statistic::P50: return "p50";
    case Statistic::P95: return "p95";
    case Statistic::Max: return "max";
  }
  return "?";
}
const char* to_string(Algorithm a) { return kAlgorithms[static_cast<std::size_t>(a)].c_str(); }
bool multi_objective(Algorithm a) { return a == Algorithm::Nsga2; }

std::string Objective::text() const {
  return joint < 0 ? fmt::format("{}({})", to_string(statistic), metric)
                   : fmt::format("{}({}[{}])", to_string(statistic), metric, joint);
}

const std::vector<MetricInfo>& metrics() {
  static const std::vector<MetricInfo> m = {
      {"max_abs_error", "rad", "max |q_j - q_d,j| over the run (worst joint, or joint j)"},
      {"rms_error", "rad", "RMS tracking error over the run"},
      {"final_abs_error", "rad", "|e_j| at the end of the run"},
      {"max_abs_torque", "N m", "peak |u_j|"},
      {"chattering", "N m", "RMS change of u_j between integration steps"},
      {"ise", "rad^2 s", "integral of sum_j e_j^2"},
      {"itae", "rad s^2", "integral of t sum_j |e_j|"},
      {"energy_J", "J", "actuators' mechanical work, integral of sum_j |u_j dq_j|"},
      {"ankle_drift", "rad", "max |q0 - q0_d|, the unactuated ankle"},
      {"max_friction_ratio", "", "max |F_x| / F_y at the stance foot"},
  };
  return m;
}

std::uint64_t default_population(Algorithm a, std::size_t parameters) {
  switch (a) {
    case Algorithm::Cmaes:  // Hansen's default lambda = 4 + 3 ln n, at least 8
      return std::max<std::uint64_t>(8, 4 + static_cast<std::uint64_t>(3 * std::log(static_cast<double>(parameters))));
    case Algorithm::Nsga2: return 20;  // a multiple of 4 (its tournament pairs)
    case Algorithm::Sade:
    case Algorithm::Pso: return 16;
  }
  return 16;
}
std::uint64_t population_of(const TuneSpec& s) {
  return s.population ? s.population : default_population(s.algorithm, s.parameters.size());
}

std::string budget_problem(const TuneSpec& s, std::uint64_t budget, const std::string& option) {
  const std::uint64_t pop = population_of(s);
  if (budget >= 2 * pop) return "";
  return fmt::format("{}: must be at least 2 x population = {} (the first population and one generation), got {}",
                     option, 2 * pop, budget);
}

bool is_tune_file(const YAML::Node& root) { return root.IsMap() && root["tune"].IsDefined(); }

std::string tune_schema_markdown() {
  std::vector<std::string> metric_list;
  for (const auto& m : metrics()) metric_list.push_back(m.name);
  const TuneSpec d;
  const std::vector<schema::KeyDoc> keys = {
      {"controller", "name", "", "(required)", "one of controllers:", "the controller whose gains are searched"},
      {"robots", "integer", "", std::to_string(d.robots), fmt::format("1..{}", kMaxRobots),
       "campaign samples 0..robots-1 every candidate runs on (common random numbers)"},
      {"algorithm", "choice", "", fmt::format("`{}`", to_string(d.algorithm)), io::yaml::list_of(kAlgorithms),
       "pagmo2's PSO, CMA-ES, self-adaptive DE, or NSGA-II for 2-3 objectives"},
      {"budget", "integer", "", std::to_string(d.budget), fmt::format("2 x population..{}", kMaxBudget),
       "evaluations, the file's gains included"},
      {"seed", "integer", "", std::to_string(d.seed), "0..2^64-1",
       "the optimiser's seed (the robots' is campaign.seed)"},
      {"population", "integer", "", "pso, sade 16; cmaes max(8, 4 + 3 ln n); nsga2 20",
       fmt::format("4..{}; cmaes >= 5, sade >= 7, nsga2 >= 8 and a multiple of 4", kMaxPopulation),
       "candidates per generation"},
      {"parameters", "map KEY: {min, max, scale}", "the key's", "(required)",
       "min < max, both values the controller accepts; scale linear or log (min > 0); an integer key's bounds integers",
       "the gains searched: KEY is a path in the controller's entry (smc.k for every joint, smc.k[2] for one, "
       "smc.wnn.nodes, searched as an integer); the file's value is the first candidate"},
      {"objectives", "list of 1..3 strings", "", "[p95(max_abs_error)]",
       "STATISTIC(METRIC) or STATISTIC(METRIC[j]); statistic mean, p50, p95, max; metric " +
           io::yaml::list_of(metric_list),
       "the cost over the robots; several need nsga2"},
      {"constraints.contact_valid", "bool", "", d.constraints.contact_valid ? "true" : "false", "",
       "every robot's stance contact valid throughout"},
      {"constraints.max_torque_Nm", "number", "N m", "inf", "> 0", "every robot's peak |u_j| at most this"},
  };
  return schema::key_table("`tune`",
                           "A tune file is a single-step campaign file (without campaign.runs) with this "
                           "section; docs/TUNING.md.",
                           keys);
}

TuneProblem tune_problem_from_yaml(const YAML::Node& root, const std::string& source) {
  if (!is_tune_file(root)) throw io::ScenarioError(source, {"tune: required (docs/TUNING.md)"}, 0, "tune file");
  Problems p;
  TuneProblem tp;
  tp.source = source;
  YAML::Node tree = YAML::Clone(root);
  const YAML::Node t = tree["tune"];
  tree.remove("tune");
  MapReader r(
      p, t, "tune",
      {"controller", "robots", "algorithm", "budget", "seed", "population", "parameters", "objectives", "constraints"});
  if (!r.ok()) p.raise(source);
  TuneSpec& s = tp.spec;
  if (const auto v = r.get("controller"))
    io::yaml::read_string(p, *v, r.sub("controller"), s.controller);
  else
    p.add(r.sub("controller"), "required: the name of one of controllers:");
  read_count(p, r, "robots", 1, kMaxRobots, s.robots);
  read_count(p, r, "budget", 1, kMaxBudget, s.budget);
  read_count(p, r, "population", 4, kMaxPopulation, s.population);
  if (const auto v = r.get("seed")) io::yaml::read_u64(p, *v, r.sub("seed"), s.seed);
  if (const auto v = r.get("algorithm")) {
    std::string a;
    if (io::yaml::read_string(p, *v, r.sub("algorithm"), a)) {
      const auto it = std::find(kAlgorithms.begin(), kAlgorithms.end(), a);
      if (it == kAlgorithms.end())
        p.add(r.sub("algorithm"), fmt::format("unknown algorithm '{}'{} (expected {})", a,
                                              io::yaml::suggestion(a, kAlgorithms), io::yaml::list_of(kAlgorithms)));
      else
        s.algorithm = static_cast<Algorithm>(it - kAlgorithms.begin());
    }
  }
  if (const auto v = r.get("objectives")) {
    if (!v->IsSequence() || v->size() == 0)
      p.add(r.sub("objectives"), "must be a non-empty list like [p95(max_abs_error)], got " + io::yaml::describe(*v));
    else
      for (std::size_t i = 0; i < v->size(); ++i)
        read_objective(p, (*v)[i], io::yaml::index(r.sub("objectives"), i), s.objectives);
  } else {
    s.objectives.push_back(Objective{});
  }
  if (const auto v = r.get("constraints")) read_constraints(p, *v, r.sub("constraints"), s.constraints);
  r.finish();

  // The campaign without tune: (every problem of the scenario itself is its loader's).
  if (!tree["campaign"]) tree["campaign"] = YAML::Load("{runs: 1, seed: 1}");
  campaign::Campaign all;
  try {
    all = campaign::campaign_from_yaml(tree, source);
  } catch (const std::invalid_argument& e) {
    p.add_line(e.what());
    p.raise(source);
  }
  if (all.walking) p.add("tune", "tuning a walking campaign is not supported yet: tune a single-step campaign");
  const auto it = std::find(all.controllers.begin(), all.controllers.end(), s.controller);
  if (!s.controller.empty() && it == all.controllers.end())
    p.add(r.sub("controller"),
          fmt::format("no controller named '{}'{} (controllers: {})", s.controller,
                      io::yaml::suggestion(s.controller, all.controllers), io::yaml::list_of(all.controllers)));
  if (!p.empty()) p.raise(source);
  const std::size_t ci = static_cast<std::size_t>(it - all.controllers.begin());
  if (s.robots > 1 && all.dists.empty())
    p.add(r.sub("robots"),
          fmt::format("the file has no distributions, so every robot is the same: use robots: 1, got {}", s.robots));
  for (const auto& d : all.dists)
    if (d.path.rfind(fmt::format("controllers[{}].", ci), 0) == 0)
      p.add(d.path, "a tuned controller's parameter cannot also be drawn: tune it or randomise it, not both");

  // Only the tuned controller runs; the robots are the campaign's samples 0..robots-1.
  YAML::Node only = YAML::Node(YAML::NodeType::Sequence);
  only.push_back(tree["controllers"][ci]);
  tree["controllers"] = only;
  tree["campaign"]["runs"] = s.robots;
  tp.campaign = campaign::campaign_from_yaml(tree, source);
  tp.tree = tree;

  const YAML::Node entry = io::controller_to_yaml(tp.campaign.base.controllers.front());
  if (const auto v = r.get("parameters")) {
    if (!v->IsMap() || v->size() == 0) {
      p.add(r.sub("parameters"), "must be a non-empty map KEY: {min, max, scale}, got " + io::yaml::describe(*v));
    } else {
      std::vector<std::string> seen;
      for (auto kv = v->begin(); kv != v->end(); ++kv) {
        const std::string key = kv->first.IsScalar() ? kv->first.Scalar() : io::yaml::describe(kv->first);
        const std::string path = r.sub("parameters") + "." + key;
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
          p.add(path, "duplicate key");
          continue;
        }
        seen.push_back(key);
        read_parameter(p, key, kv->second, path, entry, tp.campaign.base, s.parameters);
      }
    }
  } else {
    p.add(r.sub("parameters"), "required: the gains to search, e.g. {smc.k: {min: 10, max: 1000, scale: log}}");
  }
  if (s.objectives.size() > 1 && !multi_objective(s.algorithm))
    p.add(r.sub("objectives"), fmt::format("{} objectives need algorithm nsga2; {} minimises one", s.objectives.size(),
                                           to_string(s.algorithm)));
  if (s.objectives.size() > 3) p.add(r.sub("objectives"), "at most 3 objectives");
  if (multi_objective(s.algorithm) && s.objectives.size() < 2)
    p.add(r.sub("objectives"),
          "nsga2 finds the Pareto front of 2 or 3 objectives; with one objective use pso, cmaes or sade");
  // pagmo2's own preconditions on the population (checked in its evolve(), after the first population has run).
  const std::uint64_t pop = population_of(s);
  const std::uint64_t least = s.algorithm == Algorithm::Sade    ? 7
                              : s.algorithm == Algorithm::Cmaes ? 5
                              : s.algorithm == Algorithm::Nsga2 ? 8
                                                                : 4;
  if (pop < least)
    p.add(r.sub("population"),
          fmt::format("{} needs a population of at least {}, got {}", to_string(s.algorithm), least, pop));
  else if (multi_objective(s.algorithm) && pop % 4 != 0)
    p.add(r.sub("population"), fmt::format("must be a multiple of 4 for nsga2, got {}", pop));
  p.throw_if_any(source);
  if (const std::string why = budget_problem(s, s.budget, r.sub("budget")); !why.empty()) p.add_line(why);
  // Every robot's draw, not only sample 0's: an invalid robot would make every candidate infeasible.
  for (std::uint64_t k = 1; k < s.robots && p.count() < 10; ++k) {
    try {
      (void)campaign::sample_scenario(tp.campaign, k);
    } catch (const io::ScenarioError& e) {
      for (const auto& line : e.problems())
        p.add(fmt::format("tune.robots: robot {} (campaign sample {})", k, k), line);
    } catch (const std::invalid_argument& e) {
      p.add(fmt::format("tune.robots: robot {} (campaign sample {})", k, k), e.what());
    }
  }
  p.throw_if_any(source);
  return tp;
}

TuneProblem load_tune_file(const std::filesystem::path& path, const TuneOverrides& o) {
  YAML::Node root = io::load_yaml_file(path);
  if (root.IsMap() && !root["name"]) root["name"] = io::name_from_file(path);
  apply_overrides(root, o.sets, io::display_path(path));
  if (is_tune_file(root) && root["tune"].IsMap()) {
    if (!o.algorithm.empty()) root["tune"]["algorithm"] = o.algorithm;
    if (!o.objectives.empty()) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const auto& obj : o.objectives) list.push_back(obj);
      root["tune"]["objectives"] = list;
    }
  }
  TuneProblem p = tune_problem_from_yaml(root, io::display_path(path));
  p.overrides = o.sets;
  return p;
}

}  // namespace biped::tune
