// A tuning's folder (biped tune): summary.json's tune section, every
// evaluation of history.csv (up to ViewOptions::max_history) for the
// convergence plot and the table, and pareto.csv's front with two or more objectives.
#include <fmt/format.h>

#include "biped/io/output.hpp"
#include "page_data.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {

// A table as {"columns", "data" (column-major), "rows", "total", "link"}.
Json table_json(const Ctx& c, const fs::path& file, std::size_t max_rows) {
  CsvSpec spec;
  spec.required = {"evaluation", "feasible"};
  spec.text = {"why", "check"};
  spec.finite = {"evaluation"};
  spec.max_rows = max_rows;
  const CsvTable tab = read_csv_table(file, spec);
  Json cols = Json::array(), data = Json::array();
  for (std::size_t i = 0; i < tab.names.size(); ++i) {
    if (tab.names[i] == "check") continue;  // the resume chain: nothing to show
    cols.push_back(tab.names[i]);
    if (tab.names[i] == "why") {
      Json a = Json::array();
      for (const auto& s : tab.text[i]) a.push_back(s.substr(0, 300));
      data.push_back(a);
    } else {
      data.push_back(series(tab.num[i], nullptr, 7));
    }
  }
  Json j;
  j["columns"] = cols;
  j["data"] = data;
  j["rows"] = tab.rows;
  j["total"] = tab.rows_total;
  j["link"] = link(c, file);
  j["file"] = io::display_path(file.filename());
  return j;
}

}  // namespace

Json tune_data(const Ctx& c) {
  const fs::path summary_path = c.dir / "summary.json";
  const Json summary = read_summary(summary_path);
  if (!summary.contains("tune") || !summary["tune"].is_object())
    throw ViewError(io::display_path(summary_path) + ": no 'tune' section (not a tuning's summary)");
  const Json& t = summary["tune"];
  Json d;
  d["kind"] = "tune";
  d["title"] = fmt::format("tuning of {} ({}, {} evaluations)", str_at(t, "controller", "?"),
                           str_at(t, "algorithm", "?"), t.contains("evaluations") ? t["evaluations"].dump() : "?");
  Json tj;
  for (const char* k :
       {"file",       "controller",  "algorithm",    "seed",      "budget",  "population",  "generations",
        "robots",     "robot_seed",  "evaluations",  "status",    "threads", "wall_time_s", "objectives",
        "parameters", "constraints", "initial_cost", "best_cost", "initial", "best"})
    tj[k] = t.contains(k) ? t[k] : Json(nullptr);
  tj["history"] = table_json(c, c.dir / "history.csv", c.opt.max_history);
  std::error_code ec;
  if (fs::exists(c.dir / "pareto.csv", ec)) tj["pareto"] = table_json(c, c.dir / "pareto.csv", c.opt.max_history);
  if (fs::exists(c.dir / "best.yaml", ec)) {
    tj["best_yaml"] = link(c, c.dir / "best.yaml");
    tj["best_command"] = "biped run " + shell_quote(fs::absolute(c.dir / "best.yaml").lexically_normal().string());
  }
  d["tune"] = tj;
  return d;
}

}  // namespace biped::view
