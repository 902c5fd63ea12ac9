#pragma once
// What `biped tune` optimises (docs/TUNING.md): a campaign file (a scenario
// with distributions, campaign: {seed}) plus a `tune:` section naming one of
// its controllers, the parameters to search with their bounds and scale, the
// objective(s) as a statistic over the uncertain robots, the constraints every
// robot must meet, the robots per evaluation and the algorithm.
//
// Common random numbers: robot k of every evaluation is campaign sample k
// (seeded from (campaign.seed, k) alone, campaign/campaign.hpp), so every
// candidate gain set meets exactly the same robots and the same disturbances;
// the difference between two candidates' costs is the gains', not the draws'.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/campaign/campaign.hpp"

namespace biped::tune {

enum class Scale { Linear, Log };
const char* to_string(Scale s);

// One searched number: `key` is its path inside the controller's entry
// ("smc.lambda1", "smc.k" for all four joints, "smc.k[2]" for joint 3),
// set through the schema exactly as `--set controllers[i].KEY=v` would.
struct Parameter {
  std::string key;
  double min = 0.0, max = 0.0;
  Scale scale = Scale::Linear;
  double initial = 0.0;  // the file's value (the first candidate evaluated)
  bool integer = false;  // a count (smc.wnn.nodes): the search's values are rounded to integers
};

// Per-robot measures an objective can use, from the run's RunMetrics (worst
// joint unless a joint is named: "max_abs_error[2]" is joint 3).
struct MetricInfo {
  std::string name, unit, doc;
};
const std::vector<MetricInfo>& metrics();

enum class Statistic { Mean, P50, P95, Max };
const char* to_string(Statistic s);

// "p95(max_abs_error)": the statistic over the robots of a per-robot metric.
struct Objective {
  Statistic statistic = Statistic::P95;
  std::string metric = "max_abs_error";
  int joint = -1;  // 0..3 for "metric[j]", -1: the worst joint (or the metric's own aggregate)
  std::string text() const;
};

// What every robot's run must satisfy for a candidate to be feasible.
struct Constraints {
  bool contact_valid = true;  // the stance foot's contact rule held throughout (sim/contact.hpp)
  double max_torque_Nm = std::numeric_limits<double>::infinity();  // peak |u_j| of every joint
};

enum class Algorithm { Pso, Cmaes, Sade, Nsga2 };
const char* to_string(Algorithm a);
bool multi_objective(Algorithm a);

struct TuneSpec {
  std::string controller;     // the name in controllers:
  std::uint64_t robots = 16;  // campaign samples 0..robots-1 per evaluation
  Algorithm algorithm = Algorithm::Pso;
  std::uint64_t budget = 200;    // evaluations, the file's gains included
  std::uint64_t seed = 1;        // the optimiser's seed (the robots' is campaign.seed)
  std::uint64_t population = 0;  // 0: the algorithm's default (default_population)
  std::vector<Parameter> parameters;
  std::vector<Objective> objectives;
  Constraints constraints;
};
std::uint64_t default_population(Algorithm a, std::size_t parameters);
std::uint64_t population_of(const TuneSpec& s);
// Empty when `budget` evaluations can run the spec's search (at least the first
// population and one generation), else the problem, worded for `option`
// ("--budget" or "tune.budget").
std::string budget_problem(const TuneSpec& s, std::uint64_t budget, const std::string& option);

struct TuneProblem {
  std::string source;  // the file, for messages
  TuneSpec spec;
  YAML::Node tree;                     // the file without tune:, only the tuned controller under controllers:
  campaign::Campaign campaign;         // that tree as a campaign (sample k = robot k)
  std::vector<std::string> overrides;  // --set applied to the file (summary.json's tune.overrides)
};

// Reads a tune file. Throws io::ScenarioError listing every problem with its
// path ("tune.parameters.smc.k.min: must be > 0 for scale log, got -1").
TuneProblem tune_problem_from_yaml(const YAML::Node& root, const std::string& source);
// `biped tune --algorithm A --objective O...`: these replace the file's tune.algorithm
// and tune.objectives before it is read (empty: the file's), checked as if written there.
struct TuneOverrides {
  std::string algorithm;
  std::vector<std::string> objectives;
  std::vector<std::string> sets;  // --set path=value on the file (campaign keys as for biped mc --set)
  bool empty() const { return algorithm.empty() && objectives.empty() && sets.empty(); }
};
TuneProblem load_tune_file(const std::filesystem::path& path, const TuneOverrides& o = {});
// The file has a `tune:` section (biped run points such a file to biped tune).
bool is_tune_file(const YAML::Node& root);
// The keys of tune:, as `biped schema --section tune` lists them.
std::string tune_schema_markdown();

}  // namespace biped::tune
