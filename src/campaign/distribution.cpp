#include "biped/campaign/distribution.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace biped::campaign {

namespace {
std::string join_problems(const std::string& source, const std::vector<std::string>& problems) {
  std::string msg = fmt::format("{}: invalid campaign ({} problem{}):", source, problems.size(),
                                problems.size() == 1 ? "" : "s");
  for (const auto& p : problems) msg += "\n  " + p;
  return msg;
}

// Names that are clearly meant as a distribution but are not supported.
const char* const kOtherDistributionNames[] = {"gaussian", "lognormal", "log_normal", "loguniform", "log_uniform",
                                               "triangular", "beta", "gamma", "exponential", "choice",
                                               "uniform_int", "randint", "truncated_normal", "normal_truncated",
                                               "discrete", "poisson", "weibull", "cauchy"};

std::string short_text(const YAML::Node& n) {
  if (!n || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Tag() == "!" ? "string \"" + n.Scalar() + "\"" : n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  std::string s = e.c_str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// A plain (unquoted) YAML 1.2 core-schema number.
bool plain_number(const YAML::Node& n, double& out) {
  if (!n || !n.IsScalar() || n.Tag() == "!") return false;
  const std::string& s = n.Scalar();
  if (s == ".inf" || s == "+.inf" || s == ".Inf" || s == ".INF") return out = std::numeric_limits<double>::infinity(), true;
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") return out = -std::numeric_limits<double>::infinity(), true;
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return out = std::numeric_limits<double>::quiet_NaN(), true;
  if (s.empty()) return false;
  const char c = s[0];
  if (!(c == '-' || c == '+' || c == '.' || (c >= '0' && c <= '9'))) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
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
        pr.push_back(fmt::format("{}: unknown distribution key '{}' (a distribution is exactly one of uniform, normal), got {}",
                                 path, k, short_text(n)));
      else
        keys += (keys.empty() ? "" : ", ") + k;
    }
    if (pr.size() == before)
      pr.push_back(fmt::format("{}: a distribution has exactly one key (uniform or normal), got {}", path, short_text(n)));
    return false;
  }
  const std::string key = n.begin()->first.as<std::string>("?");
  const YAML::Node v = n.begin()->second;
  if (key == "uniform") {
    d.kind = DistKind::Uniform;
    double a = 0, b = 0;
    if (!v.IsSequence() || v.size() != 2 || !plain_number(v[0], a) || !plain_number(v[1], b)) {
      pr.push_back(fmt::format("{}.uniform: must be a list of 2 numbers [a, b], got {}", path, short_text(v)));
      return false;
    }
    if (!std::isfinite(a) || !std::isfinite(b)) {
      pr.push_back(fmt::format("{}.uniform: bounds must be finite, got {}", path, short_text(v)));
      return false;
    }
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
      double x = 0;
      if (k != "mean" && k != "std") {
        pr.push_back(fmt::format("{}.normal.{}: unknown key (expected mean, std), got {}", path, k, short_text(it->second)));
        continue;
      }
      if (!plain_number(it->second, x) || !std::isfinite(x)) {
        pr.push_back(fmt::format("{}.normal.{}: must be a finite number, got {}", path, k, short_text(it->second)));
        continue;
      }
      if (k == "mean") {
        d.a = x;
        have_mean = true;
      } else if (x < 0) {
        pr.push_back(fmt::format("{}.normal.std: must be >= 0, got {}", path, short_text(it->second)));
      } else {
        d.b = x;
        have_std = true;
      }
    }
    if (pr.size() != before) return false;
    if (!have_mean) pr.push_back(fmt::format("{}.normal.mean: required, got {}", path, short_text(v)));
    if (!have_std) pr.push_back(fmt::format("{}.normal.std: required, got {}", path, short_text(v)));
    return pr.size() == before;
  }
  pr.push_back(fmt::format("{}: unknown distribution '{}' (known: uniform, normal), got {}", path, key, short_text(n)));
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
    for (auto it = n.begin(); it != n.end(); ++it) walk(it->second, key_path(path, it->first.as<std::string>("?")), out, pr);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) walk(n[i], fmt::format("{}[{}]", path, i), out, pr);
  }
}

std::string number_text(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);  // shortest text that reads back to the same double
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
    : std::invalid_argument(join_problems(source, problems)), problems_(std::move(problems)) {}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

SampleRng::SampleRng(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t s = seed;
  const std::uint64_t a = splitmix64(s);
  std::uint64_t t = a ^ (index * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull);
  const std::uint64_t b = splitmix64(t);
  gen_.seed(b ^ splitmix64(t));
}

double SampleRng::uniform01() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

double SampleRng::uniform(double a, double b) {
  if (a == b) return a;
  const double x = a + (b - a) * uniform01();
  return x < b ? x : a;  // guard the rounding up to b
}

double SampleRng::normal(double mean, double std) {
  double z;
  if (have_spare_) {
    have_spare_ = false;
    z = spare_;
  } else {
    const double u1 = 1.0 - uniform01();  // (0, 1]
    const double u2 = uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double th = 2.0 * std::numbers::pi * u2;
    z = r * std::cos(th);
    spare_ = r * std::sin(th);
    have_spare_ = true;
  }
  return mean + std * z;
}

double Distribution::draw(SampleRng& rng) const {
  return kind == DistKind::Uniform ? rng.uniform(a, b) : rng.normal(a, b);
}

std::string Distribution::describe() const {
  return kind == DistKind::Uniform ? fmt::format("uniform [{}, {}]", a, b) : fmt::format("normal(mean {}, std {})", a, b);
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
