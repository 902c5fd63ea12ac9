// A campaign's statistics: percentiles, Wilson intervals, the per-controller tallies, the summary and its table.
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

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// Splits a CSV line into out, reusing its strings (a campaign file is read row

namespace {
// A statistic that is not defined (NaN) is null, in memory as in the file.
nlohmann::ordered_json defined_or_null(double v) {
  return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
}

// The reduction shared by the in-memory and the file statistics, so both give
// the same bits: a column of completed runs' values in index order.
nlohmann::ordered_json metric_statistics(std::vector<double> v) {
  const std::size_t n = v.size();
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = n ? sum / static_cast<double>(n) : std::nan("");
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  // A spread needs two runs: with one, std and the interval are not defined (null).
  const double sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : std::nan("");
  std::sort(v.begin(), v.end());
  nlohmann::ordered_json ci = nullptr;
  if (n > 1) {
    const double half = 1.96 * sd / std::sqrt(static_cast<double>(n));
    ci = {mean - half, mean + half};
  }
  return {{"mean", defined_or_null(mean)},
          {"std", defined_or_null(sd)},
          {"p5", defined_or_null(percentile(v, 0.05))},
          {"p50", defined_or_null(percentile(v, 0.50))},
          {"p95", defined_or_null(percentile(v, 0.95))},
          {"min", n ? nlohmann::ordered_json(v.front()) : nlohmann::ordered_json(nullptr)},
          {"max", n ? nlohmann::ordered_json(v.back()) : nlohmann::ordered_json(nullptr)},
          {"ci95", ci}};
}

// One controller's counts and its first kFailedListed failures.
struct ControllerTally {
  const MetricSet* set = nullptr;
  std::uint64_t runs = 0, completed = 0, contact_ok = 0;
  nlohmann::ordered_json failed = nlohmann::ordered_json::array();
  void add(std::uint64_t index, const ControllerRow& cr) {
    ++runs;
    if (cr.succeeded()) ++contact_ok;
    if (cr.completed()) {
      ++completed;
      return;
    }
    if (failed.size() < kFailedListed)
      failed.push_back({{"index", index}, {"status", cr.status}, {"reason", cr.reason}});
  }
  // column(m): metric m over the completed runs, in index order.
  nlohmann::ordered_json json(const std::function<std::vector<double>(int)>& column) const {
    nlohmann::ordered_json e;
    e["runs"] = runs;
    e["completed"] = completed;
    e["failures"] = runs - completed;
    e["contact_valid_fraction"] =
        runs ? nlohmann::ordered_json(static_cast<double>(contact_ok) / static_cast<double>(runs)) : nullptr;
    // The success rate: completed (every step of a walk) with the stance contact valid throughout.
    const auto [lo, hi] = wilson_interval_95(contact_ok, runs);
    e["success"] = {
        {"definition", "completed with the stance contact valid throughout"},
        {"count", contact_ok},
        {"fraction", runs ? nlohmann::ordered_json(static_cast<double>(contact_ok) / static_cast<double>(runs))
                          : nlohmann::ordered_json(nullptr)},
        {"wilson95", runs ? nlohmann::ordered_json({lo, hi}) : nlohmann::ordered_json(nullptr)}};
    nlohmann::ordered_json mj;
    for (std::size_t m = 0; m < set->size(); ++m) mj[set->names[m]] = metric_statistics(column(static_cast<int>(m)));
    e["metrics"] = mj;
    e["failed"] = failed;
    e["failed_not_listed"] = runs - completed - failed.size();
    return e;
  }
};

// Doubles appended to an unnamed temporary file and read back once: one
// metric column of a samples.csv without holding the other columns.
class ColumnSpill {
 public:
  explicit ColumnSpill(const std::filesystem::path& dir) : dir_(dir) {
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd_ < 0) {  // no O_TMPFILE on this file system: a named file, unlinked at once
      std::string name = (dir / ".biped-column.XXXXXX").string();
      fd_ = ::mkostemp(name.data(), O_CLOEXEC);
      if (fd_ < 0) throw io::OutputError(dir, "cannot create a temporary file for the statistics", errno);
      ::unlink(name.c_str());
    }
  }
  ~ColumnSpill() { ::close(fd_); }
  ColumnSpill(const ColumnSpill&) = delete;
  ColumnSpill& operator=(const ColumnSpill&) = delete;
  void push(double v) {
    buf_.push_back(v);
    if (buf_.size() == 4096) flush();
  }
  std::vector<double> read_all() {
    flush();
    std::vector<double> v(count_);
    const std::size_t bytes = v.size() * sizeof(double);
    std::size_t got = 0;
    while (got < bytes) {
      const ssize_t n = ::pread(fd_, reinterpret_cast<char*>(v.data()) + got, bytes - got, static_cast<off_t>(got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw io::OutputError(dir_, "cannot read back a temporary file of the statistics", n < 0 ? errno : EIO);
      got += static_cast<std::size_t>(n);
    }
    return v;
  }

 private:
  void flush() {
    const char* p = reinterpret_cast<const char*>(buf_.data());
    std::size_t left = buf_.size() * sizeof(double);
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw io::OutputError(dir_, "cannot write a temporary file of the statistics", errno);
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    count_ += buf_.size();
    buf_.clear();
  }
  std::filesystem::path dir_;
  int fd_ = -1;
  std::vector<double> buf_;
  std::uint64_t count_ = 0;
};
}  // namespace

std::pair<double, double> wilson_interval_95(std::uint64_t successes, std::uint64_t n) {
  if (n == 0) return {0.0, 1.0};
  const double z = 1.959963984540054, nn = static_cast<double>(n), p = static_cast<double>(successes) / nn;
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z * z / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

nlohmann::ordered_json summary_statistics(const std::vector<std::string>& controllers,
                                          const std::vector<SampleRow>& rows, const MetricSet& set) {
  nlohmann::ordered_json j;
  j["samples"] = rows.size();
  j["metric_set"] = set.kind == MetricSetKind::Walking ? "walking" : "single_step";
  nlohmann::ordered_json cj = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < controllers.size(); ++k) {
    ControllerTally tally;
    tally.set = &set;
    for (const auto& r : rows) tally.add(r.index, r.controllers.at(k));
    cj[controllers[k]] = tally.json([&](int m) {
      std::vector<double> v;
      for (const auto& r : rows)
        if (r.controllers[k].completed()) v.push_back(r.controllers[k].metrics[m]);
      return v;
    });
  }
  j["controllers"] = cj;
  return j;
}

nlohmann::ordered_json summary_statistics_csv(const std::filesystem::path& path) {
  SamplesReader in(path);
  const std::size_t nc = in.controllers().size();
  const MetricSet& set = in.metrics();
  const std::size_t nm = set.size();
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::vector<ControllerTally> tally(nc);
  for (auto& t : tally) t.set = &set;
  std::vector<std::unique_ptr<ColumnSpill>> spill;
  for (std::size_t i = 0; i < nc * nm; ++i) spill.push_back(std::make_unique<ColumnSpill>(dir));
  std::uint64_t samples = 0;
  for (SampleRow r; in.next(r);) {
    ++samples;
    for (std::size_t k = 0; k < nc; ++k) {
      const ControllerRow& cr = r.controllers[k];
      tally[k].add(r.index, cr);
      if (cr.completed())
        for (std::size_t m = 0; m < nm; ++m) spill[k * nm + m]->push(cr.metrics[m]);
    }
  }
  nlohmann::ordered_json j;
  j["samples"] = samples;
  j["metric_set"] = set.kind == MetricSetKind::Walking ? "walking" : "single_step";
  nlohmann::ordered_json cj = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < nc; ++k)
    cj[in.controllers()[k]] = tally[k].json([&](int m) {
      auto& s = spill[k * nm + static_cast<std::size_t>(m)];
      std::vector<double> v = s->read_all();
      s.reset();  // its descriptor and file go now
      return v;
    });
  j["controllers"] = cj;
  return j;
}

nlohmann::ordered_json campaign_summary_json(const CampaignMeta& meta, std::size_t controller_count,
                                             const nlohmann::ordered_json& statistics) {
  using nlohmann::ordered_json;
  ordered_json j;
  ordered_json c;
  c["status"] = meta.status;
  c["file"] = meta.file;
  c["file_path"] = meta.file_path;
  c["file_sha256"] = meta.file_sha256;
  c["name"] = meta.name;
  c["runs"] = meta.runs;
  c["seed"] = meta.seed;
  c["shard"] = meta.shard;
  c["samples_done"] = meta.samples_done;
  c["samples_total"] = meta.samples_total;
  c["threads"] = meta.threads;
  c["engine"] = meta.engine;
  c["wall_time_s"] = meta.wall_time_s;
  const double t = meta.wall_time_s > 0 ? meta.wall_time_s : std::nan("");
  c["runs_per_s"] = static_cast<double>(meta.samples_done) / t;
  c["controller_runs_per_s"] = static_cast<double>(meta.samples_done * controller_count) / t;
  ordered_json d = ordered_json::array();
  for (std::size_t i = 0; i < meta.value_paths.size(); ++i)
    d.push_back({{"path", meta.value_paths[i]},
                 {"distribution", i < meta.value_distributions.size() ? meta.value_distributions[i] : ""}});
  c["distributions"] = d;
  if (!meta.overrides.empty()) c["overrides"] = meta.overrides;  // only when given: summaries without are unchanged
  j["campaign"] = c;
  j["build"] = io::build_info();
  j["statistics"] = statistics;
  return j;
}

std::string statistics_table_text(const nlohmann::ordered_json& st) {
  std::string s;
  auto num = [](const nlohmann::ordered_json& v) {
    return v.is_number() ? fmt::format("{:11.4g}", v.get<double>()) : fmt::format("{:>11}", "-");
  };
  if (st.value("samples", std::uint64_t{0}) == 0) return "no samples: no statistics\n";
  for (auto it = st["controllers"].begin(); it != st["controllers"].end(); ++it) {
    const auto& e = it.value();
    const auto completed = e["completed"].get<std::uint64_t>();
    const auto& cf = e["contact_valid_fraction"];
    s += fmt::format("{}: {} runs, {} completed, {} failed, contact valid in {}\n", it.key(),
                     e["runs"].get<std::uint64_t>(), completed, e["failures"].get<std::uint64_t>(),
                     cf.is_number() ? fmt::format("{:.1f}%", 100.0 * cf.get<double>()) : std::string("-"));
    if (const auto& w = e["success"]["wilson95"]; w.is_array())
      s += fmt::format("  success (completed, contact valid): {:.1f}%, Wilson 95% interval [{:.1f}%, {:.1f}%]\n",
                       100.0 * e["success"]["fraction"].get<double>(), 100.0 * w[0].get<double>(),
                       100.0 * w[1].get<double>());
    if (completed < 2)
      s += fmt::format("  ({} completed run{}: std and the 95% interval need at least 2; shown as -)\n", completed,
                       completed == 1 ? "" : "s");
    s += fmt::format("  {:<18} {:>11} {:>11} {:>11} {:>11} {:>11}\n", "metric", "mean", "std", "p5", "p50", "p95");
    for (auto m = e["metrics"].begin(); m != e["metrics"].end(); ++m)
      s += fmt::format("  {:<18} {} {} {} {} {}\n", m.key(), num(m.value()["mean"]), num(m.value()["std"]),
                       num(m.value()["p5"]), num(m.value()["p50"]), num(m.value()["p95"]));
  }
  return s;
}

}  // namespace biped::campaign
