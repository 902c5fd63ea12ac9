// A campaign's sweep (campaign.hpp, Sweep): its checks, its value set on a
// sample's scenario, and its statistics from samples.csv (summary.json's `sweep`).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "biped/campaign/campaign.hpp"
#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"

namespace biped::campaign {

std::uint64_t sample_count(const Campaign& c, std::uint64_t runs) {
  return c.sweep.active() ? runs * c.sweep.cells() : runs;
}

std::uint64_t sweep_robot(const Sweep& s, std::uint64_t index) { return s.active() ? index / s.cells() : index; }

void set_sweep_cell(const Sweep& s, std::uint64_t index, const schema::Body& body, std::vector<SampledValue>* values,
                    std::vector<std::string>& problems) {
  if (!s.active()) return;
  const std::uint64_t cell = index % s.cells(), nv = s.values.size();
  std::vector<SampledValue> set = {{s.key, s.values[cell % nv]}};
  if (s.grid()) set.push_back({s.grid_key, s.grid_values[cell / nv]});
  for (const auto& [key, value] : set)
    if (const std::string problem = set_sweep_value(body, key, value); !problem.empty())
      problems.push_back(fmt::format("campaign.sweep ({} = {}): {}", key, value, problem));
  if (values) values->insert(values->begin(), set.begin(), set.end());
}

std::string set_sweep_value(const schema::Body& body, const std::string& key, double value) {
  const std::string problem = schema::set_number(body, key, value);
  if (problem.empty()) return problem;
  // A list (a vec4, 5 numbers): every element, key[0], key[1], ... until the list ends.
  if (schema::set_number(body, key + "[0]", value).empty()) {
    for (int i = 1; schema::set_number(body, fmt::format("{}[{}]", key, i), value).empty(); ++i) {
    }
    return "";
  }
  return problem;
}

namespace {
// "campaign.sweep.values[v]" (and ", grid.values[g]" in a grid) of cell i.
std::string cell_name(const Sweep& s, std::size_t i) {
  const std::size_t nv = s.values.size();
  return s.grid() ? fmt::format("campaign.sweep.values[{}], grid.values[{}]", i % nv, i / nv)
                  : fmt::format("campaign.sweep.values[{}]", i);
}
}  // namespace

namespace detail {
// Every cell of the sweep on robot 0 is a valid scenario; no key is also drawn.
void check_sweep(const Campaign& c, std::vector<std::string>& pr) {
  for (const auto& d : c.dists)
    for (const auto& [what, key] : {std::pair{"key", c.sweep.key}, std::pair{"grid.key", c.sweep.grid_key}})
      if (!key.empty() && (d.path == key || d.path.rfind(key + "[", 0) == 0))
        pr.push_back(fmt::format("campaign.sweep.{}: {} is also a distribution of the file ({})", what, key, d.path));
  for (std::size_t i = 0; i < c.sweep.cells(); ++i) {
    try {
      if (c.walking)
        (void)sample_walk_scenario(c, i);
      else
        (void)sample_scenario(c, i);
    } catch (const io::ScenarioError& e) {
      for (const auto& p : e.problems()) pr.push_back(fmt::format("{}: {}", cell_name(c.sweep, i), p));
    } catch (const std::invalid_argument& e) {
      pr.push_back(fmt::format("{}: {}", cell_name(c.sweep, i), e.what()));
    }
  }
}
}  // namespace detail

nlohmann::ordered_json sweep_statistics_csv(const std::filesystem::path& samples_csv, const Sweep& sweep) {
  using nlohmann::ordered_json;
  SamplesReader in(samples_csv);
  const std::size_t nc = in.controllers().size(), nv = sweep.values.size(), ncell = sweep.cells();
  const std::size_t ng = sweep.grid() ? sweep.grid_values.size() : 1;
  const MetricSet& ms = in.metrics();
  const std::size_t nm = ms.size();
  // Per cell and controller: runs, successes, and each metric's completed values.
  struct Cell {
    std::uint64_t runs = 0, successes = 0, completed = 0;
    std::vector<std::vector<double>> metrics;
  };
  std::vector<std::vector<Cell>> cells(ncell, std::vector<Cell>(nc));
  for (auto& row : cells)
    for (auto& cell : row) cell.metrics.resize(nm);
  SampleRow r;
  while (in.next(r)) {
    const std::size_t v = static_cast<std::size_t>(r.index % ncell);  // sample i is in cell i % (V G)
    for (std::size_t k = 0; k < nc; ++k) {
      Cell& cell = cells[v][k];
      const ControllerRow& cr = r.controllers[k];
      ++cell.runs;
      if (cr.succeeded()) ++cell.successes;
      if (!cr.completed()) continue;
      ++cell.completed;
      for (std::size_t m = 0; m < nm; ++m) cell.metrics[m].push_back(cr.metrics[m]);
    }
  }
  const auto num = [](double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); };

  ordered_json out;
  out["key"] = sweep.key;
  out["values"] = sweep.values;
  if (sweep.grid()) out["grid"] = {{"key", sweep.grid_key}, {"values", sweep.grid_values}};
  out["margin_success"] = kMarginSuccess;
  ordered_json ctrls = ordered_json::object();
  for (std::size_t k = 0; k < nc; ++k) {
    ordered_json per_value = ordered_json::array(), per_grid = ordered_json::array();
    ordered_json margin, first_failing, margin_lower;
    for (std::size_t g = 0; g < ng; ++g) {
      margin = first_failing = margin_lower = nullptr;
      bool holding = true, holding_lower = true;
      for (std::size_t v = 0; v < nv; ++v) {  // in the file's order, the mildest first: the margin walks it
        Cell& cell = cells[g * nv + v][k];
        const auto [lo, hi] = wilson_interval_95(cell.successes, cell.runs);
        const double rate =
            cell.runs ? static_cast<double>(cell.successes) / static_cast<double>(cell.runs) : std::nan("");
        ordered_json e;
        e["value"] = sweep.values[v];
        if (sweep.grid()) e["grid_value"] = sweep.grid_values[g];
        e["runs"] = cell.runs;
        e["completed"] = cell.completed;
        e["successes"] = cell.successes;
        e["success_rate"] = num(rate);
        e["success_wilson95"] = {lo, hi};
        ordered_json pm = ordered_json::object();
        for (std::size_t m = 0; m < nm; ++m) {
          auto& xs = cell.metrics[m];
          std::sort(xs.begin(), xs.end());
          pm[ms.names[m]] = {{"p50", num(percentile(xs, 0.50))}, {"p95", num(percentile(xs, 0.95))}};
        }
        e["metrics"] = pm;
        per_value.push_back(e);
        if (holding && cell.runs > 0 && rate >= kMarginSuccess) {
          margin = {{"value", sweep.values[v]}, {"success_rate", rate}, {"success_wilson95", {lo, hi}}};
        } else if (holding) {
          holding = false;
          first_failing = {{"value", sweep.values[v]}, {"success_rate", num(rate)}, {"success_wilson95", {lo, hi}}};
        }
        if (holding_lower && cell.runs > 0 && lo >= kMarginSuccess)
          margin_lower = sweep.values[v];
        else
          holding_lower = false;
      }
      if (sweep.grid())
        per_grid.push_back({{"grid_value", sweep.grid_values[g]},
                            {"margin", margin},
                            {"first_failing", first_failing},
                            {"margin_wilson_lower", margin_lower}});
    }
    ordered_json c;
    c["per_value"] = per_value;
    if (sweep.grid()) {
      c["per_grid_value"] = per_grid;  // the margin along the sweep's key at each grid value
    } else {
      c["margin"] = margin;                // null: the first (mildest) value already fails
      c["first_failing"] = first_failing;  // null: every value holds (the margin is at least the largest)
      c["margin_wilson_lower"] = margin_lower;
    }
    ctrls[in.controllers()[k]] = c;
  }
  out["controllers"] = ctrls;
  return out;
}

std::string margin_text(const nlohmann::ordered_json& c) {
  const auto& m = c["margin"];
  const auto& f = c["first_failing"];
  if (m.is_null())
    return fmt::format("none (fails at the first value, {:.4g} success)",
                       f["success_rate"].is_number() ? f["success_rate"].get<double>() : std::nan(""));
  std::string s =
      fmt::format("{:g} ({:.1f}% [{:.1f}, {:.1f}])", m["value"].get<double>(), 100 * m["success_rate"].get<double>(),
                  100 * m["success_wilson95"][0].get<double>(), 100 * m["success_wilson95"][1].get<double>());
  s += f.is_null() ? ", holds at every value" : fmt::format(", first below at {:g}", f["value"].get<double>());
  return s;
}

std::string sweep_table_text(const nlohmann::ordered_json& sweep) {
  std::string s = fmt::format(
      "Sweep of {}{}: success (completed, contact valid) with Wilson 95% interval; p50 / p95 of "
      "max |e| over joints 1..4 (rad, completed runs)\n",
      sweep["key"].get<std::string>(),
      sweep.contains("grid") ? " at each " + sweep["grid"]["key"].get<std::string>() : std::string());
  const bool grid = sweep.contains("grid");
  const std::string grid_key = grid ? sweep["grid"]["key"].get<std::string>() : "";
  for (const auto& [name, c] : sweep["controllers"].items()) {
    s += fmt::format("{}:\n  {:>12} {:>9} {:>8} {:>17} {:>11} {:>11}\n", name, "value", "completed", "success",
                     "wilson95", "p50 max|e|", "p95 max|e|");
    std::size_t row = 0;
    for (const auto& e : c["per_value"]) {
      if (grid && row++ % sweep["values"].size() == 0)
        s += fmt::format("  {} = {:g}:\n", grid_key, e["grid_value"].get<double>());
      double p50 = std::nan(""), p95 = std::nan("");
      // A single step's max |e| per joint, or a walk's max over the joints (its metric set's).
      const auto& metrics = e["metrics"];
      std::vector<std::string> names;
      for (int j = 0; j < 4; ++j) names.push_back(fmt::format("max_abs_error[{}]", j));
      if (!metrics.contains(names[0])) names = {"max_abs_error_rad"};
      for (const std::string& n : names) {
        if (!metrics.contains(n)) continue;
        const auto& m = metrics[n];
        if (m["p50"].is_number())
          p50 = std::isnan(p50) ? m["p50"].get<double>() : std::max(p50, m["p50"].get<double>());
        if (m["p95"].is_number())
          p95 = std::isnan(p95) ? m["p95"].get<double>() : std::max(p95, m["p95"].get<double>());
      }
      const auto& w = e["success_wilson95"];
      s += fmt::format("  {:>12.4g} {:>9} {:>7.1f}% [{:>6.1f}, {:>6.1f}] {:>11.4g} {:>11.4g}\n",
                       e["value"].get<double>(),
                       fmt::format("{}/{}", e["completed"].get<std::uint64_t>(), e["runs"].get<std::uint64_t>()),
                       e["success_rate"].is_number() ? 100 * e["success_rate"].get<double>() : std::nan(""),
                       100 * w[0].get<double>(), 100 * w[1].get<double>(), p50, p95);
    }
    if (!grid) {
      s += "  margin (the last value, mildest first, with >= 95% success): " + margin_text(c) + "\n";
      continue;
    }
    for (const auto& m : c["per_grid_value"])
      s += fmt::format("  margin at {} = {:g} (the last value, mildest first, with >= 95% success): {}\n", grid_key,
                       m["grid_value"].get<double>(), margin_text(m));
  }
  return s;
}

}  // namespace biped::campaign
