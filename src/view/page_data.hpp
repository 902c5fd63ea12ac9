#pragma once
// What the builders of the page's data share (internal to src/view/): the
// folder being viewed, where the page goes (its links are relative to it),
// numbers rounded for display, the rows kept when decimating, summary.json.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "biped/view/view.hpp"
#include "csv_table.hpp"

namespace biped::view {

using Json = nlohmann::ordered_json;

struct Ctx {
  std::filesystem::path dir;       // the folder viewed
  std::filesystem::path page_dir;  // the folder the page is written in
  ViewOptions opt;
};

// A relative URL from the page to `target` (a file or folder), percent-encoded
// (a hostile name cannot become markup or a javascript: URL).
std::string link(const Ctx& c, const std::filesystem::path& target);

// v rounded to `digits` significant digits (the page shows no more); non-finite: null.
Json rounded(double v, int digits = 6);
// A column as a JSON array of rounded numbers at the given rows (all rows when `rows` is null).
Json series(const std::vector<double>& v, const std::vector<std::size_t>* rows = nullptr, int digits = 6);

// The rows shown of n recorded ones: every stride-th, the last, and both sides
// of every place where `breaks` changes value (an impact's step change, a
// double-support edge), so an impact is never averaged away. stride = ceil(n / budget).
std::vector<std::size_t> decimated_rows(std::size_t n, std::size_t budget,
                                        const std::vector<const std::vector<double>*>& breaks, std::size_t* stride);
// The page's note on the decimation of one table.
Json decimation_note(const std::string& file_link, const std::string& file_shown, std::size_t total, std::size_t shown,
                     std::size_t stride);

// dir/summary.json parsed (an object), or ViewError naming it.
Json read_summary(const std::filesystem::path& file);
// j[key] when it is a string, else fallback.
std::string str_at(const Json& j, const char* key, const std::string& fallback = "");

// s quoted for a POSIX shell (as is when it is made of safe characters).
std::string shell_quote(const std::string& s);

// The builders, one per kind of folder (their files: run_data.cpp ...).
Json run_data(const Ctx& c);   // single step: <controller>.csv + summary.json
Json walk_data(const Ctx& c);  // run.csv + steps.csv + summary.json, or DIR/<name>/ each
Json campaign_data(const Ctx& c, const std::filesystem::path& dir);  // samples.csv + summary.json
Json tune_data(const Ctx& c);                                        // history.csv + summary.json (+ pareto.csv)
Json compare_data(const Ctx& c);                                     // benchmark.json + <name>_mc/ folders

// The folder holds a walk (run.csv), or sub-folders of walks (the manifest's "NAME/" entries with a run.csv).
std::vector<std::filesystem::path> walk_folders(const std::filesystem::path& dir);

}  // namespace biped::view
