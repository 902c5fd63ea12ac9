// The samples of a campaign that run several robots per step (sim/batch.hpp): runs_in_lanes, samples_in_lanes.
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

bool runs_in_lanes(const Campaign& c) {
  if (c.walking || !batch_enabled() || c.sweep.active()) return false;  // a sweep's samples run one robot at a time
  // The samples of a batch share everything but the true robot: only the uncertainty may be drawn.
  for (const auto& d : c.dists)
    if (d.path.rfind("uncertainty.", 0) != 0) return false;
  const Scenario& b = c.base;
  if (b.trials != 1) return false;
  for (const auto& spec : b.controllers)
    if (!batch_supports(*spec.build(), b.sim)) return false;
  return true;
}

void run_samples_in_lanes(const Campaign& c, std::span<const std::uint64_t> index, ReferenceCache& cache,
                          LaneShared& shared, std::span<LaneSample> out) {
  const auto kLanes = static_cast<std::size_t>(batch_width());
  if (index.size() > kLanes || out.size() < index.size())
    throw std::invalid_argument("run_samples_in_lanes: at most batch_width() samples, a result for each");
  // The samples that are valid scenarios run in lanes.
  std::vector<Scenario> sc;
  std::vector<std::size_t> at;  // out[at[i]] is lane i's
  sc.reserve(kLanes);
  for (std::size_t i = 0; i < index.size(); ++i) {
    out[i] = LaneSample{};
    try {
      std::vector<SampledValue> values;
      Scenario s = sample_scenario(c, index[i], &values);
      // Scenario::problems() of a sample differs from another's only in what
      // depends on the uncertainty (runs_in_lanes): once one sample passed it,
      // the others need their law's problems and a true plant that builds.
      const bool valid = sc.empty() ? s.problems().empty()
                                    : s.uncertainty.problems().empty() && (TruePlant(s.model, s.uncertainty), true);
      if (valid) {
        out[i].values = std::move(values);
        sc.push_back(std::move(s));
        at.push_back(i);
      }
    } catch (const std::exception&) {
    }
  }
  if (sc.empty()) return;
  try {
    const Scenario& s0 = sc.front();
    if (!shared.nominal) {  // all built, or none
      LaneShared built;
      built.nominal = std::make_unique<Model>(s0.model);
      built.gait = std::make_unique<ClockGait>(s0.gait, s0.model);
      built.x0 = initial_state_on_reference(*built.gait);
      built.x0.q += s0.initial_q_offset;
      built.x0.dq += s0.initial_dq_offset;
      for (const auto& spec : s0.controllers) built.controllers.push_back(spec.build());
      shared = std::move(built);
    }
    const ReferenceTable& table = cache.table_for(s0, *shared.gait);
    std::vector<TruePlant> plants;
    plants.reserve(sc.size());
    for (const auto& s : sc) plants.emplace_back(s.model, s.uncertainty);
    std::vector<const TruePlant*> pp;
    for (const auto& p : plants) pp.push_back(&p);
    for (const std::size_t i : at) out[i].runs.resize(shared.controllers.size());
    BatchRunResult res[kMaxBatchWidth];
    for (std::size_t k = 0; k < shared.controllers.size(); ++k) {
      simulate_batch(*shared.nominal, table, *shared.controllers[k], pp, shared.x0, s0.sim,
                     std::span<BatchRunResult>(res, pp.size()));
      for (std::size_t i = 0; i < pp.size(); ++i) out[at[i]].runs[k] = std::move(res[i]);
    }
    for (const std::size_t i : at) out[i].in_lanes = true;
  } catch (const std::exception&) {
    // What the one-robot path makes of them (its status and reason).
    for (const std::size_t i : at) out[i] = LaneSample{};
  }
}

namespace detail {

void samples_in_lanes(const Campaign& c, std::span<const std::uint64_t> index, ReferenceCache& cache,
                      LaneShared& shared, std::span<SampleRow> rows) {
  LaneSample runs[kMaxBatchWidth];
  if (rows.size() < index.size()) throw std::invalid_argument("samples_in_lanes: a row for each sample");
  run_samples_in_lanes(c, index, cache, shared, std::span<LaneSample>(runs, index.size()));
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (!runs[i].in_lanes) {
      rows[i] = run_sample(c, index[i], &cache);
      continue;
    }
    rows[i] = empty_row(c, index[i]);
    for (const auto& v : runs[i].values) rows[i].values.push_back(v.value);
    for (std::size_t k = 0; k < runs[i].runs.size(); ++k) controller_row(runs[i].runs[k], rows[i].controllers[k]);
  }
}
}  // namespace detail

}  // namespace biped::campaign
