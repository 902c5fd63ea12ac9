#pragma once
// `biped view DIR`: one self-contained HTML page (data, uPlot and the page's
// own script inlined; no network) for any output folder of biped: a run or
// reproduce (single step), a walk (one controller or several), a Monte Carlo
// campaign, a tuning, a comparison (docs/OUTPUTS.md, "biped view").
// The kind comes from the folder's manifest (io::folder_owner) and its files;
// the series are decimated for display and the page links the full CSVs.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace biped::view {

// A folder or file the page cannot be made from: not biped's, unfinished,
// a truncated or edited CSV. what() names the path (io::display_path); exit 2.
class ViewError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ViewOptions {
  // Recorded samples shown per page, shared by its controllers (each gets at
  // least kMinPointsPerController); the rest are in the CSVs the page links.
  std::size_t max_points = 8000;
  std::size_t max_samples = 5000;   // campaign samples shipped for histograms and the sample table
  std::size_t max_history = 20000;  // tuning evaluations shipped
};
inline constexpr std::size_t kMinPointsPerController = 1000;

// The page's data (the JSON the page's script reads) for the folder dir, with
// links to its files relative to the folder `page_dir` the page is written in.
// Throws ViewError.
nlohmann::ordered_json folder_data(const std::filesystem::path& dir, const std::filesystem::path& page_dir,
                                   const ViewOptions& o = {});

// The whole HTML text of the page for `data` (folder_data's): every string of
// the data is escaped for its place (no markup or script from a name).
std::string page_html(const nlohmann::ordered_json& data);

// folder_data + page_html written to `out` (io::write_file_atomic: never half a
// page under its name); a page inside dir is added to dir's manifest. Returns
// the page's size in bytes. ViewError (exit 2), io::OutputError (exit 3).
std::size_t write_view(const std::filesystem::path& dir, const std::filesystem::path& out, const ViewOptions& o = {});

}  // namespace biped::view
