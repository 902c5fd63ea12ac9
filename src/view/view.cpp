// biped view: which kind of folder DIR is (its manifest, io::folder_owner),
// its data (one builder per kind), and the page: the template with uPlot,
// the page's CSS and scripts and the data inlined, written atomically.
#include "biped/view/view.hpp"

#include <fmt/format.h>

#include "assets.hpp"
#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "biped/scenario/results.hpp"
#include "page_data.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {

// The page's scripts, in the order they run (each defines what the next ones use).
const char* const kScripts[] = {"util.js",     "plots.js",         "robot.js",     "player.js", "tables.js",
                                "run_page.js", "campaign_page.js", "tune_page.js", "main.js"};

Json kind_data(const Ctx& c) {
  const std::string shown = io::display_path(c.dir);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(c.dir, ec))) throw ViewError(shown + ": no such folder");
  if (!fs::is_directory(fs::status(c.dir, ec))) throw ViewError(shown + ": not a folder");
  const io::FolderOwner o = io::folder_owner(c.dir);
  if (!o.ours)
    throw ViewError(shown +
                    ": not an output folder of biped (no .biped-outputs.json, summary.json or benchmark.json): "
                    "nothing to view");
  if (!o.unfinished.empty())
    throw ViewError(fmt::format("{}: holds {}: finish it (`biped {} --resume {}`), then view it", shown,
                                o.description(), o.kind == io::FolderKind::Campaign ? "mc" : "tune", shown));
  switch (o.kind) {
    case io::FolderKind::Run:
      if (!walk_folders(c.dir).empty()) return walk_data(c);
      if (fs::exists(c.dir / "summary.json", ec)) {
        if (const Json s = read_summary(c.dir / "summary.json"); s.contains("tracking") && s.contains("steps"))
          throw ViewError(io::display_path(c.dir / "run.csv") +
                          ": missing (a walk's summary.json without its samples)");
        return run_data(c);
      }
      throw ViewError(fmt::format("{}: holds {} but no summary.json nor run.csv (an unfinished run?): nothing to view",
                                  shown, o.description()));
    case io::FolderKind::Campaign: {
      Json d;
      d["kind"] = "campaign";
      d["campaign"] = campaign_data(c, c.dir);
      d["title"] = fmt::format("Monte Carlo campaign {}", d["campaign"]["name"].get<std::string>());
      return d;
    }
    case io::FolderKind::Tune: return tune_data(c);
    case io::FolderKind::Compare: return compare_data(c);
    case io::FolderKind::Design:
      // A design folder holds the gait and a ready walk, not a motion: the walk's page is the design's.
      throw ViewError(
          fmt::format("{}: a gait design (biped design) holds no motion to view: walk it, then view the "
                      "walk: `biped run {} --out WALK && biped view WALK`",
                      shown, io::display_path(c.dir / "walk.yaml")));
  }
  throw ViewError(shown + ": an unknown kind of folder");
}

// Text inside <script type="application/json">: JSON with '<', '>', '&' as \u escapes
// (valid JSON still; no "</script>" or "<!--" can end or change the element).
std::string script_safe_json(const Json& j) {
  const std::string raw = io::json_text(j, -1);
  std::string out;
  out.reserve(raw.size() + raw.size() / 64);
  for (char ch : raw) {
    if (ch == '<')
      out += "\\u003c";
    else if (ch == '>')
      out += "\\u003e";
    else if (ch == '&')
      out += "\\u0026";
    else
      out += ch;
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += ch;
    }
  }
  return o;
}

// Replaces the one {{KEY}} of the template.
void fill(std::string& page, const std::string& key, const std::string& value) {
  const std::string mark = "{{" + key + "}}";
  const auto at = page.find(mark);
  if (at == std::string::npos) throw std::logic_error("biped view: the page template has no " + mark);
  page.replace(at, mark.size(), value);
}

}  // namespace

Json folder_data(const fs::path& dir, const fs::path& page_dir, const ViewOptions& o) {
  Ctx c{dir, page_dir, o};
  Json d = kind_data(c);
  Json page;
  page["folder"] = io::display_path(dir);
  page["command"] = io::read_manifest(dir).command;
  page["biped"] = io::build_info();
  page["max_points"] = o.max_points;
  d["page"] = page;
  return d;
}

std::string page_html(const Json& data) {
  std::string page = assets::get("page.html");
  // The title's text is the folder's data: escaped, and invalid UTF-8 already replaced by json_text.
  const std::string title =
      nlohmann::json::parse(io::json_text(Json(data.value("title", std::string("biped"))))).get<std::string>();
  fill(page, "TITLE", html_escape("biped view: " + title));
  fill(page, "STYLE", assets::get("uPlot.min.css") + "\n" + assets::get("page.css"));
  fill(page, "DATA", script_safe_json(data));
  std::string scripts = "<script>\n" + assets::get("uPlot.iife.min.js") + "\n</script>\n";
  for (const char* s : kScripts) scripts += fmt::format("<script>\n// {}\n{}\n</script>\n", s, assets::get(s));
  fill(page, "SCRIPTS", scripts);
  return page;
}

std::size_t write_view(const fs::path& dir, const fs::path& out, const ViewOptions& o) {
  const fs::path page_dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  const std::string html = page_html(folder_data(dir, page_dir, o));
  io::prepare_output_dir(page_dir);
  std::error_code ec;
  // A page inside the folder is one of its files: the next run there removes a stale one.
  if (fs::equivalent(page_dir, dir, ec)) io::record_outputs(dir, {out.filename().string()});
  io::write_file_atomic(out, html);
  return html.size();
}

}  // namespace biped::view
