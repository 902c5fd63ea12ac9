// A single step's folder (biped run, reproduce, mc --sample): one track per
// controller of summary.json, from its <controller>.csv. The CSV holds the
// relative angles q; the stick figure is the nominal robot's forward
// kinematics (scenario.resolved.yaml, else the paper's), stance foot at the origin.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>

#include "biped/io/output.hpp"
#include "biped/model/defaults.hpp"
#include "biped/model/model.hpp"
#include "biped/model/relative.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "page_data.hpp"
#include "track.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {

struct Robot {
  ModelParams model = ModelParams::paper();
  double mu = defaults::kFriction;
  std::string note;  // what the stick figure is
};

Robot nominal_robot(const fs::path& dir) {
  Robot r;
  const fs::path yaml = dir / "scenario.resolved.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(yaml, ec)) {
    r.note = "the paper's robot (no scenario.resolved.yaml)";
    return r;
  }
  try {
    const Scenario sc = io::scenario_from_yaml(YAML::LoadFile(yaml.string()), yaml.string());
    r.model = sc.model;
    r.mu = sc.sim.contact.mu;
    r.note = "the nominal robot of scenario.resolved.yaml";
  } catch (const std::exception& e) {
    r.note = fmt::format("the paper's robot ({}: {})", io::display_path(yaml), e.what());
  }
  return r;
}

const Point kPoints[] = {Point::StanceFoot, Point::StanceKnee, Point::Hip,
                         Point::TorsoTop,   Point::SwingKnee,  Point::SwingFoot};

// A column that is zero at every sample carries nothing (s of CTC, Upsilon_hat without an observer).
bool all_zero(const std::vector<double>& v) {
  for (double x : v)
    if (x != 0 && !std::isnan(x)) return false;
  return true;
}

Json controller_track(const Ctx& c, const std::string& name, const Json& entry, const Model& model,
                      std::size_t budget) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw ViewError(fmt::format("{}: controller name {} is not a file name", io::display_path(c.dir / "summary.json"),
                                io::display_path(name)));
  const fs::path csv = c.dir / (name + ".csv");
  CsvSpec spec;
  spec.required = {"t",   "q0",  "q1", "q2", "q3", "q4", "qd1",   "qd2",
                   "qd3", "qd4", "u1", "u2", "u3", "u4", "grf_x", "grf_y"};
  spec.finite = {"t"};
  spec.time_column = true;
  const CsvTable tab = read_csv_table(csv, spec);
  if (tab.rows == 0) throw ViewError(io::display_path(csv) + ": no samples (only the header)");
  std::size_t stride = 1;
  const auto rows = decimated_rows(tab.rows, budget, {}, &stride);

  Json tr = track_header(name, entry);
  tr["t"] = series(tab.col("t"), &rows, 9);
  // The stick figure from q (non-finite q: no figure at that sample).
  Json pos = Json::object();
  std::vector<Json> xs(6, Json::array()), ys(6, Json::array());
  for (std::size_t r : rows) {
    Vec5 q;
    for (int j = 0; j < 5; ++j) q[j] = tab.col(fmt::format("q{}", j))[r];
    const Vec5 theta = to_absolute(q);
    for (std::size_t p = 0; p < 6; ++p) {
      const Vec2 xy = model.position(kPoints[p], theta);
      xs[p].push_back(rounded(xy[0], 6));
      ys[p].push_back(rounded(xy[1], 6));
    }
  }
  for (std::size_t p = 0; p < 6; ++p) pos[kPointNames[p]] = Json::array({xs[p], ys[p]});
  tr["pos"] = pos;

  Json s = Json::object();
  for (int j = 1; j <= 4; ++j) {
    const auto q = tab.col(fmt::format("q{}", j)), qd = tab.col(fmt::format("qd{}", j));
    std::vector<double> e(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) e[i] = q[i] - qd[i];
    s[fmt::format("q{}", j)] = series(q, &rows);
    s[fmt::format("qd{}", j)] = series(qd, &rows);
    s[fmt::format("e{}", j)] = series(tab.has(fmt::format("e{}", j)) ? tab.col(fmt::format("e{}", j)) : e, &rows);
    s[fmt::format("u{}", j)] = series(tab.col(fmt::format("u{}", j)), &rows);
    for (const char* opt : {"s", "ups", "ups_hat"}) {
      const std::string col = fmt::format("{}{}", opt, j);
      if (tab.has(col) && !all_zero(tab.col(col))) s[col] = series(tab.col(col), &rows);
    }
  }
  s["grf_x"] = series(tab.col("grf_x"), &rows);
  s["grf_y"] = series(tab.col("grf_y"), &rows);
  tr["series"] = s;
  tr["impacts"] = Json::array();
  tr["data"] = decimation_note(link(c, csv), io::display_path(csv.filename()), tab.rows, rows.size(), stride);
  return tr;
}

}  // namespace

Json run_data(const Ctx& c) {
  const fs::path summary_path = c.dir / "summary.json";
  const Json summary = read_summary(summary_path);
  if (!summary.contains("controllers") || !summary["controllers"].is_object() || summary["controllers"].empty())
    throw ViewError(io::display_path(summary_path) + ": no 'controllers' object (not a run's summary)");
  const Robot robot = nominal_robot(c.dir);
  std::optional<Model> model;
  try {
    model.emplace(robot.model);
  } catch (const std::exception& e) {
    throw ViewError(
        fmt::format("{}: the robot is not valid ({})", io::display_path(c.dir / "scenario.resolved.yaml"), e.what()));
  }
  const std::size_t n = summary["controllers"].size();
  const std::size_t budget = std::max(kMinPointsPerController, c.opt.max_points / n);
  Json tracks = Json::array();
  for (const auto& [name, entry] : summary["controllers"].items())
    tracks.push_back(controller_track(c, name, entry, *model, budget));

  Json d;
  d["kind"] = "run";
  d["title"] =
      fmt::format("{} ({} mode, single step)", str_at(summary, "scenario", "run"), str_at(summary, "mode", "?"));
  Json robot_j;
  robot_j["mu"] = robot.mu;
  robot_j["single_step"] = true;
  robot_j["figure"] = robot.note;
  robot_j["tracks"] = tracks;
  d["robot"] = robot_j;
  return d;
}

}  // namespace biped::view
