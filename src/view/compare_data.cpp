// A comparison's folder (biped compare): benchmark.json's three tables (single
// step, walking, campaign rows) for the sortable benchmark table, and each
// campaign's sub-folder DIR/<name>_mc/ as a campaign (success rates, histograms).
#include <fmt/format.h>

#include "biped/io/output.hpp"
#include "page_data.hpp"

namespace biped::view {
namespace fs = std::filesystem;

Json compare_data(const Ctx& c) {
  const fs::path file = c.dir / "benchmark.json";
  const Json bench = read_summary(file);
  Json d;
  d["kind"] = "compare";
  Json cj;
  std::size_t rows = 0;
  for (const char* k : {"rows", "walking_rows", "campaign_rows"}) {
    if (bench.contains(k) && !bench[k].is_array())
      throw ViewError(fmt::format("{}: '{}' is not an array", io::display_path(file), k));
    cj[k] = bench.contains(k) ? bench[k] : Json::array();
    rows += cj[k].size();
  }
  if (rows == 0) throw ViewError(io::display_path(file) + ": no rows (not a comparison's benchmark?)");
  d["title"] = fmt::format("comparison ({} row{})", rows, rows == 1 ? "" : "s");
  cj["link"] = link(c, file);
  std::error_code ec;
  if (fs::exists(c.dir / "benchmark.md", ec)) cj["markdown"] = link(c, c.dir / "benchmark.md");
  // The campaigns' sub-folders, as the manifest lists them.
  Json camps = Json::array();
  for (const auto& f : io::read_manifest(c.dir).files) {
    if (f.size() < 2 || f.back() != '/' || f.find('/') != f.size() - 1 || f == "../" || f == "./") continue;
    const fs::path sub = c.dir / f.substr(0, f.size() - 1);
    if (!fs::exists(sub / "samples.csv", ec)) continue;
    Json one = campaign_data(c, sub);
    one["folder"] = f;
    camps.push_back(std::move(one));
  }
  cj["campaigns"] = camps;
  d["compare"] = cj;
  return d;
}

}  // namespace biped::view
