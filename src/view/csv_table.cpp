#include "csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "biped/io/output.hpp"
#include "biped/view/view.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// A whole cell as a number: "1.5", "nan", "-inf" yes; "1.5x" no; empty: NaN.
bool parse_number(const std::string& cell, double& v) {
  if (cell.empty()) {
    v = std::nan("");
    return true;
  }
  char* end = nullptr;
  v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

// What a cell looks like in a message: cut, and quoted like a path when it is not plain text.
std::string shown_cell(const std::string& cell) {
  return io::display_path(cell.size() > 40 ? cell.substr(0, 40) + "..." : cell);
}

}  // namespace

int CsvTable::index(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& CsvTable::col(const std::string& name) const {
  const int i = index(name);
  if (i < 0 || num[static_cast<std::size_t>(i)].size() != rows)
    throw ViewError(fmt::format("{}: no numeric column '{}'", io::display_path(path), name));
  return num[static_cast<std::size_t>(i)];
}

const std::vector<std::string>& CsvTable::text_col(const std::string& name) const {
  const int i = index(name);
  if (i < 0 || text[static_cast<std::size_t>(i)].size() != rows)
    throw ViewError(fmt::format("{}: no text column '{}'", io::display_path(path), name));
  return text[static_cast<std::size_t>(i)];
}

bool split_csv_fields(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        cell += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cell += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  out.push_back(std::move(cell));
  return !quoted;
}

CsvTable read_csv_table(const fs::path& path, const CsvSpec& spec) {
  const std::string where = io::display_path(path);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) throw ViewError(where + ": missing");
  if (!fs::is_regular_file(fs::status(path, ec))) throw ViewError(where + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ViewError(fmt::format("{}: cannot open ({})", where, std::strerror(errno)));
  CsvTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty() || line == "\r") throw ViewError(where + ": empty file (no header)");
  if (line.back() == '\r') line.pop_back();
  if (!split_csv_fields(line, t.names)) throw ViewError(where + ":1: the header has an unclosed quote");
  for (const auto& need : spec.required)
    if (!t.has(need)) throw ViewError(fmt::format("{}: missing column '{}'", where, need));
  const std::size_t n = t.names.size();
  std::vector<char> is_text(n), must_be_finite(n);
  for (std::size_t i = 0; i < n; ++i) {
    is_text[i] = contains(spec.text, t.names[i]);
    must_be_finite[i] = contains(spec.finite, t.names[i]);
  }
  t.num.assign(n, {});
  t.text.assign(n, {});
  const int ti = spec.time_column ? t.index("t") : -1;
  std::vector<std::string> f;
  for (std::size_t lineno = 2; std::getline(in, line); ++lineno) {
    if (in.eof()) throw ViewError(fmt::format("{}:{}: the last line has no newline (truncated file?)", where, lineno));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!split_csv_fields(line, f)) throw ViewError(fmt::format("{}:{}: an unclosed quote", where, lineno));
    if (f.size() != n)
      throw ViewError(fmt::format("{}:{}: {} fields, the header has {} (truncated file?)", where, lineno, f.size(), n));
    ++t.rows_total;
    if (spec.max_rows && t.rows >= spec.max_rows) continue;  // counted, not kept
    for (std::size_t i = 0; i < n; ++i) {
      if (is_text[i]) {
        t.text[i].push_back(f[i]);
        continue;
      }
      double v = 0;
      if (!parse_number(f[i], v))
        throw ViewError(
            fmt::format("{}:{}: column '{}' is not a number: {}", where, lineno, t.names[i], shown_cell(f[i])));
      if (must_be_finite[i] && !std::isfinite(v))
        throw ViewError(fmt::format("{}:{}: column '{}' must be a finite number, got {}", where, lineno, t.names[i],
                                    shown_cell(f[i])));
      t.num[i].push_back(v);
    }
    if (ti >= 0) {
      const auto& tc = t.num[static_cast<std::size_t>(ti)];
      if (tc.size() > 1 && tc.back() < tc[tc.size() - 2])
        throw ViewError(fmt::format("{}:{}: column 't' goes back in time: {} after {}", where, lineno,
                                    f[static_cast<std::size_t>(ti)], tc[tc.size() - 2]));
    }
    ++t.rows;
  }
  if (in.bad()) throw ViewError(fmt::format("{}: read error ({})", where, std::strerror(errno)));
  return t;
}

}  // namespace biped::view
