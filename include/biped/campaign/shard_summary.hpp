#pragma once
// What `biped mc-merge` reads from a shard's summary.json: the campaign's status,
// shard, file (name, path, content hash), runs, seed, wall time,
// distributions and sweep. Strict and bounded like every input (a regular file of at most
// 1 MiB): a missing key or one of the wrong type is an error naming the file,
// the key and the value, never a JSON library exception.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace biped::campaign {

struct ShardSummary {
  std::string status, shard, file, file_path, file_sha256, name;
  std::uint64_t runs = 0, seed = 0;
  double wall_time_s = 0.0;
  std::vector<std::string> value_paths, value_distributions;  // campaign.distributions[i].path / .distribution
  std::string sweep_key;  // sweep.key and sweep.values (campaign.hpp, Sweep) when the campaign swept
  std::vector<double> sweep_values;
  std::string sweep_grid_key;  // sweep.grid.key and .values when the sweep was a grid
  std::vector<double> sweep_grid_values;
  std::vector<std::string> overrides;  // campaign.overrides (--set) when given
};

// Throws std::invalid_argument: "SOURCE: campaign.runs: must be an unsigned integer, got \"x\"".
ShardSummary shard_summary_from_json(const std::string& text, const std::string& source);
// io::read_input_file + shard_summary_from_json.
ShardSummary read_shard_summary(const std::filesystem::path& path);

}  // namespace biped::campaign
