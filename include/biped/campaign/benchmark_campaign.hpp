#pragma once
// `biped compare` on a campaign file: one row per controller, taken from the
// statistics `biped mc` computes (summary_statistics_csv of the samples.csv the
// campaign wrote, the same summary.json): runs, completed, the success count
// and fraction with Wilson's 95 % interval, and every metric's distribution
// (mean, std, p5, p50, p95, min, max, ci95). The table shows a few headline
// metrics as p50 / p95 / worst (the worst end: max, or min for a metric where
// less is worse, shown as p50 / p5 / min).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace biped::campaign {

struct CampaignBenchmarkRow {
  std::string scenario, file, controller, metric_set, samples_dir;
  std::uint64_t runs = 0, seed = 0, completed = 0, successes = 0;
  double success_fraction = 0, wilson_lo = 0, wilson_hi = 1;
  nlohmann::ordered_json metrics;  // summary.json's statistics.controllers.<c>.metrics
  // A sweep's (summary.json's sweep): the key, and this controller's margin, first failing value and per-value rows.
  std::string sweep_key;
  std::string sweep_grid_key;    // a grid's second key (empty: a sweep of one key)
  nlohmann::ordered_json sweep;  // sweep.controllers.<c>; null without a sweep
};

// The rows of a campaign summary.json (campaign_summary_json); samples_dir: where it is.
std::vector<CampaignBenchmarkRow> campaign_benchmark_rows(const nlohmann::ordered_json& summary,
                                                          const std::string& scenario, const std::string& file,
                                                          const std::string& samples_dir);
// One table per metric set present (single step, walking), then the sweeps' robustness margins.
std::string campaign_benchmark_markdown(const std::vector<CampaignBenchmarkRow>& rows);
nlohmann::ordered_json campaign_benchmark_json(const std::vector<CampaignBenchmarkRow>& rows);  // an array
// DIR/campaign_success.dat, .gp and .png: each row's success fraction with its
// Wilson 95 % interval. Throws std::runtime_error when gnuplot is missing or fails.
std::filesystem::path write_campaign_success_figure(const std::filesystem::path& dir,
                                                    const std::vector<CampaignBenchmarkRow>& rows);

}  // namespace biped::campaign
