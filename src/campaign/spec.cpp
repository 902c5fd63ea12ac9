// A campaign file: its campaign: section, the distributions and sample 0 checked (campaign_from_yaml).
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
  for (const char* known : {"runs", "seed", "sweep"})
    if (within_one_edit(low, known)) return fmt::format(" (did you mean '{}'?)", known);
  return "";
}

// campaign.sweep: {key: PATH, values: [v0, v1, ...], grid: {key: PATH, values: [...]}}:
// each key a path, the values 1..kMaxSweepValues distinct finite numbers (each
// checked by the scenario's schema later); the grid optional.
void parse_sweep_axis(const YAML::Node& n, const std::string& where, bool top, std::string& key_out,
                      std::vector<double>& values_out, std::vector<std::string>& pr) {
  const char* form =
      top ? "{key: PATH, values: [...]} (and grid: {key: PATH, values: [...]})" : "{key: PATH, values: [...]}";
  if (!n.IsMap()) {
    pr.push_back(fmt::format("{}: must be a map {}, got {}", where, form, node_text(n)));
    return;
  }
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : node_text(it->first);
    if (k != "key" && k != "values" && !(top && k == "grid"))
      pr.push_back(fmt::format("{}.{}: unknown key (expected key, values{}), got {}", where, k, top ? ", grid" : "",
                               node_text(it->second)));
  }
  const YAML::Node key = n["key"], values = n["values"];
  if (!key || !key.IsScalar() || key.Scalar().empty())
    pr.push_back(where + ".key: required, the path of a number of the scenario (e.g. sensing.delay_s), got " +
                 node_text(key));
  else
    key_out = key.Scalar();
  if (!values || !values.IsSequence() || values.size() < 1 || values.size() > kMaxSweepValues) {
    pr.push_back(
        fmt::format("{}.values: required, a list of 1..{} numbers, got {}", where, kMaxSweepValues, node_text(values)));
    return;
  }
  std::vector<double> v;
  for (std::size_t i = 0; i < values.size(); ++i) {
    double x = 0.0;
    if (!values[i].IsScalar() || !io::yaml::is_plain_scalar(values[i]) ||
        !io::yaml::parse_number(values[i].Scalar(), x) || !std::isfinite(x)) {
      pr.push_back(fmt::format("{}.values[{}]: must be a finite number, got {}", where, i, node_text(values[i])));
      continue;
    }
    if (std::find(v.begin(), v.end(), x) != v.end())
      pr.push_back(fmt::format("{}.values[{}]: duplicate value {}", where, i, node_text(values[i])));
    v.push_back(x);
  }
  values_out = v;
}

void parse_sweep(const YAML::Node& n, Sweep& out, std::vector<std::string>& pr) {
  parse_sweep_axis(n, "campaign.sweep", true, out.key, out.values, pr);
  if (!n.IsMap() || !n["grid"]) return;
  parse_sweep_axis(n["grid"], "campaign.sweep.grid", false, out.grid_key, out.grid_values, pr);
  if (!out.grid_key.empty() && out.grid_key == out.key)
    pr.push_back(fmt::format("campaign.sweep.grid.key: must differ from campaign.sweep.key, got {}", out.grid_key));
  if (out.cells() > kMaxSweepValues * 10)
    pr.push_back(fmt::format("campaign.sweep.grid: at most {} cells (values x grid values), got {}",
                             kMaxSweepValues * 10, out.cells()));
}

}  // namespace

const std::vector<std::string>& metric_names() { return metric_set(MetricSetKind::SingleStep).names; }

std::string campaign_schema_markdown() {
  const std::vector<schema::KeyDoc> keys = {
      {"runs", "integer", "", "(required by biped mc)", fmt::format("1..{}, digits only", kMaxRuns),
       "samples of the campaign (`biped mc --runs` overrides it)"},
      {"seed", "integer", "", "(required)", "0..2^64-1, digits only",
       "sample k's draws come from a generator seeded from (seed, k) alone"},
      {"sweep", "{key: PATH, values: [...]}", "", "none",
       fmt::format("a number's path (a list's: every element) and 1..{} distinct finite values", kMaxSweepValues),
       "the campaign's robots at each value (common random numbers): runs x values samples, per-value success, "
       "margins and the fragility curve (docs/MONTE_CARLO.md, Sweeps)"},
      {"sweep.grid", "{key: PATH, values: [...]}", "", "none",
       fmt::format("another path and 1..{} values; at most {} cells", kMaxSweepValues, kMaxSweepValues * 10),
       "a grid: every value of sweep.key at every value of this key (runs x values x grid values samples), the "
       "margin along sweep.key at each grid value"},
  };
  const std::vector<schema::KeyDoc> dists = {
      {"uniform", "[a, b]", "the key's", "", "two finite numbers, a <= b (a == b: the constant a)",
       "uniform on [a, b)"},
      {"normal", "{mean: m, std: s}", "the key's", "", "both required, finite, s >= 0",
       "normal with mean m and standard "
       "deviation s"},
  };
  return schema::key_table("`campaign`",
                           "A campaign file is a scenario file (single-step or walking) with this section; "
                           "docs/MONTE_CARLO.md.",
                           keys) +
         schema::key_table("Distributions",
                           "Any numeric scalar of the scenario may instead be a one-key map: a draw per "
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
      } else if (k == "sweep") {
        parse_sweep(it->second, c.sweep, pr);
      } else {
        pr.push_back(fmt::format("campaign.{}: unknown key{} (expected runs, seed, sweep), got {}", k,
                                 campaign_key_hint(k), node_text(it->second)));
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
  if (pr.empty() && c.sweep.active()) detail::check_sweep(c, pr);
  if (!pr.empty()) throw CampaignError(source, pr);
  return c;
}

Campaign load_campaign_file(const std::filesystem::path& path) { return load_campaign_file(path, {}); }

Campaign load_campaign_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  YAML::Node root = io::load_yaml_file(path);
  apply_overrides(root, overrides, io::display_path(path));
  if (root.IsMap() && root["tune"])
    throw std::invalid_argument(
        fmt::format("{}: a tune file (it has tune:): tune it with `biped tune {}` (docs/TUNING.md)",
                    io::display_path(path), io::display_path(path)));
  if (root.IsMap() && !root["name"]) root["name"] = io::name_from_file(path);
  return campaign_from_yaml(root, path.string());
}

}  // namespace biped::campaign
