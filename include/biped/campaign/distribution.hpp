#pragma once
// Distributions in campaign files (docs/MONTE_CARLO.md): any numeric scalar of a
// scenario file may instead be `{uniform: [a, b]}` or `{normal: {mean: m, std: s}}`.
// Draws are portable: sample k's come from numerics::StreamRng(campaign seed, k)
// (numerics/random.hpp).
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/io/yaml_read.hpp"
#include "biped/numerics/random.hpp"

namespace biped::campaign {

// Thrown by the campaign loaders: the loaders' one exception type
// (io::ScenarioError), headed "SOURCE: invalid campaign".
class CampaignError : public io::ScenarioError {
 public:
  CampaignError(std::string source, std::vector<std::string> problems);
};

using numerics::splitmix64;

// The generator of one sample: a function of (seed, index) alone.
using SampleRng = numerics::StreamRng;

enum class DistKind { Uniform, Normal };

struct Distribution {
  std::string path;  // e.g. "uncertainty.mass_factor[0]"
  DistKind kind = DistKind::Uniform;
  double a = 0.0, b = 0.0;  // uniform: [a, b]; normal: mean a, std b
  double draw(SampleRng& rng) const;
  std::string describe() const;  // "uniform [1.5, 2.5]" / "normal(mean 1, std 0.1)"
};

// True when `node` is written as a distribution (a map with a key `uniform` or
// `normal`, or a one-key map whose key names a distribution we do not know).
bool looks_like_distribution(const YAML::Node& node);

// Every distribution in the tree, in document order (maps in key order, lists
// by index). Malformed ones are appended to `problems` as "path: message, got ...".
std::vector<Distribution> find_distributions(const YAML::Node& root, std::vector<std::string>& problems);

struct SampledValue {
  std::string path;
  double value = 0.0;
};

// A deep copy of `root` (YAML::Clone) with every distribution replaced by a draw
// from SampleRng(seed, index), in the order of `dists`. Returns the values drawn.
YAML::Node sample_tree(const YAML::Node& root, const std::vector<Distribution>& dists, std::uint64_t seed,
                       std::uint64_t index, std::vector<SampledValue>& values);

}  // namespace biped::campaign
