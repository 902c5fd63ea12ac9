// A walk's folder (biped walk --out, mc --sample of a walking campaign): one
// track per walk, from DIR/run.csv or each DIR/<name>/run.csv (several
// controllers, or --compare-blend's before/ and after/). run.csv holds the
// world positions of the stick figure; q_ref = q - y, e = y.
#include <fmt/format.h>

#include <cmath>

#include "biped/io/output.hpp"
#include "biped/model/defaults.hpp"
#include "page_data.hpp"
#include "track.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {

// steps.csv whole (a few hundred rows at most), every column, numbers to 5 digits.
Json steps_table(const Ctx& c, const fs::path& file) {
  CsvSpec spec;
  spec.required = {"step", "t_start", "duration"};
  spec.text = {"liftoff_cause"};
  spec.finite = {"step", "t_start"};
  const CsvTable tab = read_csv_table(file, spec);
  Json cols = Json::array(), data = Json::array();
  for (std::size_t i = 0; i < tab.names.size(); ++i) {
    cols.push_back(tab.names[i]);
    if (!tab.text[i].empty() || tab.num[i].empty()) {
      Json a = Json::array();
      for (const auto& s : tab.text[i]) a.push_back(s);
      data.push_back(a);
    } else {
      data.push_back(series(tab.num[i], nullptr, 5));
    }
  }
  Json j;
  j["columns"] = cols;
  j["data"] = data;  // column-major, like the series
  j["rows"] = tab.rows;
  j["link"] = link(c, file);
  return j;
}

Json walk_track(const Ctx& c, const fs::path& dir, std::size_t budget, double& mu, bool& double_support) {
  const fs::path summary_path = dir / "summary.json";
  const Json summary = read_summary(summary_path);
  if (!summary.contains("tracking") || !summary.contains("steps"))
    throw ViewError(io::display_path(summary_path) + ": not a walk's summary (no 'steps' and 'tracking')");
  if (const auto* m =
          summary.contains("contact") && summary["contact"].contains("mu") ? &summary["contact"]["mu"] : nullptr;
      m && m->is_number())
    mu = m->get<double>();

  const fs::path csv = dir / "run.csv";
  CsvSpec spec;
  spec.required = {"t", "step"};
  for (int j = 1; j <= 4; ++j)
    for (const char* p : {"q", "y", "u"}) spec.required.push_back(fmt::format("{}{}", p, j));
  for (const char* p : kPointNames)
    for (const char* xy : {"_x", "_y"}) spec.required.push_back(std::string(p) + xy);
  spec.required.push_back("grf_x");
  spec.required.push_back("grf_y");
  spec.finite = {"t", "step"};
  for (const char* p : kPointNames)
    for (const char* xy : {"_x", "_y"}) spec.finite.push_back(std::string(p) + xy);
  spec.time_column = true;
  const CsvTable tab = read_csv_table(csv, spec);
  if (tab.rows == 0) throw ViewError(io::display_path(csv) + ": no samples (only the header)");
  const bool ds = tab.has("double_support") && tab.has("front_grf_x") && tab.has("front_grf_y");
  double_support = double_support || ds;

  std::size_t stride = 1;
  std::vector<const std::vector<double>*> breaks{&tab.col("step")};
  if (ds) breaks.push_back(&tab.col("double_support"));
  const auto rows = decimated_rows(tab.rows, budget, breaks, &stride);

  const std::string name = str_at(summary, "controller_name", dir.filename().string());
  Json tr = track_header(dir == c.dir ? name : dir.filename().string(), summary);
  tr["t"] = series(tab.col("t"), &rows, 9);
  tr["step"] = series(tab.col("step"), &rows);
  Json pos = Json::object();
  for (const char* p : kPointNames)
    pos[p] =
        Json::array({series(tab.col(std::string(p) + "_x"), &rows), series(tab.col(std::string(p) + "_y"), &rows)});
  tr["pos"] = pos;
  Json s = Json::object();
  for (int j = 1; j <= 4; ++j) {
    const auto& q = tab.col(fmt::format("q{}", j));
    const auto& y = tab.col(fmt::format("y{}", j));
    std::vector<double> ref(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) ref[i] = q[i] - y[i];
    s[fmt::format("q{}", j)] = series(q, &rows);
    s[fmt::format("qd{}", j)] = series(ref, &rows);
    s[fmt::format("e{}", j)] = series(y, &rows);
    s[fmt::format("u{}", j)] = series(tab.col(fmt::format("u{}", j)), &rows);
  }
  s["grf_x"] = series(tab.col("grf_x"), &rows);
  s["grf_y"] = series(tab.col("grf_y"), &rows);
  if (ds) {
    s["front_grf_x"] = series(tab.col("front_grf_x"), &rows);
    s["front_grf_y"] = series(tab.col("front_grf_y"), &rows);
    tr["ds"] = series(tab.col("double_support"), &rows);
  }
  tr["series"] = s;
  // The touchdowns: the first sample of every new step (its time is the impact's), or with
  // double support the start of the double support that ended the step (the step changes at the lift-off).
  Json impacts = Json::array();
  const auto& step = tab.col("step");
  const auto& t = tab.col("t");
  const std::vector<double>* dsc = ds ? &tab.col("double_support") : nullptr;
  std::size_t ds_start = 0;
  for (std::size_t i = 1; i < tab.rows; ++i) {
    if (dsc && (*dsc)[i] != 0 && (*dsc)[i - 1] == 0) ds_start = i;
    if (step[i] == step[i - 1]) continue;
    const bool ended_in_ds = dsc && (*dsc)[i - 1] != 0 && ds_start > 0;
    impacts.push_back(rounded(ended_in_ds ? t[ds_start] : t[i], 9));
  }
  tr["impacts"] = impacts;
  tr["data"] =
      decimation_note(link(c, csv), io::display_path(csv.lexically_relative(c.dir)), tab.rows, rows.size(), stride);
  std::error_code ec;
  if (fs::exists(dir / "steps.csv", ec)) tr["steps"] = steps_table(c, dir / "steps.csv");
  return tr;
}

}  // namespace

Json walk_data(const Ctx& c) {
  const auto dirs = walk_folders(c.dir);
  if (dirs.empty())
    throw ViewError(io::display_path(c.dir) + ": holds no run.csv, nor sub-folders of walks (not a walk's outputs?)");
  const std::size_t budget = std::max(kMinPointsPerController, c.opt.max_points / dirs.size());
  double mu = defaults::kFriction;
  bool ds = false;
  Json tracks = Json::array();
  for (const auto& d : dirs) tracks.push_back(walk_track(c, d, budget, mu, ds));
  Json d;
  d["kind"] = "walk";
  const Json first = read_summary(dirs.front() / "summary.json");
  d["title"] = fmt::format("{} ({} step{}, {} reference)", str_at(first, "scenario", "walk"),
                           first.contains("steps") && first["steps"].is_number() ? first["steps"].dump() : "?",
                           first.contains("steps") && first["steps"] == 1 ? "" : "s", str_at(first, "reference", "?"));
  Json robot;
  robot["mu"] = mu;
  robot["single_step"] = false;
  robot["double_support"] = ds;
  robot["figure"] = "the true robot's world positions recorded in run.csv";
  robot["tracks"] = tracks;
  d["robot"] = robot;
  return d;
}

}  // namespace biped::view
