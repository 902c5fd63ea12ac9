#include "biped/campaign/shard_summary.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "biped/campaign/campaign.hpp"
#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"

namespace biped::campaign {

ShardSummary shard_summary_from_json(const std::string& text, const std::string& source) {
  const nlohmann::ordered_json j = parse_json_text(text, source);
  ShardSummary s;
  s.status = json_string(j, "campaign.status", source);
  s.shard = json_string(j, "campaign.shard", source);
  s.file = json_string(j, "campaign.file", source);
  s.file_path = json_string(j, "campaign.file_path", source);
  s.file_sha256 = json_string(j, "campaign.file_sha256", source);
  s.name = json_string(j, "campaign.name", source);
  s.runs = json_u64(j, "campaign.runs", source);
  s.seed = json_u64(j, "campaign.seed", source);
  s.wall_time_s = json_double(j, "campaign.wall_time_s", source);
  const auto& c = j["campaign"];
  if (c.contains("distributions")) {
    const auto& d = c["distributions"];
    if (!d.is_array())
      throw std::invalid_argument(fmt::format("{}: campaign.distributions: must be a list, got {}", source,
                                              io::json_text(d, -1).substr(0, 60)));
    for (std::size_t i = 0; i < d.size(); ++i) {
      auto text_of = [&](const char* key) {
        if (!d[i].is_object() || !d[i].contains(key) || !d[i][key].is_string())
          throw std::invalid_argument(fmt::format("{}: campaign.distributions[{}].{}: must be a string, got {}", source,
                                                  i, key, io::json_text(d[i], -1).substr(0, 60)));
        return d[i][key].get<std::string>();
      };
      s.value_paths.push_back(text_of("path"));
      s.value_distributions.push_back(text_of("distribution"));
    }
  }
  s.overrides = json_strings(j, "campaign.overrides", source);
  if (j.contains("sweep")) {
    s.sweep_key = json_string(j, "sweep.key", source);
    s.sweep_values = json_numbers(j, "sweep.values", source);
    if (j["sweep"].contains("grid")) {
      s.sweep_grid_key = json_string(j, "sweep.grid.key", source);
      s.sweep_grid_values = json_numbers(j, "sweep.grid.values", source);
    }
  }
  return s;
}

ShardSummary read_shard_summary(const std::filesystem::path& path) {
  return shard_summary_from_json(io::read_input_file(path), io::display_path(path));
}

}  // namespace biped::campaign
