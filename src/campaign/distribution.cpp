#include "biped/campaign/distribution.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "biped/io/yaml_read.hpp"

namespace biped::campaign {

namespace {
namespace yaml = io::yaml;
using yaml::number_text;

// Names that are clearly meant as a distribution but are not supported.
const char* const kOtherDistributionNames[] = {
    "gaussian", "lognormal",   "log_normal", "loguniform",  "log_uniform", "triangular",       "beta",
    "gamma",    "exponential", "choice",     "uniform_int", "randint",     "truncated_normal", "normal_truncated",
    "discrete", "poisson",     "weibull",    "cauchy"};

// At most `budget` nodes below n (aliases expanded)?
bool small(const YAML::Node& n, int& budget) {
  if (--budget < 0) return false;
  if (n.IsSequence())
    for (const auto& x : n)
      if (!small(x, budget)) return false;
  if (n.IsMap())
    for (auto it = n.begin(); it != n.end(); ++it)
      if (!small(it->first, budget) || !small(it->second, budget)) return false;
  return true;
}

// A node as flow YAML for messages (a large one only described: it may be huge).
std::string short_text(const YAML::Node& n) {
  if (!n || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Tag() == "!" ? "string " + yaml::quoted(n.Scalar()) : yaml::printable(n.Scalar());
  int budget = 32;
  if (!small(n, budget)) return yaml::describe(n);
  YAML::Emitter e;
  e << YAML::Flow << n;
  return yaml::printable(e.c_str());
}

// A plain (unquoted) YAML 1.2 core-schema number, as the scenario loader reads them.
bool plain_number(const YAML::Node& n, double& out) {
  return n && yaml::is_plain_scalar(n) && yaml::parse_number(n.Scalar(), out);
}

// One bound or parameter of a distribution, checked at its own path ("....uniform[1]").
bool read_parameter(const YAML::Node& n, const std::string& path, const yaml::Range& r, double& out,
                    std::vector<std::string>& pr) {
  if (!plain_number(n, out)) {
    pr.push_back(fmt::format("{}: must be a number, got {}", path, n ? yaml::describe(n) : "nothing"));
    return false;
  }
  if (!r.contains(out)) {
    pr.push_back(fmt::format("{}: {}, got {}", path, r.requirement(out), yaml::written(n)));
    return false;
  }
  return true;
}

std::string key_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

// Parses a node that looks_like_distribution; problems appended with its path.
bool parse_distribution(const YAML::Node& n, const std::string& path, Distribution& d, std::vector<std::string>& pr) {
  d.path = path;
  const std::size_t before = pr.size();
  if (n.size() != 1) {
    std::string keys;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.as<std::string>("?");
      if (k != "uniform" && k != "normal")
        pr.push_back(
            fmt::format("{}: unknown distribution key '{}' (a distribution is exactly one of uniform, normal), got {}",
                        path, yaml::printable(k), short_text(n)));
      else
        keys += (keys.empty() ? "" : ", ") + k;
    }
    if (pr.size() == before)
      pr.push_back(
          fmt::format("{}: a distribution has exactly one key (uniform or normal), got {}", path, short_text(n)));
    return false;
  }
  const std::string key = n.begin()->first.as<std::string>("?");
  const YAML::Node v = n.begin()->second;
  if (key == "uniform") {
    d.kind = DistKind::Uniform;
    if (!v.IsSequence() || v.size() != 2) {
      pr.push_back(fmt::format("{}.uniform: must be a list of 2 numbers [a, b], got {}", path, short_text(v)));
      return false;
    }
    double a = 0, b = 0;
    const bool ok_a = read_parameter(v[0], path + ".uniform[0]", yaml::finite(), a, pr);
    const bool ok_b = read_parameter(v[1], path + ".uniform[1]", yaml::finite(), b, pr);
    if (!ok_a || !ok_b) return false;
    if (a > b) {
      pr.push_back(fmt::format("{}.uniform: needs a <= b, got {}", path, short_text(v)));
      return false;
    }
    d.a = a;
    d.b = b;
    return true;
  }
  if (key == "normal") {
    d.kind = DistKind::Normal;
    if (!v.IsMap()) {
      pr.push_back(fmt::format("{}.normal: must be a map {{mean: m, std: s}}, got {}", path, short_text(v)));
      return false;
    }
    bool have_mean = false, have_std = false;
    for (auto it = v.begin(); it != v.end(); ++it) {
      const std::string k = it->first.as<std::string>("?");
      if (k != "mean" && k != "std") {
        pr.push_back(fmt::format("{}.normal.{}: unknown key (expected mean, std), got {}", path, yaml::printable(k),
                                 short_text(it->second)));
        continue;
      }
      if ((k == "mean" && have_mean) || (k == "std" && have_std)) {
        pr.push_back(fmt::format("{}.normal.{}: duplicate key", path, k));
        continue;
      }
      if (k == "mean")
        have_mean = read_parameter(it->second, path + ".normal.mean", yaml::finite(), d.a, pr);
      else
        have_std = read_parameter(it->second, path + ".normal.std", yaml::at_least(0.0), d.b, pr);
    }
    if (pr.size() != before) return false;
    if (!have_mean) pr.push_back(fmt::format("{}.normal.mean: required, got {}", path, short_text(v)));
    if (!have_std) pr.push_back(fmt::format("{}.normal.std: required, got {}", path, short_text(v)));
    return pr.size() == before;
  }
  pr.push_back(fmt::format("{}: unknown distribution '{}' (known: uniform, normal), got {}", path, yaml::printable(key),
                           short_text(n)));
  return false;
}

void walk(const YAML::Node& n, const std::string& path, std::vector<Distribution>& out, std::vector<std::string>& pr) {
  if (!n) return;
  if (n.IsMap()) {
    if (looks_like_distribution(n)) {
      Distribution d;
      if (parse_distribution(n, path.empty() ? "<root>" : path, d, pr)) out.push_back(d);
      return;
    }
    for (auto it = n.begin(); it != n.end(); ++it)
      walk(it->second, key_path(path, it->first.as<std::string>("?")), out, pr);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) walk(n[i], fmt::format("{}[{}]", path, i), out, pr);
  }
}

// Replaces the distributions of the (cloned) tree in document order.
void replace(YAML::Node n, const std::vector<Distribution>& dists, std::size_t& next, SampleRng& rng,
             std::vector<SampledValue>& values) {
  auto handle = [&](YAML::Node child, auto assign) {
    if (child.IsMap() && looks_like_distribution(child)) {
      const Distribution& d = dists.at(next++);
      const double x = d.draw(rng);
      values.push_back({d.path, x});
      assign(YAML::Node(number_text(x)));
    } else {
      replace(child, dists, next, rng, values);
    }
  };
  if (n.IsMap()) {
    std::vector<YAML::Node> keys;
    for (auto it = n.begin(); it != n.end(); ++it) keys.push_back(it->first);
    for (const auto& k : keys) {
      const std::string ks = k.as<std::string>("?");
      handle(n[ks], [&](const YAML::Node& v) { n[ks] = v; });
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) handle(n[i], [&](const YAML::Node& v) { n[i] = v; });
  }
}
}  // namespace

CampaignError::CampaignError(std::string source, std::vector<std::string> problems)
    : io::ScenarioError(std::move(source), std::move(problems), 0, "campaign") {}

double Distribution::draw(SampleRng& rng) const {
  return kind == DistKind::Uniform ? rng.uniform(a, b) : rng.normal(a, b);
}

std::string Distribution::describe() const {
  return kind == DistKind::Uniform ? fmt::format("uniform [{}, {}]", a, b)
                                   : fmt::format("normal(mean {}, std {})", a, b);
}

bool looks_like_distribution(const YAML::Node& n) {
  if (!n || !n.IsMap()) return false;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.as<std::string>("");
    if (k == "uniform" || k == "normal") return true;
  }
  if (n.size() == 1) {
    const std::string k = n.begin()->first.as<std::string>("");
    for (const char* o : kOtherDistributionNames)
      if (k == o) return true;
  }
  return false;
}

std::vector<Distribution> find_distributions(const YAML::Node& root, std::vector<std::string>& problems) {
  std::vector<Distribution> out;
  walk(root, "", out, problems);
  return out;
}

YAML::Node sample_tree(const YAML::Node& root, const std::vector<Distribution>& dists, std::uint64_t seed,
                       std::uint64_t index, std::vector<SampledValue>& values) {
  YAML::Node copy = YAML::Clone(root);
  SampleRng rng(seed, index);
  values.clear();
  std::size_t next = 0;
  replace(copy, dists, next, rng, values);
  return copy;
}

}  // namespace biped::campaign
