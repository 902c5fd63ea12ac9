// samples.csv: its header, its rows (%.17g: every double reads back exactly) and its bounded reader.
#include "biped/campaign/campaign.hpp"

#include "biped/scenario/describe.hpp"
#include "biped/scenario/set.hpp"
#include "biped/sim/batch.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include "biped/io/output.hpp"
#include "biped/io/yaml_read.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"

namespace biped::campaign {

namespace {
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += (ch == '\n' || ch == '\r') ? ' ' : ch;
  }
  return q + "\"";
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace
// by row, millions of times: no allocation per field once the first row is read).
void split_csv_line(const std::string& line, std::vector<std::string>& out) {
  std::size_t n = 0;
  auto field = [&]() -> std::string& {
    if (n == out.size()) out.emplace_back();
    std::string& f = out[n++];
    f.clear();
    return f;
  };
  std::string* cur = &field();
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          *cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        *cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      cur = &field();
    } else {
      *cur += ch;
    }
  }
  out.resize(n);
}

std::string samples_csv_header(const std::vector<std::string>& paths, const std::vector<std::string>& controllers,
                               const MetricSet& set) {
  std::string s = "index";
  for (const auto& p : paths) s += "," + csv_field(p);
  for (const auto& c : controllers) {
    s += "," + csv_field(c + ".status");
    for (const auto& m : set.names) s += "," + csv_field(c + "." + m);
    s += "," + csv_field(c + ".contact_valid") + "," + csv_field(c + ".reason");
  }
  return s + "\n";
}

std::string samples_csv_row(const SampleRow& r) {
  std::string s = std::to_string(r.index);
  for (double v : r.values) s += "," + g17(v);
  for (const auto& cr : r.controllers) {
    s += "," + csv_field(cr.status);
    for (double m : cr.metrics) s += "," + g17(m);
    s += cr.contact_valid ? ",1," : ",0,";
    s += csv_field(cr.reason);
  }
  return s + "\n";
}

std::string samples_csv(const std::vector<std::string>& paths, const std::vector<std::string>& controllers,
                        const std::vector<SampleRow>& rows, const MetricSet& set) {
  std::string s = samples_csv_header(paths, controllers, set);
  for (const auto& r : rows) {
    for (const auto& cr : r.controllers)
      if (cr.metrics.size() != set.size())
        throw std::logic_error(
            fmt::format("samples_csv: sample {} has {} metrics, the set {}", r.index, cr.metrics.size(), set.size()));
    s += samples_csv_row(r);
  }
  return s;
}

namespace {
// A line of samples.csv is a few hundred bytes per controller: one of more than
// this is not one biped wrote, and reading it must not take unbounded memory.
constexpr std::size_t kMaxSamplesLine = 1u << 20;

// std::getline with that bound. False at the end of the file; `cut` is set when
// the line ended at the end of the file without a newline.
bool read_bounded_line(std::istream& in, std::string& line, bool& cut, const std::filesystem::path& path,
                       std::size_t lineno) {
  line.clear();
  cut = false;
  char buf[4096];
  for (;;) {
    in.getline(buf, sizeof buf);
    const auto n = static_cast<std::size_t>(in.gcount());  // counts the newline when one ended the line
    const bool newline = in.good();
    line.append(buf, newline ? n - 1 : n);
    if (line.size() > kMaxSamplesLine)
      throw std::invalid_argument(fmt::format("{}:{}: a line of more than {} bytes: not a samples.csv biped wrote",
                                              io::display_path(path), lineno, kMaxSamplesLine));
    if (newline) return true;
    if (in.eof()) {
      cut = true;
      return !line.empty();
    }
    in.clear();  // failbit: the buffer filled before the newline; read on
  }
}
}  // namespace

SamplesReader::SamplesReader(const std::filesystem::path& path, bool tolerate_truncated_tail)
    : path_(path), tolerate_tail_(tolerate_truncated_tail) {
  const std::string file = io::display_path(path);
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(st)) throw std::invalid_argument(file + ": is a directory, not a file");
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw std::invalid_argument(file + ": is not a regular file (a device, pipe or socket cannot be an input)");
  in_.open(path, std::ios::binary);
  if (!in_)
    throw std::invalid_argument(fmt::format("{}: cannot open ({})", file, std::strerror(errno ? errno : ENOENT)));
  bool cut = false;
  if (!read_bounded_line(in_, header_, cut, path, 1) || cut)
    throw std::invalid_argument(file + ":1: no header line (empty or cut short)");
  bytes_ = header_.size() + 1;
  split_csv_line(header_, head_);
  if (head_[0] != "index")
    throw std::invalid_argument(fmt::format("{}:1: column 1: must be 'index', got '{}'", file, head_[0]));
  std::size_t col = 1;
  // A controller's group starts "<c>.status,<c>.<first metric of a set>": that set's columns follow.
  auto set_at = [&](std::size_t i) -> std::pair<std::string, const MetricSet*> {
    const auto& h = head_[i];
    if (h.size() < 7 || h.compare(h.size() - 7, 7, ".status") != 0 || i + 1 >= head_.size()) return {};
    const std::string c = h.substr(0, h.size() - 7);
    const std::string& next = head_[i + 1];
    if (next.size() <= c.size() + 1 || next.compare(0, c.size() + 1, c + ".") != 0) return {};
    const MetricSet* set = metric_set_starting_with(next.substr(c.size() + 1));
    if (!set || i + 3 + set->size() > head_.size()) return {};
    return {c, set};
  };
  auto group_at = [&](std::size_t i) { return set_at(i).first; };
  for (; col < head_.size() && group_at(col).empty(); ++col) value_paths_.push_back(head_[col]);
  if (col < head_.size()) metrics_ = set_at(col).second;
  for (; col < head_.size(); col += 3 + metrics_->size()) {
    const auto [c, set] = set_at(col);
    if (c.empty() || set != metrics_)
      throw std::invalid_argument(fmt::format("{}:1: column {} ('{}'): expected <controller>.status{}", file, col + 1,
                                              head_[col],
                                              c.empty() ? "" : " with the metrics of the first controller"));
    controllers_.push_back(c);
  }
  if (controllers_.empty()) throw std::invalid_argument(file + ":1: no <controller>.status column");
}

std::string SamplesReader::where(std::size_t column) const {
  return fmt::format("{}:{}: column {} ('{}')", io::display_path(path_), lineno_, column + 1,
                     column < head_.size() ? head_[column] : "");
}

double SamplesReader::number(const std::string& s, std::size_t column, bool must_be_finite) const {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || std::isspace(static_cast<unsigned char>(s[0])) || end != s.c_str() + s.size())
    throw std::invalid_argument(fmt::format("{}: not a number: '{}'", where(column), s));
  if (errno == ERANGE && std::isinf(v))  // we write "inf" for an infinity, never an overflowing literal
    throw std::invalid_argument(fmt::format("{}: out of the range of a double: '{}'", where(column), s));
  if (must_be_finite && !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("{}: a completed run's metric must be a finite number, got '{}'", where(column), s));
  return v;
}

bool SamplesReader::next(SampleRow& r, std::string* text) {
  for (;;) {
    bool cut = false;
    if (!read_bounded_line(in_, line_, cut, path_, lineno_ + 1)) return false;
    ++lineno_;
    if (cut) {  // no newline after it: the writer was stopped in the middle of the line
      if (tolerate_tail_) return false;
      throw std::invalid_argument(
          fmt::format("{}:{}: the last line has no newline: the file was cut short", io::display_path(path_), lineno_));
    }
    bytes_ += line_.size() + 1;
    if (!line_.empty()) break;
  }
  split_csv_line(line_, fields_);
  const auto& f = fields_;
  if (f.size() != head_.size())
    throw std::invalid_argument(
        fmt::format("{}:{}: {} fields, the header has {}", io::display_path(path_), lineno_, f.size(), head_.size()));
  errno = 0;
  char* end = nullptr;
  const unsigned long long index = std::strtoull(f[0].c_str(), &end, 10);
  if (f[0].empty() || f[0].find_first_not_of("0123456789") != std::string::npos || errno == ERANGE)
    throw std::invalid_argument(fmt::format("{}: not a sample index (an integer in 0..2^64-1): '{}'", where(0), f[0]));
  r.index = index;
  r.values.clear();
  r.controllers.clear();
  std::size_t i = 1;
  for (std::size_t p = 0; p < value_paths_.size(); ++p, ++i) r.values.push_back(number(f[i], i, false));
  for (std::size_t k = 0; k < controllers_.size(); ++k) {
    ControllerRow cr;
    if (f[i].empty()) throw std::invalid_argument(where(i) + ": empty status");
    cr.status = f[i++];
    cr.metrics.resize(metrics_->size());
    for (double& m : cr.metrics) m = number(f[i], i, cr.completed()), ++i;
    if (f[i] != "0" && f[i] != "1")
      throw std::invalid_argument(fmt::format("{}: must be 0 or 1, got '{}'", where(i), f[i]));
    cr.contact_valid = f[i++] == "1";
    cr.reason = f[i++];
    r.controllers.push_back(std::move(cr));
  }
  // A sampled value is NaN only in a sample whose scenario could not be drawn (no run completed).
  const bool any_completed =
      std::any_of(r.controllers.begin(), r.controllers.end(), [](const auto& c) { return c.completed(); });
  for (std::size_t p = 0; p < r.values.size(); ++p)
    if (!std::isfinite(r.values[p]) && (any_completed || !std::isnan(r.values[p])))
      throw std::invalid_argument(
          fmt::format("{}: a sampled value must be a finite number, got '{}'", where(p + 1), f[p + 1]));
  if (text) *text = line_;
  return true;
}

SamplesTable read_samples_csv(const std::filesystem::path& path) {
  SamplesReader in(path);
  SamplesTable t{in.value_paths(), in.controllers(), {}, &in.metrics()};
  for (SampleRow r; in.next(r);) t.rows.push_back(r);
  return t;
}

}  // namespace biped::campaign
