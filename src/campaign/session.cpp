// A campaign's folder: the rows streamed to disk, the resume files, the summary written last.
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

FileAppender::FileAppender(const std::filesystem::path& path, std::uint64_t keep_bytes) : path_(path) {
  fd_ = keep_bytes ? ::open(path.c_str(), O_WRONLY | O_CLOEXEC)
                   : ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io::OutputError(path, keep_bytes ? "cannot open to append" : "cannot create", errno);
  if (keep_bytes && (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0)) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw io::OutputError(path, "cannot cut after its last complete line", err);
  }
}

FileAppender::~FileAppender() {
  if (fd_ < 0) return;
  try {
    flush();
  } catch (const io::OutputError&) {  // a destructor does not throw; close() reports
  }
  ::close(fd_);
}

void FileAppender::append(const std::string& text) {
  buf_ += text;
  if (buf_.size() >= (64u << 10)) flush();
}

void FileAppender::flush() {
  const char* p = buf_.data();
  std::size_t left = buf_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      buf_.clear();
      throw io::OutputError(path_, "cannot write", err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buf_.clear();
}

void FileAppender::close() {
  if (fd_ < 0) return;
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int err = errno;
    ::close(fd);
    throw io::OutputError(path_, "cannot write", err);
  }
  if (::close(fd) != 0) throw io::OutputError(path_, "cannot write", errno);
}

void clear_campaign_outputs(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const char* f : {kSamplesFile, kPartialSamplesFile, kSummaryFile, kResumeFile}) files.push_back(dir / f);
  for (const MetricSetKind kind : {MetricSetKind::SingleStep, MetricSetKind::Walking})
    for (const std::string& name : metric_set(kind).names)  // the figures' names (campaign_figures.cpp)
      for (const char* ext : {".png", ".svg", ".gp"}) files.push_back(dir / "figures" / (figure_stem(name) + ext));
  for (const char* f : {"fragility.dat", "fragility.gp", "fragility.png"}) files.push_back(dir / "figures" / f);
  for (const auto& f : files) {
    std::error_code ec;
    fs::remove(f, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
      throw io::OutputError(f, "cannot remove the old campaign output", ec.value());
  }
}

nlohmann::ordered_json read_json_file(const std::filesystem::path& path) {
  return parse_json_text(io::read_input_file(path), io::display_path(path));  // a regular file, bounded
}

nlohmann::ordered_json parse_json_text(const std::string& text, const std::string& file) {
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte counts from 1 and points at the last character read.
    const std::size_t at = std::min<std::size_t>(e.byte ? e.byte - 1 : 0, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n')
        ++line, column = 1;
      else
        ++column;
    }
    std::string why = e.what();
    if (const auto p = why.find(": ", why.find("column")); p != std::string::npos) why = why.substr(p + 2);
    throw std::invalid_argument(fmt::format("{}:{}:{}: not valid JSON: {}", file, line, column, why));
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range 406: a number beyond a double (1e309)
    std::string why = e.what();
    if (const auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
    throw std::invalid_argument(fmt::format("{}: not valid JSON: {}", file, why));
  }
}

namespace {
const nlohmann::ordered_json& json_at(const nlohmann::ordered_json& root, const std::string& key,
                                      const std::string& file, const char* want,
                                      bool (*ok)(const nlohmann::ordered_json&)) {
  const nlohmann::ordered_json* j = &root;
  for (std::size_t from = 0; from <= key.size();) {
    const std::size_t dot = std::min(key.find('.', from), key.size());
    const std::string part = key.substr(from, dot - from);
    if (!j->is_object() || !j->contains(part))
      throw std::invalid_argument(fmt::format("{}: {}: missing (expected {})", file, key, want));
    j = &(*j)[part];
    from = dot + 1;
  }
  if (!ok(*j)) {
    std::string got = io::json_text(*j, -1);
    if (got.size() > 60) got = got.substr(0, 57) + "...";
    throw std::invalid_argument(fmt::format("{}: {}: must be {}, got {}", file, key, want, got));
  }
  return *j;
}
}  // namespace

std::uint64_t json_u64(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  return json_at(root, key, file, "an unsigned integer",
                 [](const nlohmann::ordered_json& j) { return j.is_number_unsigned(); })
      .get<std::uint64_t>();
}

double json_double(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  return json_at(root, key, file, "a number", [](const nlohmann::ordered_json& j) { return j.is_number(); })
      .get<double>();
}

std::string json_string(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  return json_at(root, key, file, "a string", [](const nlohmann::ordered_json& j) { return j.is_string(); })
      .get<std::string>();
}

std::vector<std::string> json_strings(const nlohmann::ordered_json& root, const std::string& key,
                                      const std::string& file) {
  const nlohmann::ordered_json* j = &root;
  for (std::size_t from = 0; from <= key.size();) {  // absent: no strings
    const std::size_t dot = std::min(key.find('.', from), key.size());
    const std::string part = key.substr(from, dot - from);
    if (!j->is_object() || !j->contains(part)) return {};
    j = &(*j)[part];
    from = dot + 1;
  }
  const auto& a = json_at(root, key, file, "a list of strings", [](const nlohmann::ordered_json& v) {
    return v.is_array() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_string(); });
  });
  std::vector<std::string> out;
  for (const auto& e : a) out.push_back(e.get<std::string>());
  return out;
}

std::vector<double> json_numbers(const nlohmann::ordered_json& root, const std::string& key, const std::string& file) {
  const auto& a = json_at(root, key, file, "a non-empty list of numbers", [](const nlohmann::ordered_json& v) {
    return v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); });
  });
  std::vector<double> out;
  for (const auto& e : a) out.push_back(e.get<double>());
  return out;
}

std::string campaign_status(const std::filesystem::path& dir) {
  const auto path = dir / kSummaryFile;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return "";
  return json_string(read_json_file(path), "campaign.status", io::display_path(path));
}

nlohmann::ordered_json finish_campaign_dir(const std::filesystem::path& dir, const CampaignMeta& meta,
                                           std::size_t controller_count) {
  const auto partial = dir / kPartialSamplesFile, samples = dir / kSamplesFile;
  const auto statistics = summary_statistics_csv(partial);
  nlohmann::ordered_json sweep;
  if (meta.sweep.active()) sweep = sweep_statistics_csv(partial, meta.sweep);
  if (::rename(partial.c_str(), samples.c_str()) != 0)
    throw io::OutputError(samples, "cannot rename the finished rows into place", errno);
  auto summary = campaign_summary_json(meta, controller_count, statistics);
  if (meta.sweep.active()) summary["sweep"] = sweep;
  io::write_file_atomic(dir / kSummaryFile, io::json_text(summary) + "\n");
  return summary;
}

CampaignMeta campaign_meta(const Campaign& c, const std::string& file, const std::string& name, std::uint64_t runs,
                           const Shard& shard) {
  CampaignMeta meta;
  meta.file = file;
  meta.name = name;
  meta.runs = runs;
  meta.seed = c.seed;
  meta.shard = shard.text();
  meta.samples_total = shard.size(sample_count(c, runs));
  meta.value_paths = value_paths(c);
  if (c.sweep.active()) meta.value_distributions.push_back(fmt::format("sweep of {} values", c.sweep.values.size()));
  if (c.sweep.grid()) meta.value_distributions.push_back(fmt::format("grid of {} values", c.sweep.grid_values.size()));
  for (const auto& d : c.dists) meta.value_distributions.push_back(d.describe());
  meta.sweep = c.sweep;
  return meta;
}

std::string campaign_name(const Campaign& c) {
  return c.tree["name"] ? c.tree["name"].as<std::string>("campaign") : "campaign";
}

DirSession run_campaign_into_dir(const Campaign& c, CampaignMeta& meta, RunOptions ro, const std::filesystem::path& dir,
                                 std::uint64_t keep_bytes) {
  FileAppender rows(dir / kPartialSamplesFile, keep_bytes);
  if (keep_bytes == 0) rows.append(samples_csv_header(meta.value_paths, c.controllers, c.metrics()));
  rows.flush();
  ro.on_row = [&](const SampleRow& r) {
    rows.append(samples_csv_row(r));
    rows.flush();  // on disk as it finishes: a hard stop loses at most the rows in progress
  };
  DirSession s;
  s.run = run_campaign(c, ro);
  rows.close();
  meta.status = s.run.interrupted() ? "interrupted" : "complete";
  meta.samples_done = s.run.done;
  meta.threads = s.run.threads;
  meta.engine = s.run.in_lanes ? fmt::format("lanes{}", batch_width()) : "one_robot";
  meta.wall_time_s += s.run.wall_time_s;
  s.summary = finish_campaign_dir(dir, meta, c.controllers.size());
  return s;
}

}  // namespace biped::campaign
