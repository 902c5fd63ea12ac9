// One sample: its draws, its scenario (single step or walk) and its row (run_sample).
#include "biped/campaign/campaign.hpp"

#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"
#include "biped/sim/batch.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"

#include "sample_rows.hpp"

namespace biped::campaign {

using detail::controller_row;
using detail::empty_row;
using detail::one_line;

namespace {

// The key at `path` (keys joined by '.') was written in the tree. (Recursion,
// not `n = n[key]`: assigning a yaml-cpp node rewrites the node it refers to.)
bool given(const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) return false;
  const std::size_t dot = path.find('.');
  const YAML::Node child = n[path.substr(0, dot)];
  if (!child) return false;
  return dot == std::string::npos || given(child, path.substr(dot + 1));
}

// The law the file's uncertainty starts from is the paper's (not `none`).
bool paper_based_uncertainty(const YAML::Node& tree) {
  const YAML::Node u = tree.IsMap() ? tree["uncertainty"] : YAML::Node();
  if (!u) return true;
  if (u.IsScalar()) return u.Scalar() != "none";
  return !(u.IsMap() && u["base"] && u["base"].IsScalar() && u["base"].Scalar() == "none");
}

}  // namespace

namespace {
// The draws of sample `index`, in document order.
std::vector<SampledValue> draws(const Campaign& c, std::uint64_t index, std::vector<SampledValue>* values) {
  SampleRng rng(c.seed, index);
  std::vector<SampledValue> drawn;
  for (const auto& d : c.dists) drawn.push_back({d.path, d.draw(rng)});
  if (values) *values = drawn;
  return drawn;
}
}  // namespace

WalkScenario sample_walk_scenario(const Campaign& c, std::uint64_t index, std::vector<SampledValue>* values) {
  if (!c.walking) throw std::logic_error("sample_walk_scenario: not a walking campaign");
  // A sweep's sample: its robot at its cell's values (campaign.hpp, Sweep), as for a single step.
  const std::uint64_t robot = sweep_robot(c.sweep, index);
  WalkScenario sc = c.walk_base;
  const auto body = [&](schema::Visitor& v) { describe(v, sc); };
  std::vector<std::string> problems;
  const std::vector<SampledValue> drawn = draws(c, robot, values);
  set_sweep_cell(c.sweep, index, body, values, problems);
  for (const auto& [path, value] : drawn)
    if (const std::string problem = schema::set_number(body, path, value); !problem.empty())
      problems.push_back(problem);
  // Robot k's terrain (sim/environment.hpp): its own seed, from the campaign's, k and the file's terrain.seed
  // (set only where the terrain is random, so a sample of a campaign without it is what it always was);
  // a sweep's values share their robot's terrain, as its draws.
  EnvironmentOptions& env = sc.walk.environment;
  if (env.terrain_height_std_m != 0.0)
    env.terrain_seed = numerics::StreamRng::mixed(numerics::StreamRng::mixed(c.seed, robot),
                                                  c.walk_base.walk.environment.terrain_seed);
  // Its noise streams likewise (sim/sensing.hpp), set only where sensors or motors run.
  if (sc.walk.sim.sensing.active() || sc.walk.sim.actuation.active())
    sc.walk.sim.noise_seed =
        numerics::StreamRng::mixed(numerics::StreamRng::mixed(c.seed, robot), c.walk_base.walk.sim.noise_seed);
  const std::string source = fmt::format("{} sample {}", c.source, index);
  if (!problems.empty()) throw io::ScenarioError(source, problems);
  check_walk_scenario(sc, source);
  return sc;
}

Scenario sample_scenario(const Campaign& c, std::uint64_t index, std::vector<SampledValue>* values) {
  if (c.walking) throw std::logic_error("sample_scenario: a walking campaign (sample_walk_scenario)");
  // A sweep's sample: its robot at its cell's values (campaign.hpp, Sweep).
  const std::uint64_t robot = sweep_robot(c.sweep, index);
  // The draws in document order, then each set by its path on a copy of the parsed base.
  const std::vector<SampledValue> drawn = draws(c, robot, values);
  Scenario sc = c.base;
  const auto body = [&](schema::Visitor& v) { schema::describe(v, sc); };
  std::vector<std::string> problems;
  set_sweep_cell(c.sweep, index, body, values, problems);
  for (const auto& [path, value] : drawn) {
    const std::string problem = schema::set_number(body, path, value);
    if (!problem.empty()) {
      problems.push_back(problem);
      continue;
    }
    // gait.period_s is the default of two keys (scenario/describe.cpp): they follow it unless the file gave them.
    if (path == "gait.period_s") {
      if (!given(c.tree, "sim.duration_s")) sc.sim.duration_s = value;
      if (paper_based_uncertainty(c.tree) && !given(c.tree, "uncertainty.torso_mass_period_s"))
        sc.uncertainty.torso_mass_period_s = value;
    }
  }
  // Sample k's noise streams (sim/sensing.hpp): its own seed, from the campaign's, k and the file's sensing.seed
  // (set only where sensors or motors run, so a sample of a campaign without them is what it always was).
  if (sc.sim.sensing.active() || sc.sim.actuation.active())
    sc.sim.noise_seed = numerics::StreamRng::mixed(numerics::StreamRng::mixed(c.seed, robot), c.base.sim.noise_seed);
  const std::string source = fmt::format("{} sample {}", c.source, index);
  if (!problems.empty()) throw io::ScenarioError(source, problems);
  io::check_scenario(sc, c.tree, source);
  return sc;
}

std::vector<std::string> value_paths(const Campaign& c) {
  std::vector<std::string> p;
  if (c.sweep.active()) p.push_back(c.sweep.key);
  if (c.sweep.grid()) p.push_back(c.sweep.grid_key);
  for (const auto& d : c.dists) p.push_back(d.path);
  return p;
}

namespace {
// A walk's row: status, reason and the walking MetricSet (metric_set.cpp), in order.
void walk_row(const WalkResult& r, ControllerRow& cr) {
  cr.status = to_string(r.status);
  cr.reason = one_line(r.reason);
  const WalkContact contact = r.contact();
  double late = 0.0, lost = 0.0;
  for (const auto& st : r.steps) {
    late = std::max(late, st.max_abs_y_late);
    lost = std::max(lost, st.ke_before_J - st.ke_after_J);
  }
  cr.metrics = {static_cast<double>(r.steps.size()),
                r.distance_m(),
                r.mean_speed_mps(),
                contact.min_normal_force_N,
                contact.max_friction_ratio,
                late,
                lost,
                r.tracking.max_abs_error.maxCoeff(),
                r.tracking.rms_error.maxCoeff()};
  cr.contact_valid = contact.valid;
}

// Every controller walks the sampled robot from the same initial state.
void run_walk_sample(const Campaign& c, std::uint64_t index, std::vector<SampledValue>& values, SampleRow& row) {
  WalkScenario sc = sample_walk_scenario(c, index, &values);
  sc.walk.record = false;  // the per-step table is kept (metrics), not the trajectory
  for (const auto& v : values) row.values.push_back(v.value);
  for (std::size_t k = 0; k < row.controllers.size() && k < sc.controllers.size(); ++k)
    walk_row(run_walk(sc, k).result, row.controllers[k]);
}
}  // namespace

SampleRow run_sample(const Campaign& c, std::uint64_t index, ReferenceCache* cache) {
  SampleRow row = empty_row(c, index);
  const std::size_t nm = c.metrics().size();
  auto fail_all = [&](const std::string& status, const std::string& why) {
    for (auto& cr : row.controllers) {
      cr = ControllerRow{};
      cr.status = status;
      cr.reason = one_line(why);
      cr.metrics.assign(nm, std::nan(""));
    }
  };
  std::vector<SampledValue> values;
  try {
    if (c.walking) {
      run_walk_sample(c, index, values, row);
      if (row.values.size() != value_paths(c).size()) row.values.resize(value_paths(c).size(), std::nan(""));
      return row;
    }
    Scenario sc = sample_scenario(c, index, &values);
    sc.sim.record = false;  // a sample keeps its metrics (streamed), not its trajectory
    for (const auto& v : values) row.values.push_back(v.value);
    ScenarioResult res = run_scenario(sc, cache);
    for (std::size_t k = 0; k < row.controllers.size() && k < res.runs.size(); ++k)
      controller_row(batch_result_of(res.runs[k].result), row.controllers[k]);
    // res (and its trajectories) is freed here: memory stays flat.
  } catch (const std::invalid_argument& e) {
    if (row.values.empty())
      for (const auto& v : values) row.values.push_back(v.value);
    fail_all("invalid", e.what());
  } catch (const std::exception& e) {
    fail_all("error", e.what());
  }
  const std::size_t nvalues = value_paths(c).size();
  if (row.values.size() != nvalues) row.values.resize(nvalues, std::nan(""));
  return row;
}

}  // namespace biped::campaign
