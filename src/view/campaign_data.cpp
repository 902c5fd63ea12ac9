// A Monte Carlo campaign's folder (biped mc, mc-merge; compare's <name>_mc/):
// the success rates and statistics of summary.json (over every sample) and
// the first ViewOptions::max_samples rows of samples.csv (read by the
// campaign's own checked reader) for the histograms and the sample table.
#include <fmt/format.h>

#include <cmath>
#include <map>
#include <regex>

#include "biped/campaign/campaign.hpp"
#include "biped/io/output.hpp"
#include "page_data.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {

// DIR/sample_K/ folders holding a run (`biped mc FILE --sample K --out DIR/sample_K`): K -> link.
Json sample_runs(const Ctx& c, const fs::path& dir) {
  Json runs = Json::object();
  static const std::regex re("^sample_([0-9]{1,19})$");
  std::error_code ec;
  std::size_t seen = 0;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator() && seen < 100000;
       it.increment(ec), ++seen) {
    const std::string n = it->path().filename().string();
    std::smatch m;
    if (!std::regex_match(n, m, re) || !it->is_directory(ec)) continue;
    if (!fs::exists(it->path() / "summary.json", ec)) continue;
    const bool page = fs::exists(it->path() / "view.html", ec);
    runs[m[1].str()] = link(c, page ? it->path() / "view.html" : it->path());
  }
  return runs;
}

Json samples(const Ctx& c, const fs::path& dir, std::uint64_t total) {
  const fs::path file = dir / "samples.csv";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw ViewError(io::display_path(file) + ": missing (not a finished campaign?)");
  Json idx = Json::array(), values = Json::array(), by = Json::object();
  std::vector<std::string> statuses{"completed"};
  std::map<std::string, int> status_code{{"completed", 0}};
  std::size_t shown = 0;
  try {
    campaign::SamplesReader in(file);
    const auto& paths = in.value_paths();
    const auto& ctrls = in.controllers();
    const auto& set = in.metrics();
    // Sampled values only while they stay small (the command reproduces any sample).
    const bool with_values = paths.size() * c.opt.max_samples <= 200000;
    std::vector<Json> vals(with_values ? paths.size() : 0, Json::array());
    struct Cols {
      Json status = Json::array(), contact = Json::array(), reason = Json::object();
      std::vector<Json> m;
    };
    std::vector<Cols> cols(ctrls.size());
    for (auto& cc : cols) cc.m.assign(set.size(), Json::array());
    campaign::SampleRow row;
    while (shown < c.opt.max_samples && in.next(row)) {
      idx.push_back(row.index);
      for (std::size_t p = 0; p < vals.size(); ++p) vals[p].push_back(rounded(row.values[p], 6));
      for (std::size_t k = 0; k < ctrls.size(); ++k) {
        const auto& cr = row.controllers[k];
        auto [it, added] = status_code.emplace(cr.status, static_cast<int>(statuses.size()));
        if (added) statuses.push_back(cr.status);
        cols[k].status.push_back(it->second);
        cols[k].contact.push_back(cr.contact_valid ? 1 : 0);
        if (!cr.reason.empty()) cols[k].reason[std::to_string(row.index)] = cr.reason.substr(0, 400);
        for (std::size_t m = 0; m < set.size(); ++m) cols[k].m[m].push_back(rounded(cr.metrics[m], 5));
      }
      ++shown;
    }
    Json mets = Json::array();
    for (const auto& mi : set.metrics)
      mets.push_back(Json{{"name", mi.name}, {"unit", mi.unit}, {"log", mi.log_scale}});
    for (std::size_t k = 0; k < ctrls.size(); ++k) {
      Json j;
      j["status"] = cols[k].status;
      j["contact_valid"] = cols[k].contact;
      j["reason"] = cols[k].reason;
      j["metrics"] = Json::array();
      for (auto& m : cols[k].m) j["metrics"].push_back(std::move(m));
      by[ctrls[k]] = j;
    }
    Json s;
    s["paths"] = paths;
    if (with_values) s["values"] = vals;
    s["metrics"] = mets;
    s["controllers"] = ctrls;
    s["by_controller"] = by;
    s["statuses"] = statuses;
    s["index"] = idx;
    s["shown"] = shown;
    s["total"] = total;
    s["link"] = link(c, file);
    s["file"] = io::display_path(file.lexically_relative(c.dir));
    return s;
  } catch (const ViewError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ViewError(e.what());
  }
}

}  // namespace

Json campaign_data(const Ctx& c, const fs::path& dir) {
  const fs::path summary_path = dir / "summary.json";
  const Json summary = read_summary(summary_path);
  if (!summary.contains("campaign") || !summary["campaign"].is_object() || !summary.contains("statistics") ||
      !summary["statistics"].is_object())
    throw ViewError(io::display_path(summary_path) + ": no 'campaign' and 'statistics' (not a campaign's summary)");
  const Json& camp = summary["campaign"];
  const Json& stats = summary["statistics"];
  Json d;
  d["name"] = str_at(camp, "name", "campaign");
  d["status"] = str_at(camp, "status", "?");
  d["file"] = str_at(camp, "file");
  d["metric_set"] = str_at(stats, "metric_set", "single_step");
  for (const char* k : {"runs", "seed", "samples_done", "wall_time_s", "runs_per_s"})
    d[k] = camp.contains(k) ? camp[k] : Json(nullptr);
  d["engine"] = str_at(camp, "engine");
  d["distributions"] = camp.contains("distributions") ? camp["distributions"] : Json::array();
  // Per controller: the success rate and the statistics over every sample.
  Json ctrls = Json::array();
  if (stats.contains("controllers") && stats["controllers"].is_object())
    for (const auto& [name, e] : stats["controllers"].items()) {
      Json j;
      j["name"] = name;
      for (const char* k : {"runs", "completed", "failures", "contact_valid_fraction", "success", "metrics"})
        j[k] = e.is_object() && e.contains(k) ? e[k] : Json(nullptr);
      ctrls.push_back(j);
    }
  d["controllers"] = ctrls;
  const std::uint64_t total = camp.contains("samples_done") && camp["samples_done"].is_number_unsigned()
                                  ? camp["samples_done"].get<std::uint64_t>()
                                  : 0;
  d["samples"] = samples(c, dir, total);
  // The command that reruns sample {K} as a normal run, into DIR/sample_{K}/ (which the next `biped view` links).
  const std::string file = str_at(camp, "file_path", str_at(camp, "file"));
  const fs::path abs_dir = fs::absolute(dir).lexically_normal();
  std::string cmd = "biped mc " + shell_quote(file.empty() ? "FILE" : file);
  if (camp.contains("runs") && camp["runs"].is_number()) cmd += " --runs " + camp["runs"].dump();
  if (camp.contains("seed") && camp["seed"].is_number()) cmd += " --seed " + camp["seed"].dump();
  cmd += " --sample {K} --out " + shell_quote((abs_dir / "sample_").string()) + "{K}";
  d["command"] = cmd;
  d["sample_runs"] = sample_runs(c, dir);
  return d;
}

}  // namespace biped::view
