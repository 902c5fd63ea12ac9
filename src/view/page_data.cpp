#include "page_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "biped/io/output.hpp"

namespace biped::view {
namespace fs = std::filesystem;

namespace {
fs::path absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : a;
}
}  // namespace

std::string link(const Ctx& c, const fs::path& target) {
  fs::path rel = absolute_normal(target).lexically_relative(absolute_normal(c.page_dir));
  if (rel.empty()) rel = absolute_normal(target);
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  // A relative link starts with "./": a first segment such as "javascript:x" is then a path.
  if (!rel.is_absolute() && rel.string().rfind("..", 0) != 0) out = "./";
  for (const unsigned char ch : rel.generic_string()) {
    if (std::isalnum(ch) || ch == '-' || ch == '_' || ch == '.' || ch == '~' || ch == '/') {
      out += static_cast<char>(ch);
    } else {
      out += '%';
      out += hex[ch >> 4];
      out += hex[ch & 15];
    }
  }
  std::error_code ec;
  if (fs::is_directory(target, ec) && out.back() != '/') out += '/';  // a folder's listing, not a file
  return out;
}

Json rounded(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  if (v == 0) return 0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return std::strtod(buf, nullptr);
}

Json series(const std::vector<double>& v, const std::vector<std::size_t>* rows, int digits) {
  Json a = Json::array();
  if (rows) {
    for (std::size_t r : *rows) a.push_back(rounded(v[r], digits));
  } else {
    for (double x : v) a.push_back(rounded(x, digits));
  }
  return a;
}

std::vector<std::size_t> decimated_rows(std::size_t n, std::size_t budget,
                                        const std::vector<const std::vector<double>*>& breaks, std::size_t* stride) {
  const std::size_t k = budget == 0 || n <= budget ? 1 : (n + budget - 1) / budget;
  if (stride) *stride = k;
  std::vector<char> keep(n, 0);
  for (std::size_t i = 0; i < n; i += k) keep[i] = 1;
  if (n) keep[n - 1] = 1;
  for (const auto* b : breaks)
    for (std::size_t i = 1; i < n && b; ++i)
      if ((*b)[i] != (*b)[i - 1]) keep[i - 1] = keep[i] = 1;
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) rows.push_back(i);
  return rows;
}

Json decimation_note(const std::string& file_link, const std::string& file_shown, std::size_t total, std::size_t shown,
                     std::size_t stride) {
  Json j;
  j["file"] = file_shown;
  j["link"] = file_link;
  j["rows"] = total;
  j["shown"] = shown;
  j["stride"] = stride;
  return j;
}

Json read_summary(const fs::path& file) {
  const std::string where = io::display_path(file);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) throw ViewError(where + ": missing (the run did not finish?)");
  if (!fs::is_regular_file(fs::status(file, ec))) throw ViewError(where + ": not a regular file");
  if (fs::file_size(file, ec) > (256u << 20)) throw ViewError(where + ": larger than 256 MB, not a summary");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ViewError(where + ": cannot open");
  Json j;
  try {
    j = Json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ViewError(fmt::format("{}: invalid JSON ({})", where, e.what()));
  }
  if (!j.is_object()) throw ViewError(where + ": not a JSON object");
  return j;
}

std::string str_at(const Json& j, const char* key, const std::string& fallback) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : fallback;
}

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
    return std::isalnum(ch) || ch == '/' || ch == '.' || ch == '_' || ch == '-' || ch == '+' || ch == ':' || ch == '=';
  }) && s[0] != '-';
  if (plain) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::vector<fs::path> walk_folders(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "run.csv", ec)) return {dir};
  std::vector<fs::path> subs;
  for (const auto& f : io::read_manifest(dir).files)
    if (f.size() > 1 && f.back() == '/' && f.find('/') == f.size() - 1 && f != "../" && f != "./") {
      const fs::path sub = dir / f.substr(0, f.size() - 1);
      if (fs::exists(sub / "run.csv", ec)) subs.push_back(sub);
    }
  return subs;
}

}  // namespace biped::view
