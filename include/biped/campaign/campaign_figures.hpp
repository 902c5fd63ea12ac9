#pragma once
// The figures of a Monte Carlo campaign, drawn by gnuplot from DIR/samples.csv.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/campaign/metric_set.hpp"

namespace biped::campaign {

// DIR/figures/<metric>.gp and .png: a box plot of the completed runs per controller.
// Without gnuplot, or when it fails, calls warn and returns what was drawn.
std::vector<std::filesystem::path> render_campaign_figures(const std::filesystem::path& dir, std::size_t n_value_paths,
                                                           const std::vector<std::string>& controllers,
                                                           const MetricSet& metrics,
                                                           const std::function<void(const std::string&)>& warn);

// DIR/figures/fragility.dat, .gp and .png: the success rate against the swept
// value, one line per controller, with its Wilson 95% interval, from summary.json's
// `sweep` (sweep_statistics_csv). Without gnuplot, or when it fails, calls warn.
std::vector<std::filesystem::path> render_fragility_figure(const std::filesystem::path& dir,
                                                           const nlohmann::ordered_json& sweep,
                                                           const std::function<void(const std::string&)>& warn);

}  // namespace biped::campaign
