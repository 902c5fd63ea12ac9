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

namespace biped::campaign {

namespace {
bool parse_u64(const YAML::Node& n, std::uint64_t& out) {
  if (!n || !n.IsScalar() || n.Tag() == "!") return false;
  const std::string& s = n.Scalar();
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  out = v;
  return true;
}

std::string node_text(const YAML::Node& n) {
  if (!n || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// Whether a and b differ by at most one inserted, removed or changed character.
bool within_one_edit(const std::string& a, const std::string& b) {
  const std::string& lo = a.size() <= b.size() ? a : b;
  const std::string& hi = a.size() <= b.size() ? b : a;
  if (hi.size() - lo.size() > 1) return false;
  std::size_t i = 0;
  while (i < lo.size() && lo[i] == hi[i]) ++i;
  const std::size_t skip = lo.size() == hi.size() ? 1 : 0;  // a change skips one in both, an insertion one in hi
  return i == lo.size() || lo.compare(i + skip, std::string::npos, hi, i + 1, std::string::npos) == 0;
}

// " (did you mean 'runs'?)" for a near miss of one of the campaign section's keys.
std::string campaign_key_hint(const std::string& key) {
  std::string low = key;
  for (auto& ch : low) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const char* known : {"runs", "seed"})
    if (within_one_edit(low, known)) return fmt::format(" (did you mean '{}'?)", known);
  return "";
}

std::string one_line(std::string s) {
  for (auto& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += (ch == '\n' || ch == '\r') ? ' ' : ch;
  }
  return q + "\"";
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// Splits a CSV line into out, reusing its strings (a campaign file is read row
// by row, millions of times: no allocation per field once the first row is read).
void split_csv_line(const std::string& line, std::vector<std::string>& out) {
  std::size_t n = 0;
  auto field = [&]() -> std::string& {
    if (n == out.size()) out.emplace_back();
    std::string& f = out[n++];
    f.clear();
    return f;
  };
  std::string* cur = &field();
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          *cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        *cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      cur = &field();
    } else {
      *cur += ch;
    }
  }
  out.resize(n);
}

const std::vector<std::string>& metric_names() { return metric_set(MetricSetKind::SingleStep).names; }

std::string campaign_schema_markdown() {
  const std::vector<schema::KeyDoc> keys = {
      {"runs", "integer", "", "(required by biped mc)", fmt::format("1..{}, digits only", kMaxRuns),
       "samples of the campaign (`biped mc --runs` overrides it)"},
      {"seed", "integer", "", "(required)", "0..2^64-1, digits only",
       "sample k's draws come from a generator seeded from (seed, k) alone"},
  };
  const std::vector<schema::KeyDoc> dists = {
      {"uniform", "[a, b]", "the key's", "", "two finite numbers, a <= b (a == b: the constant a)", "uniform on [a, b)"},
      {"normal", "{mean: m, std: s}", "the key's", "", "both required, finite, s >= 0", "normal with mean m and standard "
                                                                                      "deviation s"},
  };
  return schema::key_table("`campaign`", "A campaign file is a scenario file (single-step or walking) with this section; "
                                         "docs/MONTE_CARLO.md.",
                           keys) +
         schema::key_table("Distributions", "Any numeric scalar of the scenario may instead be a one-key map: a draw per "
                                            "sample, set through the same schema as the file's value (and checked as it).",
                           dists);
}

Campaign campaign_from_yaml(const YAML::Node& root, const std::string& source) {
  std::vector<std::string> pr;
  Campaign c;
  c.source = source;
  if (!root || !root.IsMap()) throw CampaignError(source, {"<root>: a campaign file is a map, got " + node_text(root)});
  c.tree = YAML::Clone(root);
  const YAML::Node cs = root["campaign"];
  if (!cs) {
    pr.push_back("campaign: required ({runs: N, seed: S})");
  } else if (!cs.IsMap()) {
    pr.push_back("campaign: must be a map {runs: N, seed: S}, got " + node_text(cs));
  } else {
    std::vector<std::string> seen;
    for (auto it = cs.begin(); it != cs.end(); ++it) {
      // Messages name the key as written (a key that is not a plain string included).
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : node_text(it->first);
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
        pr.push_back(fmt::format("campaign.{}: duplicate key", k));
        continue;
      }
      seen.push_back(k);
      if (k == "runs") {
        if (!parse_u64(it->second, c.runs) || c.runs < 1 || c.runs > kMaxRuns)
          pr.push_back(fmt::format("campaign.runs: must be an integer in 1..{} (digits only), got {}", kMaxRuns,
                                   node_text(it->second)));
      } else if (k == "seed") {
        if (!parse_u64(it->second, c.seed))
          pr.push_back("campaign.seed: must be an integer in 0..18446744073709551615 (digits only), got " +
                       node_text(it->second));
      } else {
        pr.push_back(fmt::format("campaign.{}: unknown key{} (expected runs, seed), got {}", k, campaign_key_hint(k),
                                 node_text(it->second)));
      }
    }
  }
  c.tree.remove("campaign");
  c.dists = find_distributions(c.tree, pr);
  if (!pr.empty()) throw CampaignError(source, pr);
  c.walking = is_walking_scenario(c.tree);
  try {
    std::vector<SampledValue> v;
    const YAML::Node tree0 = sample_tree(c.tree, c.dists, c.seed, 0, v);
    const std::string source0 = fmt::format("{} sample 0", source);
    if (c.walking) {
      c.walk_base = walk_scenario_from_yaml(tree0, source0);
      for (const auto& spec : sample_walk_scenario(c, 0).controllers) c.controllers.push_back(spec.name);
    } else {
      c.base = io::scenario_from_yaml(tree0, source0);
      for (const auto& spec : sample_scenario(c, 0).controllers) c.controllers.push_back(spec.name);
    }
  } catch (const io::ScenarioError& e) {
    for (const auto& p : e.problems()) pr.push_back("sample 0: " + p);
  } catch (const std::invalid_argument& e) {
    pr.push_back(std::string("sample 0: ") + e.what());
  }
  if (!pr.empty()) throw CampaignError(source, pr);
  return c;
}

Campaign load_campaign_file(const std::filesystem::path& path) {
  YAML::Node root = io::load_yaml_file(path);
  if (root.IsMap() && root["tune"])
    throw std::invalid_argument(fmt::format("{}: a tune file (it has tune:): tune it with `biped tune {}` (docs/TUNING.md)",
                                            io::display_path(path), io::display_path(path)));
  if (root.IsMap() && !root["name"]) root["name"] = io::name_from_file(path);
  return campaign_from_yaml(root, path.string());
}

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
  WalkScenario sc = c.walk_base;
  const auto body = [&](schema::Visitor& v) { describe(v, sc); };
  std::vector<std::string> problems;
  for (const auto& [path, value] : draws(c, index, values))
    if (const std::string problem = schema::set_number(body, path, value); !problem.empty()) problems.push_back(problem);
  const std::string source = fmt::format("{} sample {}", c.source, index);
  if (!problems.empty()) throw io::ScenarioError(source, problems);
  check_walk_scenario(sc, source);
  return sc;
}

Scenario sample_scenario(const Campaign& c, std::uint64_t index, std::vector<SampledValue>* values) {
  if (c.walking) throw std::logic_error("sample_scenario: a walking campaign (sample_walk_scenario)");
  // The draws in document order, then each set by its path on a copy of the parsed base.
  const std::vector<SampledValue> drawn = draws(c, index, values);
  Scenario sc = c.base;
  const auto body = [&](schema::Visitor& v) { schema::describe(v, sc); };
  std::vector<std::string> problems;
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
  const std::string source = fmt::format("{} sample {}", c.source, index);
  if (!problems.empty()) throw io::ScenarioError(source, problems);
  io::check_scenario(sc, c.tree, source);
  return sc;
}

std::vector<std::string> value_paths(const Campaign& c) {
  std::vector<std::string> p;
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
  cr.metrics = {static_cast<double>(r.steps.size()), r.distance_m(), r.mean_speed_mps(), contact.min_normal_force_N,
                contact.max_friction_ratio, late, lost, r.tracking.max_abs_error.maxCoeff(),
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

namespace {
// A row's part of one controller's run (the same for both paths).
void controller_row(const BatchRunResult& r, ControllerRow& cr) {
  cr.status = to_string(r.status);
  cr.reason = one_line(r.reason);
  for (int j = 0; j < 4; ++j) {
    cr.metrics[j] = r.max_abs_error[j];
    cr.metrics[4 + j] = r.rms_error[j];
    cr.metrics[8 + j] = r.max_abs_torque[j];
  }
  cr.metrics[12] = r.ankle_drift;
  cr.contact_valid = r.contact_valid;
}

SampleRow empty_row(const Campaign& c, std::uint64_t index) {
  SampleRow row;
  row.index = index;
  row.controllers.resize(c.controllers.size());
  for (auto& cr : row.controllers) cr.metrics.assign(c.metrics().size(), 0.0);
  return row;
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
      if (row.values.size() != c.dists.size()) row.values.resize(c.dists.size(), std::nan(""));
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
  if (row.values.size() != c.dists.size()) row.values.resize(c.dists.size(), std::nan(""));
  return row;
}

bool runs_in_lanes(const Campaign& c) {
  if (c.walking || !batch_enabled()) return false;
  // The samples of a batch share everything but the true robot: only the uncertainty may be drawn.
  for (const auto& d : c.dists)
    if (d.path.rfind("uncertainty.", 0) != 0) return false;
  const Scenario& b = c.base;
  if (b.trials != 1) return false;
  for (const auto& spec : b.controllers)
    if (!batch_supports(*spec.build(), b.sim)) return false;
  return true;
}

namespace {
// What the groups of a lane campaign share, as they differ only in the true
// robot: the nominal model, the gait, the initial state and the controllers,
// built from the first valid sample (one per worker, like the ReferenceCache).
struct LaneShared {
  std::unique_ptr<Model> nominal;
  std::unique_ptr<ClockGait> gait;
  InitialState x0;
  std::vector<std::unique_ptr<Controller>> controllers;
};

void samples_in_lanes(const Campaign& c, std::span<const std::uint64_t> index, ReferenceCache& cache,
                      LaneShared& shared, std::span<SampleRow> rows) {
  const auto kLanes = static_cast<std::size_t>(batch_width());
  if (index.size() > kLanes || rows.size() < index.size())
    throw std::invalid_argument("samples_in_lanes: at most batch_width() samples, a row for each");
  // The samples that are valid scenarios run in lanes; any other is run_sample's (its row says why).
  std::vector<Scenario> sc;
  std::vector<std::size_t> at;  // rows[at[i]] is lane i's
  sc.reserve(kLanes);
  for (std::size_t i = 0; i < index.size(); ++i) {
    bool in_lanes = false;
    try {
      std::vector<SampledValue> values;
      Scenario s = sample_scenario(c, index[i], &values);
      // Scenario::problems() of a sample differs from another's only in what
      // depends on the uncertainty (runs_in_lanes): once one sample passed it,
      // the others need their law's problems and a true plant that builds.
      const bool valid = sc.empty() ? s.problems().empty()
                                    : s.uncertainty.problems().empty() && (TruePlant(s.model, s.uncertainty), true);
      if (valid) {
        rows[i] = empty_row(c, index[i]);
        for (const auto& v : values) rows[i].values.push_back(v.value);
        sc.push_back(std::move(s));
        at.push_back(i);
        in_lanes = true;
      }
    } catch (const std::exception&) {
    }
    if (!in_lanes) rows[i] = run_sample(c, index[i], &cache);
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
    BatchRunResult res[kMaxBatchWidth];
    for (std::size_t k = 0; k < shared.controllers.size(); ++k) {
      simulate_batch(*shared.nominal, table, *shared.controllers[k], pp, shared.x0, s0.sim,
                     std::span<BatchRunResult>(res, pp.size()));
      for (std::size_t i = 0; i < pp.size(); ++i) controller_row(res[i], rows[at[i]].controllers[k]);
    }
  } catch (const std::exception&) {
    // What the one-robot path makes of them (its status and reason).
    for (const std::size_t i : at) rows[i] = run_sample(c, index[i], &cache);
  }
}
}  // namespace

bool parse_shard(const std::string& text, Shard& out) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.empty() || b.empty() || a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 18 || b.size() > 18)
    return false;
  const std::uint64_t i = std::stoull(a), n = std::stoull(b);
  if (n == 0 || i >= n) return false;
  out = {i, n};
  return true;
}

std::string Shard::text() const { return fmt::format("{}/{}", i, n); }

void keep_buffers_in_heap() {
#if defined(__GLIBC__)
  ::mallopt(M_MMAP_THRESHOLD, 64 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

CampaignRun run_campaign(const Campaign& c, const RunOptions& opt) {
  const std::uint64_t runs = opt.runs ? opt.runs : c.runs;
  CampaignRun out;
  out.total = opt.shard.size(runs);
  const std::uint64_t first = std::min(opt.skip, out.total);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  // Positions within the shard: taken in order from `next`; a finished row waits
  // in `pending` until every row before it was delivered (`delivered`).
  std::atomic<std::uint64_t> next{first};
  std::mutex m;
  std::condition_variable window_open, worker_left;
  std::map<std::uint64_t, SampleRow> pending;
  std::uint64_t delivered = first;
  std::atomic<std::uint64_t> delivered_count{first};
  unsigned active = 0;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const auto stopping = [&] { return failed.load() || (opt.stop && opt.stop->load()); };
  const auto deliver_ready = [&] {  // with m held
    while (!pending.empty() && pending.begin()->first == delivered) {
      auto node = pending.extract(pending.begin());
      if (!failed.load()) {
        try {
          if (opt.on_row) opt.on_row(node.mapped());
        } catch (...) {
          error = std::current_exception();
          failed = true;
        }
      }
      ++delivered;
    }
    delivered_count = delivered;
  };
  // batch_width() consecutive positions at a time when the samples run in lanes
  // (samples_in_lanes); each row is the one run_sample gives.
  out.in_lanes = runs_in_lanes(c);
  const std::uint64_t group = out.in_lanes ? static_cast<std::uint64_t>(batch_width()) : 1;
  const auto worker = [&] {
    ReferenceCache cache;
    LaneShared shared;
    std::uint64_t index[kMaxBatchWidth];
    SampleRow rows[kMaxBatchWidth];
    while (!stopping()) {
      const std::uint64_t p = next.fetch_add(group);
      if (p >= out.total) break;
      const auto n = static_cast<std::size_t>(std::min(group, out.total - p));
      if (out.in_lanes) {
        for (std::size_t i = 0; i < n; ++i) index[i] = opt.shard.index(p + i);
        samples_in_lanes(c, std::span<const std::uint64_t>(index, n), cache, shared, std::span<SampleRow>(rows, n));
      } else {
        rows[0] = run_sample(c, opt.shard.index(p), &cache);
      }
      std::unique_lock<std::mutex> lock(m);
      for (std::size_t i = 0; i < n; ++i) pending.emplace(p + i, std::move(rows[i]));
      deliver_ready();
      window_open.notify_all();
      // The row at `delivered` is being computed by a worker that is not waiting
      // here, so this wait always ends; it keeps the reorder buffer small.
      window_open.wait(lock, [&] { return pending.size() < kReorderWindow || failed.load(); });
    }
    const std::lock_guard<std::mutex> lock(m);
    --active;
    worker_left.notify_all();
  };

  const std::uint64_t left = out.total - first;
  const unsigned want = static_cast<unsigned>(std::min<std::uint64_t>(std::max(1u, opt.threads), left));
  std::vector<std::thread> pool;
  pool.reserve(want);
  for (unsigned t = 0; t < want; ++t) {
    {
      const std::lock_guard<std::mutex> lock(m);
      ++active;
    }
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {  // no more threads (limits, memory): run on those we have
      const std::lock_guard<std::mutex> lock(m);
      --active;
      out.thread_error = e.what();
      break;
    }
  }
  if (pool.empty() && want > 0)
    throw std::runtime_error(fmt::format("cannot start a worker thread ({})", out.thread_error));
  {
    std::unique_lock<std::mutex> lock(m);
    while (active > 0) {
      worker_left.wait_for(lock, std::chrono::milliseconds(200));
      if (opt.progress && active > 0) {
        lock.unlock();
        opt.progress(delivered_count.load(), out.total, elapsed());
        lock.lock();
      }
    }
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  out.done = delivered;
  out.threads = static_cast<unsigned>(pool.size());
  out.wall_time_s = elapsed();
  if (opt.progress) opt.progress(out.done, out.total, out.wall_time_s);
  return out;
}

namespace {
// A statistic that is not defined (NaN) is null, in memory as in the file.
nlohmann::ordered_json defined_or_null(double v) { return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v); }

// The reduction shared by the in-memory and the file statistics, so both give
// the same bits: a column of completed runs' values in index order.
nlohmann::ordered_json metric_statistics(std::vector<double> v) {
  const std::size_t n = v.size();
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = n ? sum / static_cast<double>(n) : std::nan("");
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  // A spread needs two runs: with one, std and the interval are not defined (null).
  const double sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : std::nan("");
  std::sort(v.begin(), v.end());
  nlohmann::ordered_json ci = nullptr;
  if (n > 1) {
    const double half = 1.96 * sd / std::sqrt(static_cast<double>(n));
    ci = {mean - half, mean + half};
  }
  return {{"mean", defined_or_null(mean)},
          {"std", defined_or_null(sd)},
          {"p5", defined_or_null(percentile(v, 0.05))},
          {"p50", defined_or_null(percentile(v, 0.50))},
          {"p95", defined_or_null(percentile(v, 0.95))},
          {"min", n ? nlohmann::ordered_json(v.front()) : nlohmann::ordered_json(nullptr)},
          {"max", n ? nlohmann::ordered_json(v.back()) : nlohmann::ordered_json(nullptr)},
          {"ci95", ci}};
}

// One controller's counts and its first kFailedListed failures.
struct ControllerTally {
  const MetricSet* set = nullptr;
  std::uint64_t runs = 0, completed = 0, contact_ok = 0;
  nlohmann::ordered_json failed = nlohmann::ordered_json::array();
  void add(std::uint64_t index, const ControllerRow& cr) {
    ++runs;
    if (cr.succeeded()) ++contact_ok;
    if (cr.completed()) {
      ++completed;
      return;
    }
    if (failed.size() < kFailedListed) failed.push_back({{"index", index}, {"status", cr.status}, {"reason", cr.reason}});
  }
  // column(m): metric m over the completed runs, in index order.
  nlohmann::ordered_json json(const std::function<std::vector<double>(int)>& column) const {
    nlohmann::ordered_json e;
    e["runs"] = runs;
    e["completed"] = completed;
    e["failures"] = runs - completed;
    e["contact_valid_fraction"] = runs ? nlohmann::ordered_json(static_cast<double>(contact_ok) / static_cast<double>(runs)) : nullptr;
    // The success rate: completed (every step of a walk) with the stance contact valid throughout.
    const auto [lo, hi] = wilson_interval_95(contact_ok, runs);
    e["success"] = {{"definition", "completed with the stance contact valid throughout"},
                    {"count", contact_ok},
                    {"fraction", runs ? nlohmann::ordered_json(static_cast<double>(contact_ok) / static_cast<double>(runs))
                                      : nlohmann::ordered_json(nullptr)},
                    {"wilson95", runs ? nlohmann::ordered_json({lo, hi}) : nlohmann::ordered_json(nullptr)}};
    nlohmann::ordered_json mj;
    for (std::size_t m = 0; m < set->size(); ++m) mj[set->names[m]] = metric_statistics(column(static_cast<int>(m)));
    e["metrics"] = mj;
    e["failed"] = failed;
    e["failed_not_listed"] = runs - completed - failed.size();
    return e;
  }
};

// Doubles appended to an unnamed temporary file and read back once: one
// metric column of a samples.csv without holding the other columns.
class ColumnSpill {
 public:
  explicit ColumnSpill(const std::filesystem::path& dir) : dir_(dir) {
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd_ < 0) {  // no O_TMPFILE on this file system: a named file, unlinked at once
      std::string name = (dir / ".biped-column.XXXXXX").string();
      fd_ = ::mkostemp(name.data(), O_CLOEXEC);
      if (fd_ < 0) throw io::OutputError(dir, "cannot create a temporary file for the statistics", errno);
      ::unlink(name.c_str());
    }
  }
  ~ColumnSpill() { ::close(fd_); }
  ColumnSpill(const ColumnSpill&) = delete;
  ColumnSpill& operator=(const ColumnSpill&) = delete;
  void push(double v) {
    buf_.push_back(v);
    if (buf_.size() == 4096) flush();
  }
  std::vector<double> read_all() {
    flush();
    std::vector<double> v(count_);
    const std::size_t bytes = v.size() * sizeof(double);
    std::size_t got = 0;
    while (got < bytes) {
      const ssize_t n = ::pread(fd_, reinterpret_cast<char*>(v.data()) + got, bytes - got, static_cast<off_t>(got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw io::OutputError(dir_, "cannot read back a temporary file of the statistics", n < 0 ? errno : EIO);
      got += static_cast<std::size_t>(n);
    }
    return v;
  }

 private:
  void flush() {
    const char* p = reinterpret_cast<const char*>(buf_.data());
    std::size_t left = buf_.size() * sizeof(double);
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw io::OutputError(dir_, "cannot write a temporary file of the statistics", errno);
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    count_ += buf_.size();
    buf_.clear();
  }
  std::filesystem::path dir_;
  int fd_ = -1;
  std::vector<double> buf_;
  std::uint64_t count_ = 0;
};
}  // namespace

std::pair<double, double> wilson_interval_95(std::uint64_t successes, std::uint64_t n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n), p = static_cast<double>(successes) / nn;
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

nlohmann::ordered_json summary_statistics(const std::vector<std::string>& controllers,
                                          const std::vector<SampleRow>& rows, const MetricSet& set) {
  nlohmann::ordered_json j;
  j["samples"] = rows.size();
  j["metric_set"] = set.kind == MetricSetKind::Walking ? "walking" : "single_step";
  nlohmann::ordered_json cj = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < controllers.size(); ++k) {
    ControllerTally tally;
    tally.set = &set;
    for (const auto& r : rows) tally.add(r.index, r.controllers.at(k));
    cj[controllers[k]] = tally.json([&](int m) {
      std::vector<double> v;
      for (const auto& r : rows)
        if (r.controllers[k].completed()) v.push_back(r.controllers[k].metrics[m]);
      return v;
    });
  }
  j["controllers"] = cj;
  return j;
}

nlohmann::ordered_json summary_statistics_csv(const std::filesystem::path& path) {
  SamplesReader in(path);
  const std::size_t nc = in.controllers().size();
  const MetricSet& set = in.metrics();
  const std::size_t nm = set.size();
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::vector<ControllerTally> tally(nc);
  for (auto& t : tally) t.set = &set;
  std::vector<std::unique_ptr<ColumnSpill>> spill;
  for (std::size_t i = 0; i < nc * nm; ++i) spill.push_back(std::make_unique<ColumnSpill>(dir));
  std::uint64_t samples = 0;
  for (SampleRow r; in.next(r);) {
    ++samples;
    for (std::size_t k = 0; k < nc; ++k) {
      const ControllerRow& cr = r.controllers[k];
      tally[k].add(r.index, cr);
      if (cr.completed())
        for (std::size_t m = 0; m < nm; ++m) spill[k * nm + m]->push(cr.metrics[m]);
    }
  }
  nlohmann::ordered_json j;
  j["samples"] = samples;
  j["metric_set"] = set.kind == MetricSetKind::Walking ? "walking" : "single_step";
  nlohmann::ordered_json cj = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < nc; ++k)
    cj[in.controllers()[k]] = tally[k].json([&](int m) {
      auto& s = spill[k * nm + static_cast<std::size_t>(m)];
      std::vector<double> v = s->read_all();
      s.reset();  // its descriptor and file go now
      return v;
    });
  j["controllers"] = cj;
  return j;
}

std::string samples_csv_header(const std::vector<std::string>& paths, const std::vector<std::string>& controllers,
                               const MetricSet& set) {
  std::string s = "index";
  for (const auto& p : paths) s += "," + csv_field(p);
  for (const auto& c : controllers) {
    s += "," + csv_field(c + ".status");
    for (const auto& m : set.names) s += "," + csv_field(c + "." + m);
    s += "," + csv_field(c + ".contact_valid") + "," + csv_field(c + ".reason");
  }
  return s + "\n";
}

std::string samples_csv_row(const SampleRow& r) {
  std::string s = std::to_string(r.index);
  for (double v : r.values) s += "," + g17(v);
  for (const auto& cr : r.controllers) {
    s += "," + csv_field(cr.status);
    for (double m : cr.metrics) s += "," + g17(m);
    s += cr.contact_valid ? ",1," : ",0,";
    s += csv_field(cr.reason);
  }
  return s + "\n";
}

std::string samples_csv(const std::vector<std::string>& paths, const std::vector<std::string>& controllers,
                        const std::vector<SampleRow>& rows, const MetricSet& set) {
  std::string s = samples_csv_header(paths, controllers, set);
  for (const auto& r : rows) {
    for (const auto& cr : r.controllers)
      if (cr.metrics.size() != set.size())
        throw std::logic_error(fmt::format("samples_csv: sample {} has {} metrics, the set {}", r.index,
                                           cr.metrics.size(), set.size()));
    s += samples_csv_row(r);
  }
  return s;
}

namespace {
// A line of samples.csv is a few hundred bytes per controller: one of more than
// this is not one biped wrote, and reading it must not take unbounded memory.
constexpr std::size_t kMaxSamplesLine = 1u << 20;

// std::getline with that bound. False at the end of the file; `cut` is set when
// the line ended at the end of the file without a newline.
bool read_bounded_line(std::istream& in, std::string& line, bool& cut, const std::filesystem::path& path,
                       std::size_t lineno) {
  line.clear();
  cut = false;
  char buf[4096];
  for (;;) {
    in.getline(buf, sizeof buf);
    const auto n = static_cast<std::size_t>(in.gcount());  // counts the newline when one ended the line
    const bool newline = in.good();
    line.append(buf, newline ? n - 1 : n);
    if (line.size() > kMaxSamplesLine)
      throw std::invalid_argument(fmt::format("{}:{}: a line of more than {} bytes: not a samples.csv biped wrote",
                                              io::display_path(path), lineno, kMaxSamplesLine));
    if (newline) return true;
    if (in.eof()) {
      cut = true;
      return !line.empty();
    }
    in.clear();  // failbit: the buffer filled before the newline; read on
  }
}
}  // namespace

SamplesReader::SamplesReader(const std::filesystem::path& path, bool tolerate_truncated_tail)
    : path_(path), tolerate_tail_(tolerate_truncated_tail) {
  const std::string file = io::display_path(path);
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(st)) throw std::invalid_argument(file + ": is a directory, not a file");
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw std::invalid_argument(file + ": is not a regular file (a device, pipe or socket cannot be an input)");
  in_.open(path, std::ios::binary);
  if (!in_) throw std::invalid_argument(fmt::format("{}: cannot open ({})", file, std::strerror(errno ? errno : ENOENT)));
  bool cut = false;
  if (!read_bounded_line(in_, header_, cut, path, 1) || cut)
    throw std::invalid_argument(file + ":1: no header line (empty or cut short)");
  bytes_ = header_.size() + 1;
  split_csv_line(header_, head_);
  if (head_[0] != "index") throw std::invalid_argument(fmt::format("{}:1: column 1: must be 'index', got '{}'", file, head_[0]));
  std::size_t col = 1;
  // A controller's group starts "<c>.status,<c>.<first metric of a set>": that set's columns follow.
  auto set_at = [&](std::size_t i) -> std::pair<std::string, const MetricSet*> {
    const auto& h = head_[i];
    if (h.size() < 7 || h.compare(h.size() - 7, 7, ".status") != 0 || i + 1 >= head_.size()) return {};
    const std::string c = h.substr(0, h.size() - 7);
    const std::string& next = head_[i + 1];
    if (next.size() <= c.size() + 1 || next.compare(0, c.size() + 1, c + ".") != 0) return {};
    const MetricSet* set = metric_set_starting_with(next.substr(c.size() + 1));
    if (!set || i + 3 + set->size() > head_.size()) return {};
    return {c, set};
  };
  auto group_at = [&](std::size_t i) { return set_at(i).first; };
  for (; col < head_.size() && group_at(col).empty(); ++col) value_paths_.push_back(head_[col]);
  if (col < head_.size()) metrics_ = set_at(col).second;
  for (; col < head_.size(); col += 3 + metrics_->size()) {
    const auto [c, set] = set_at(col);
    if (c.empty() || set != metrics_)
      throw std::invalid_argument(fmt::format("{}:1: column {} ('{}'): expected <controller>.status{}", file, col + 1,
                                              head_[col], c.empty() ? "" : " with the metrics of the first controller"));
    controllers_.push_back(c);
  }
  if (controllers_.empty()) throw std::invalid_argument(file + ":1: no <controller>.status column");
}

std::string SamplesReader::where(std::size_t column) const {
  return fmt::format("{}:{}: column {} ('{}')", io::display_path(path_), lineno_, column + 1,
                     column < head_.size() ? head_[column] : "");
}

double SamplesReader::number(const std::string& s, std::size_t column, bool must_be_finite) const {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0])) || end != s.c_str() + s.size())
    throw std::invalid_argument(fmt::format("{}: not a number: '{}'", where(column), s));
  if (errno == ERANGE && std::isinf(v))  // we write "inf" for an infinity, never an overflowing literal
    throw std::invalid_argument(fmt::format("{}: out of the range of a double: '{}'", where(column), s));
  if (must_be_finite && !std::isfinite(v))
    throw std::invalid_argument(fmt::format("{}: a completed run's metric must be a finite number, got '{}'", where(column), s));
  return v;
}

bool SamplesReader::next(SampleRow& r, std::string* text) {
  for (;;) {
    bool cut = false;
    if (!read_bounded_line(in_, line_, cut, path_, lineno_ + 1)) return false;
    ++lineno_;
    if (cut) {  // no newline after it: the writer was stopped in the middle of the line
      if (tolerate_tail_) return false;
      throw std::invalid_argument(
          fmt::format("{}:{}: the last line has no newline: the file was cut short", io::display_path(path_), lineno_));
    }
    bytes_ += line_.size() + 1;
    if (!line_.empty()) break;
  }
  split_csv_line(line_, fields_);
  const auto& f = fields_;
  if (f.size() != head_.size())
    throw std::invalid_argument(
        fmt::format("{}:{}: {} fields, the header has {}", io::display_path(path_), lineno_, f.size(), head_.size()));
  errno = 0;
  char* end = nullptr;
  const unsigned long long index = std::strtoull(f[0].c_str(), &end, 10);
  if (f[0].empty() || f[0].find_first_not_of("0123456789") != std::string::npos || errno == ERANGE)
    throw std::invalid_argument(fmt::format("{}: not a sample index (an integer in 0..2^64-1): '{}'", where(0), f[0]));
  r.index = index;
  r.values.clear();
  r.controllers.clear();
  std::size_t i = 1;
  for (std::size_t p = 0; p < value_paths_.size(); ++p, ++i) r.values.push_back(number(f[i], i, false));
  for (std::size_t k = 0; k < controllers_.size(); ++k) {
    ControllerRow cr;
    if (f[i].empty()) throw std::invalid_argument(where(i) + ": empty status");
    cr.status = f[i++];
    cr.metrics.resize(metrics_->size());
    for (double& m : cr.metrics) m = number(f[i], i, cr.completed()), ++i;
    if (f[i] != "0" && f[i] != "1") throw std::invalid_argument(fmt::format("{}: must be 0 or 1, got '{}'", where(i), f[i]));
    cr.contact_valid = f[i++] == "1";
    cr.reason = f[i++];
    r.controllers.push_back(std::move(cr));
  }
  // A sampled value is NaN only in a sample whose scenario could not be drawn (no run completed).
  const bool any_completed = std::any_of(r.controllers.begin(), r.controllers.end(), [](const auto& c) { return c.completed(); });
  for (std::size_t p = 0; p < r.values.size(); ++p)
    if (!std::isfinite(r.values[p]) && (any_completed || !std::isnan(r.values[p])))
      throw std::invalid_argument(fmt::format("{}: a sampled value must be a finite number, got '{}'", where(p + 1), f[p + 1]));
  if (text) *text = line_;
  return true;
}

SamplesTable read_samples_csv(const std::filesystem::path& path) {
  SamplesReader in(path);
  SamplesTable t{in.value_paths(), in.controllers(), {}, &in.metrics()};
  for (SampleRow r; in.next(r);) t.rows.push_back(r);
  return t;
}

namespace {
// SHA-256 (FIPS 180-4), for the campaign file's content hash.
struct Sha256 {
  std::uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  void block(const unsigned char* p) {
    static constexpr std::uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5, 0xd807aa98,
        0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
        0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8,
        0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
        0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819,
        0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
        0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2};
    auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
    std::uint32_t w[64];
    for (int i = 0; i < 16; ++i)
      w[i] = std::uint32_t{p[4 * i]} << 24 | std::uint32_t{p[4 * i + 1]} << 16 | std::uint32_t{p[4 * i + 2]} << 8 | p[4 * i + 3];
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[i] + w[i];
      const std::uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
      hh = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    const std::uint32_t add[8] = {a, b, c, d, e, f, g, hh};
    for (int i = 0; i < 8; ++i) h[i] += add[i];
  }
};
}  // namespace

std::string sha256_hex(const std::string& data) {
  Sha256 s;
  std::string msg = data;
  msg += '\x80';
  while (msg.size() % 64 != 56) msg += '\0';
  const std::uint64_t bits = static_cast<std::uint64_t>(data.size()) * 8;
  for (int i = 7; i >= 0; --i) msg += static_cast<char>((bits >> (8 * i)) & 0xff);
  for (std::size_t off = 0; off < msg.size(); off += 64) s.block(reinterpret_cast<const unsigned char*>(msg.data() + off));
  std::string hex;
  for (std::uint32_t v : s.h) hex += fmt::format("{:08x}", v);
  return hex;
}

std::string file_sha256(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument(fmt::format("{}: cannot read ({})", io::display_path(path), std::strerror(errno ? errno : ENOENT)));
  std::stringstream ss;
  ss << f.rdbuf();
  return sha256_hex(ss.str());
}

nlohmann::ordered_json campaign_summary_json(const CampaignMeta& meta, std::size_t controller_count,
                                             const nlohmann::ordered_json& statistics) {
  using nlohmann::ordered_json;
  ordered_json j;
  ordered_json c;
  c["status"] = meta.status;
  c["file"] = meta.file;
  c["file_path"] = meta.file_path;
  c["file_sha256"] = meta.file_sha256;
  c["name"] = meta.name;
  c["runs"] = meta.runs;
  c["seed"] = meta.seed;
  c["shard"] = meta.shard;
  c["samples_done"] = meta.samples_done;
  c["samples_total"] = meta.samples_total;
  c["threads"] = meta.threads;
  c["engine"] = meta.engine;
  c["wall_time_s"] = meta.wall_time_s;
  const double t = meta.wall_time_s > 0 ? meta.wall_time_s : std::nan("");
  c["runs_per_s"] = static_cast<double>(meta.samples_done) / t;
  c["controller_runs_per_s"] = static_cast<double>(meta.samples_done * controller_count) / t;
  ordered_json d = ordered_json::array();
  for (std::size_t i = 0; i < meta.value_paths.size(); ++i)
    d.push_back({{"path", meta.value_paths[i]},
                 {"distribution", i < meta.value_distributions.size() ? meta.value_distributions[i] : ""}});
  c["distributions"] = d;
  j["campaign"] = c;
  j["build"] = io::build_info();
  j["statistics"] = statistics;
  return j;
}

std::string statistics_table_text(const nlohmann::ordered_json& st) {
  std::string s;
  auto num = [](const nlohmann::ordered_json& v) { return v.is_number() ? fmt::format("{:11.4g}", v.get<double>()) : fmt::format("{:>11}", "-"); };
  if (st.value("samples", std::uint64_t{0}) == 0) return "no samples: no statistics\n";
  for (auto it = st["controllers"].begin(); it != st["controllers"].end(); ++it) {
    const auto& e = it.value();
    const auto completed = e["completed"].get<std::uint64_t>();
    const auto& cf = e["contact_valid_fraction"];
    s += fmt::format("{}: {} runs, {} completed, {} failed, contact valid in {}\n", it.key(), e["runs"].get<std::uint64_t>(),
                     completed, e["failures"].get<std::uint64_t>(),
                     cf.is_number() ? fmt::format("{:.1f}%", 100.0 * cf.get<double>()) : std::string("-"));
    if (const auto& w = e["success"]["wilson95"]; w.is_array())
      s += fmt::format("  success (completed, contact valid): {:.1f}%, Wilson 95% interval [{:.1f}%, {:.1f}%]\n",
                       100.0 * e["success"]["fraction"].get<double>(), 100.0 * w[0].get<double>(),
                       100.0 * w[1].get<double>());
    if (completed < 2)
      s += fmt::format("  ({} completed run{}: std and the 95% interval need at least 2; shown as -)\n", completed,
                       completed == 1 ? "" : "s");
    s += fmt::format("  {:<18} {:>11} {:>11} {:>11} {:>11} {:>11}\n", "metric", "mean", "std", "p5", "p50", "p95");
    for (auto m = e["metrics"].begin(); m != e["metrics"].end(); ++m)
      s += fmt::format("  {:<18} {} {} {} {} {}\n", m.key(), num(m.value()["mean"]), num(m.value()["std"]),
                       num(m.value()["p5"]), num(m.value()["p50"]), num(m.value()["p95"]));
  }
  return s;
}

FileAppender::FileAppender(const std::filesystem::path& path, std::uint64_t keep_bytes) : path_(path) {
  fd_ = keep_bytes ? ::open(path.c_str(), O_WRONLY | O_CLOEXEC) : ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io::OutputError(path, keep_bytes ? "cannot open to append" : "cannot create", errno);
  if (keep_bytes && (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw io::OutputError(path, "cannot cut after its last complete line", err);
  }
}

FileAppender::~FileAppender() {
  if (fd_ < 0) return;
  try {
    flush();
  } catch (const io::OutputError&) {  // a destructor does not throw; close() reports
  }
  ::close(fd_);
}

void FileAppender::append(const std::string& text) {
  buf_ += text;
  if (buf_.size() >= (64u << 10)) flush();
}

void FileAppender::flush() {
  const char* p = buf_.data();
  std::size_t left = buf_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      buf_.clear();
      throw io::OutputError(path_, "cannot write", err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buf_.clear();
}

void FileAppender::close() {
  if (fd_ < 0) return;
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int err = errno;
    ::close(fd);
    throw io::OutputError(path_, "cannot write", err);
  }
  if (::close(fd) != 0) throw io::OutputError(path_, "cannot write", errno);
}

void clear_campaign_outputs(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const char* f : {kSamplesFile, kPartialSamplesFile, kSummaryFile, kResumeFile}) files.push_back(dir / f);
  for (const MetricSetKind kind : {MetricSetKind::SingleStep, MetricSetKind::Walking})
    for (const std::string& name : metric_set(kind).names)  // the figures' names (campaign_figures.cpp)
      for (const char* ext : {".png", ".svg", ".gp"}) files.push_back(dir / "figures" / (figure_stem(name) + ext));
  for (const auto& f : files) {
    std::error_code ec;
    fs::remove(f, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
      throw io::OutputError(f, "cannot remove the old campaign output", ec.value());
  }
}

nlohmann::ordered_json read_json_file(const std::filesystem::path& path) {
  return parse_json_text(io::read_input_file(path), io::display_path(path));  // a regular file, bounded
}

nlohmann::ordered_json parse_json_text(const std::string& text, const std::string& file) {
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte counts from 1 and points at the last character read.
    const std::size_t at = std::min<std::size_t>(e.byte ? e.byte - 1 : 0, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') ++line, column = 1;
      else ++column;
    }
    std::string why = e.what();
    if (const auto p = why.find(": ", why.find("column")); p != std::string::npos) why = why.substr(p + 2);
    throw std::invalid_argument(fmt::format("{}:{}:{}: not valid JSON: {}", file, line, column, why));
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range 406: a number beyond a double (1e309)
    std::string why = e.what();
    if (const auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
    throw std::invalid_argument(fmt::format("{}: not valid JSON: {}", file, why));
  }
}

namespace {
const nlohmann::ordered_json& json_at(const nlohmann::ordered_json& root, const std::string& key, const std::string& file,
                                      const char* want, bool (*ok)(const nlohmann::ordered_json&)) {
  const nlohmann::ordered_json* j = &root;
  for (std::size_t from = 0; from <= key.size();) {
    const std::size_t dot = std::min(key.find('.', from), key.size());
    const std::string part = key.substr(from, dot - from);
    if (!j->is_object() || !j->contains(part))
      throw std::invalid_argument(fmt::format("{}: {}: missing (expected {})", file, key, want));
    j = &(*j)[part];
    from = dot + 1;
  }
  if (!ok(*j)) {
    std::string got = io::json_text(*j, -1);
    if (got.size() > 60) got = got.substr(0, 57) + "...";
    throw std::invalid_argument(fmt::format("{}: {}: must be {}, got {}", file, key, want, got));
  }
  return *j;
}
}  // namespace

std::uint64_t json_u64(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  return json_at(root, key, file, "an unsigned integer", [](const nlohmann::ordered_json& j) { return j.is_number_unsigned(); })
      .get<std::uint64_t>();
}

double json_double(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  return json_at(root, key, file, "a number", [](const nlohmann::ordered_json& j) { return j.is_number(); }).get<double>();
}

std::string json_string(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  return json_at(root, key, file, "a string", [](const nlohmann::ordered_json& j) { return j.is_string(); }).get<std::string>();
}

std::string campaign_status(const std::filesystem::path& dir) {
  const auto path = dir / kSummaryFile;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return "";
  return json_string(read_json_file(path), "campaign.status", io::display_path(path));
}

nlohmann::ordered_json finish_campaign_dir(const std::filesystem::path& dir, const CampaignMeta& meta,
                                           std::size_t controller_count) {
  const auto partial = dir / kPartialSamplesFile, samples = dir / kSamplesFile;
  const auto statistics = summary_statistics_csv(partial);
  if (::rename(partial.c_str(), samples.c_str()) != 0) throw io::OutputError(samples, "cannot rename the finished rows into place", errno);
  const auto summary = campaign_summary_json(meta, controller_count, statistics);
  io::write_file_atomic(dir / kSummaryFile, io::json_text(summary) + "\n");
  return summary;
}

CampaignMeta campaign_meta(const Campaign& c, const std::string& file, const std::string& name, std::uint64_t runs,
                           const Shard& shard) {
  CampaignMeta meta;
  meta.file = file;
  meta.name = name;
  meta.runs = runs;
  meta.seed = c.seed;
  meta.shard = shard.text();
  meta.samples_total = shard.size(runs);
  meta.value_paths = value_paths(c);
  for (const auto& d : c.dists) meta.value_distributions.push_back(d.describe());
  return meta;
}

std::string campaign_name(const Campaign& c) {
  return c.tree["name"] ? c.tree["name"].as<std::string>("campaign") : "campaign";
}

DirSession run_campaign_into_dir(const Campaign& c, CampaignMeta& meta, RunOptions ro, const std::filesystem::path& dir,
                                 std::uint64_t keep_bytes) {
  FileAppender rows(dir / kPartialSamplesFile, keep_bytes);
  if (keep_bytes == 0) rows.append(samples_csv_header(meta.value_paths, c.controllers, c.metrics()));
  rows.flush();
  ro.on_row = [&](const SampleRow& r) {
    rows.append(samples_csv_row(r));
    rows.flush();  // on disk as it finishes: a hard stop loses at most the rows in progress
  };
  DirSession s;
  s.run = run_campaign(c, ro);
  rows.close();
  meta.status = s.run.interrupted() ? "interrupted" : "complete";
  meta.samples_done = s.run.done;
  meta.threads = s.run.threads;
  meta.engine = s.run.in_lanes ? fmt::format("lanes{}", batch_width()) : "one_robot";
  meta.wall_time_s += s.run.wall_time_s;
  s.summary = finish_campaign_dir(dir, meta, c.controllers.size());
  return s;
}

}  // namespace biped::campaign
