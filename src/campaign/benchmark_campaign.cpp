#include "biped/campaign/benchmark_campaign.hpp"

#include <fmt/format.h>

#include "biped/campaign/campaign.hpp"
#include "biped/io/gnuplot.hpp"
#include "biped/io/output.hpp"

namespace biped::campaign {

namespace {
struct Headline {
  const char* name;   // the metric
  const char* label;  // its column
  bool less_is_worse;
};

const std::vector<Headline>& headlines(const std::string& set) {
  static const std::vector<Headline> single{{"max_abs_error[0]", "max \\|e1\\| (rad)", false},
                                            {"rms_error[0]", "RMS e1 (rad)", false},
                                            {"max_abs_torque[0]", "max \\|u1\\| (N m)", false},
                                            {"ankle_drift", "ankle drift (rad)", false}};
  static const std::vector<Headline> walking{{"steps", "steps", true},
                                             {"mean_speed_mps", "mean speed (m/s)", true},
                                             {"min_normal_force_N", "min F_y (N)", true},
                                             {"max_friction_ratio", "max \\|F_x\\|/F_y", false},
                                             {"max_abs_y_late_rad", "max \\|y\\|, τ > 0.25 (rad)", false}};
  return set == "walking" ? walking : single;
}

std::string stat(const nlohmann::ordered_json& m, const char* key) {
  const auto& v = m[key];
  return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : "-";
}
}  // namespace

std::vector<CampaignBenchmarkRow> campaign_benchmark_rows(const nlohmann::ordered_json& summary,
                                                          const std::string& scenario, const std::string& file,
                                                          const std::string& samples_dir) {
  std::vector<CampaignBenchmarkRow> rows;
  const auto& st = summary.at("statistics");
  for (const auto& [name, c] : st.at("controllers").items()) {
    CampaignBenchmarkRow r;
    r.scenario = scenario;
    r.file = file;
    r.controller = name;
    r.metric_set = st.at("metric_set");
    r.samples_dir = samples_dir;
    r.runs = c.at("runs");
    r.seed = summary.at("campaign").at("seed");
    r.completed = c.at("completed");
    const auto& s = c.at("success");
    r.successes = s.at("count");
    if (s.at("fraction").is_number()) r.success_fraction = s.at("fraction");
    if (s.at("wilson95").is_array()) r.wilson_lo = s["wilson95"][0], r.wilson_hi = s["wilson95"][1];
    r.metrics = c.at("metrics");
    if (summary.contains("sweep") && summary["sweep"]["controllers"].contains(name)) {
      r.sweep_key = summary["sweep"]["key"];
      if (summary["sweep"].contains("grid")) r.sweep_grid_key = summary["sweep"]["grid"]["key"];
      r.sweep = summary["sweep"]["controllers"][name];
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string campaign_benchmark_markdown(const std::vector<CampaignBenchmarkRow>& rows) {
  std::string s;
  for (const char* set : {"single_step", "walking"}) {
    const auto& hs = headlines(set);
    std::string head = "| scenario | controller | runs (seed) | completed | success | success rate | Wilson 95 % |";
    std::string rule = "|---|---|---|---|---|---|---|";
    for (const auto& h : hs) {
      head += fmt::format(" {} {} |", h.label, h.less_is_worse ? "p50 / p5 / min" : "p50 / p95 / max");
      rule += "---|";
    }
    std::string body;
    for (const auto& r : rows) {
      if (r.metric_set != set) continue;
      body += fmt::format("| {} | {} | {} ({}) | {} | {} | {:.1f} % | [{:.1f} %, {:.1f} %] |", r.scenario, r.controller,
                          r.runs, r.seed, r.completed, r.successes, 100 * r.success_fraction, 100 * r.wilson_lo,
                          100 * r.wilson_hi);
      for (const auto& h : hs) {
        const auto& m = r.metrics[h.name];
        body += h.less_is_worse ? fmt::format(" {} / {} / {} |", stat(m, "p50"), stat(m, "p5"), stat(m, "min"))
                                : fmt::format(" {} / {} / {} |", stat(m, "p50"), stat(m, "p95"), stat(m, "max"));
      }
      body += "\n";
    }
    if (!body.empty()) s += (s.empty() ? "" : "\n") + head + "\n" + rule + "\n" + body;
  }
  std::string margins;
  for (const auto& r : rows) {
    if (r.sweep_key.empty()) continue;
    if (!r.sweep.contains("per_grid_value")) {
      margins += fmt::format("| {} | {} | `{}` | {} |\n", r.scenario, r.controller, r.sweep_key, margin_text(r.sweep));
      continue;
    }
    for (const auto& m : r.sweep["per_grid_value"])  // a grid: the margin at each value of its second key
      margins += fmt::format("| {} | {} | `{}` at `{}` = {:g} | {} |\n", r.scenario, r.controller, r.sweep_key,
                             r.sweep_grid_key, m["grid_value"].get<double>(), margin_text(m));
  }
  if (!margins.empty())
    s += (s.empty() ? "" : "\n") +
         std::string(
             "| scenario | controller | swept key | robustness margin: the last value "
             "(mildest first) with >= 95 % success (rate [Wilson 95 %]) |\n|---|---|---|---|\n") +
         margins +
         "\nThe success and metric columns above pool every value of a sweep; its per-value rows are in "
         "the campaign's summary.json (sweep) and figures/fragility.png.\n";
  if (!s.empty())
    s += "\nA run succeeds when it completes (every step of a walk) with the stance contact valid throughout; the "
         "interval is Wilson's score interval at 95 %. Distributions are over the completed runs (every metric of "
         "every controller is in benchmark.json and in the campaign's summary.json); '-': no completed run.\n";
  return s;
}

nlohmann::ordered_json campaign_benchmark_json(const std::vector<CampaignBenchmarkRow>& rows) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    nlohmann::ordered_json e = {
        {"scenario", r.scenario},
        {"file", r.file},
        {"controller", r.controller},
        {"metric_set", r.metric_set},
        {"samples_dir", r.samples_dir},
        {"runs", r.runs},
        {"seed", r.seed},
        {"completed", r.completed},
        {"success",
         {{"count", r.successes}, {"fraction", r.success_fraction}, {"wilson95", {r.wilson_lo, r.wilson_hi}}}},
        {"metrics", r.metrics}};
    if (!r.sweep_key.empty() && r.sweep.contains("per_grid_value"))
      e["sweep"] = {
          {"key", r.sweep_key}, {"grid_key", r.sweep_grid_key}, {"per_grid_value", r.sweep["per_grid_value"]}};
    else if (!r.sweep_key.empty())
      e["sweep"] = {{"key", r.sweep_key},
                    {"margin", r.sweep["margin"]},
                    {"first_failing", r.sweep["first_failing"]},
                    {"margin_wilson_lower", r.sweep["margin_wilson_lower"]}};
    a.push_back(std::move(e));
  }
  return a;
}

std::filesystem::path write_campaign_success_figure(const std::filesystem::path& dir,
                                                    const std::vector<CampaignBenchmarkRow>& rows) {
  std::string dat = "# row success_fraction wilson95_lo wilson95_hi label\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];  // names: [A-Za-z0-9_.-], safe in a data file
    dat += fmt::format("{} {:.6g} {:.6g} {:.6g} \"{}/{}\"\n", k + 1, r.success_fraction, r.wilson_lo, r.wilson_hi,
                       r.scenario, r.controller);
  }
  io::write_file_atomic(dir / "campaign_success.dat", dat);
  const std::string gp = fmt::format(
      "set terminal pngcairo size 1000,700 noenhanced font 'Sans,11'\n"
      "set output 'campaign_success.png'\n"
      "set grid ytics\nset key off\nset yrange [0:1.05]\nset xrange [0.5:{}.5]\nset xtics rotate by -30\n"
      "set ylabel 'success rate (completed, contact valid), Wilson 95 % interval'\n"
      "set title 'biped compare: Monte Carlo success rate per controller'\n"
      "plot 'campaign_success.dat' using 1:2:3:4:xtic(5) with yerrorbars pt 7 ps 1.5 lw 2\n"
      "unset output\n",
      rows.size());
  io::write_file_atomic(dir / "campaign_success.gp", gp);
  return io::gnuplot::render(dir, "campaign_success.gp", "campaign_success.png");
}

}  // namespace biped::campaign
