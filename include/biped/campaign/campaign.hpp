#pragma once
// Monte Carlo campaigns (docs/MONTE_CARLO.md): a scenario file whose numeric
// scalars may be distributions, plus a `campaign: {runs, seed}` section. Sample
// k is the scenario with every distribution replaced by a draw from a generator
// seeded from (seed, k) alone, so any sample can be rerun on its own, on any
// thread, shard or machine. Rows are streamed to samples.csv in index order and
// the summary is a pure function of that file (summary_statistics_csv), which is
// what makes shards mergeable, interrupted campaigns resumable, and results
// identical for every thread count, to the bit.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <span>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "biped/campaign/distribution.hpp"
#include "biped/campaign/metric_set.hpp"
#include "biped/scenario/schema_doc.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/sim/batch.hpp"
#include "biped/sim/scenario.hpp"

namespace biped::campaign {

// A sweep (`campaign.sweep: {key, values}`, src/campaign/sweep.cpp): the
// campaign's robots at each value of one number of the scenario. Sample i is
// robot k = i / V (its draws and noise streams those of sample k of the campaign
// without the sweep: common random numbers across the values) at value
// values[i % V]; a sweep of `runs` robots has runs * V samples. A grid
// (`grid: {key, values}` in the sweep) crosses it with a second key's G values:
// sample i is robot i / (V G) at cell c = i % (V G), values[c % V] and
// grid_values[c / V]; runs * V * G samples.
struct Sweep {
  std::string key;  // a number's path (sensing.delay_s), or a list's: every element set (sensing.counts_per_rev)
  std::vector<double> values;  // in the order of the file: the mildest first (the margin walks them in order)
  std::string grid_key;        // a grid's second key, and its values (empty: a sweep of one key)
  std::vector<double> grid_values;
  bool active() const { return !values.empty(); }
  bool grid() const { return !grid_values.empty(); }
  std::size_t cells() const { return values.size() * (grid() ? grid_values.size() : 1); }
};
inline constexpr std::size_t kMaxSweepValues = 100;

// A campaign samples a single-step scenario or, when the tree is a walking
// scenario (scenario/walk_scenario.hpp), a walk: each sample walks every
// controller on the same sampled robot.
struct Campaign {
  std::string source;  // file name, for messages
  YAML::Node tree;     // the scenario tree, `campaign:` removed, distributions kept
  bool walking = false;
  Scenario base;                    // the tree parsed once (sample 0); sample k sets its draws by path
  WalkScenario walk_base;           // the same, for a walking campaign
  std::vector<Distribution> dists;  // in document order
  std::uint64_t runs = 100;
  std::uint64_t seed = 1;
  std::vector<std::string> controllers;  // names, from sample 0
  Sweep sweep;
  const MetricSet& metrics() const { return metric_set(walking ? MetricSetKind::Walking : MetricSetKind::SingleStep); }
};

// Parses the `campaign:` section and every distribution, and checks that sample 0
// is a valid scenario (so structural mistakes stop everything before any run).
// Throws CampaignError listing every problem with its path.
Campaign campaign_from_yaml(const YAML::Node& root, const std::string& source = "<yaml>");
Campaign load_campaign_file(const std::filesystem::path& path);
// With `--set path=value` overrides applied to the file's tree first (as `biped run`
// applies them; a distribution's key set to a number is no longer drawn). Throws
// io::ScenarioError listing every bad override.
Campaign load_campaign_file(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// The scenario of sample `index` (and the values drawn, by path). Throws
// std::invalid_argument (io::ScenarioError) when the drawn values make it invalid.
Scenario sample_scenario(const Campaign& c, std::uint64_t index, std::vector<SampledValue>* values = nullptr);
// The same for a walking campaign.
WalkScenario sample_walk_scenario(const Campaign& c, std::uint64_t index, std::vector<SampledValue>* values = nullptr);

// The single-step metric names (metric_set(MetricSetKind::SingleStep).names).
const std::vector<std::string>& metric_names();  // "max_abs_error[0]", ..., "ankle_drift"

struct ControllerRow {
  std::string
      status;  // "completed", another RunStatus / WalkStatus, or "invalid" (the sample was not a valid scenario)
  std::string reason;           // empty when completed
  std::vector<double> metrics;  // the campaign's MetricSet, in order
  bool contact_valid = false;
  bool completed() const { return status == "completed"; }
  // Completed with the stance contact valid throughout: what a success rate counts.
  bool succeeded() const { return completed() && contact_valid; }
};

struct SampleRow {
  std::uint64_t index = 0;
  std::vector<double> values;              // one per distribution, in Campaign::dists order
  std::vector<ControllerRow> controllers;  // in Campaign::controllers order
};

// Runs one sample: scenario, run_scenario (or each controller's walk), metrics;
// trajectories are dropped here.
// `cache` (one per thread) reuses the reference table between samples that do
// not change the gait, the nominal model or the step; results do not depend on it.
SampleRow run_sample(const Campaign& c, std::uint64_t index, ReferenceCache* cache = nullptr);
// Whether run_campaign takes this campaign's samples four at a time, one per
// lane (sim/batch.hpp): a single-support campaign whose samples draw only
// uncertainty.* values (they share gait, nominal model, options and
// controllers), one trial, every controller one a batch runs, batch_enabled().
bool runs_in_lanes(const Campaign& c);

// What the groups of a lane campaign share, as they differ only in the true
// robot: the nominal model, the gait, the initial state and the controllers,
// built from the first valid sample (one per worker, like the ReferenceCache).
struct LaneShared {
  std::unique_ptr<Model> nominal;
  std::unique_ptr<ClockGait> gait;
  InitialState x0;
  std::vector<std::unique_ptr<Controller>> controllers;
};

// One sample of a group run in lanes: whether it ran there (a valid scenario;
// any other is run_sample's, which says why), its drawn values and one run per
// controller (simulate()'s bit for bit: status, reason, every metric).
struct LaneSample {
  bool in_lanes = false;
  std::vector<SampledValue> values;
  std::vector<BatchRunResult> runs;
};
// Runs samples `index` (at most batch_width()) of a campaign for which
// runs_in_lanes(c) is true, each controller on all of them at once, into out.
void run_samples_in_lanes(const Campaign& c, std::span<const std::uint64_t> index, ReferenceCache& cache,
                          LaneShared& shared, std::span<LaneSample> out);

struct Shard {
  std::uint64_t i = 0, n = 1;  // samples with index % n == i
  bool contains(std::uint64_t index) const { return index % n == i; }
  std::uint64_t size(std::uint64_t runs) const {
    return runs > i ? (runs - i - 1) / n + 1 : 0;
  }  // samples in this shard
  std::uint64_t index(std::uint64_t position) const {
    return i + position * n;
  }                          // the position-th sample of this shard
  std::string text() const;  // "i/N"
};
bool parse_shard(const std::string& text, Shard& out);  // "i/N", 0 <= i < N

// The largest campaign (campaign.runs, --runs). Nothing is allocated per sample
// up front, so this bounds the run time, not the memory.
inline constexpr std::uint64_t kMaxRuns = 1000000000ull;
// The keys of campaign: and the distributions, as `biped schema --section campaign` lists them.
std::string campaign_schema_markdown();
// Failed runs listed by index per controller in summary.json (all are counted;
// samples.csv has every one).
inline constexpr std::size_t kFailedListed = 100;

struct RunOptions {
  std::uint64_t runs = 0;  // 0: the campaign's
  unsigned threads = 1;
  Shard shard{};
  // The first `skip` samples of this shard are already done (a resumed campaign).
  std::uint64_t skip = 0;
  // Stop token: once it reads true, no worker starts another sample; the samples
  // in progress finish and are delivered, so what is done is a prefix of the shard.
  // An atomic<bool> is lock-free, so a signal handler may set it.
  const std::atomic<bool>* stop = nullptr;
  // Every finished row, in index order, called by one thread at a time (a worker).
  // Rows wait in a reorder buffer of at most kReorderWindow rows until the rows
  // before them are done. An exception thrown here stops the campaign and is
  // rethrown by run_campaign.
  std::function<void(const SampleRow&)> on_row;
  // Called from the coordinating thread about every 0.2 s and once at the end.
  std::function<void(std::uint64_t done, std::uint64_t total, double elapsed_s)> progress;
};
inline constexpr std::size_t kReorderWindow = 1024;

// Process-wide allocator setting for campaigns (glibc): every sample allocates
// and frees the same large buffers (recorded trajectories, reference, adaptive
// state); by default glibc hands them back to the kernel after each sample
// (munmap / madvise trimming) and faults the pages in again for the next,
// which was ~15% of a campaign's time. This keeps them in the heap (memory
// stays flat at the per-thread peak). The `biped` CLI calls it at startup (the
// single runs gain from it too); the benchmarks do the same. No-op without glibc.
void keep_buffers_in_heap();

struct CampaignRun {
  std::uint64_t done = 0;   // samples of this shard finished, `skip` included
  std::uint64_t total = 0;  // samples in this shard
  bool interrupted() const { return done < total; }
  unsigned threads = 0;      // worker threads that ran
  bool in_lanes = false;     // the samples ran four at a time (runs_in_lanes)
  std::string thread_error;  // why fewer threads than asked could be started (empty when all started)
  double wall_time_s = 0.0;
};

// A pool of worker threads taking the shard's samples in order from an atomic
// counter; rows reach on_row in index order, so the output does not depend on
// the thread count or the scheduling. Memory does not grow with the runs: no
// per-sample state is kept beyond the reorder buffer. When a thread cannot be
// created the campaign runs on those that were (thread_error says why); when
// none can, throws std::runtime_error.
CampaignRun run_campaign(const Campaign& c, const RunOptions& opt);

// Per controller: runs, completed, failures (all counted; the first
// kFailedListed listed in `failed` with index, status and reason, the rest
// counted in `failed_not_listed`), contact_valid fraction, the success rate
// (completed with contact valid) with its Wilson 95% interval, and for each
// metric over the completed runs mean, std (n-1), p5/p50/p95, min, max and the
// 95% CI of the mean. With no completed run every statistic is null; with one, std and
// ci95 are null (not defined). A pure function of the rows in index order.
nlohmann::ordered_json summary_statistics(const std::vector<std::string>& controllers,
                                          const std::vector<SampleRow>& rows,
                                          const MetricSet& metrics = metric_set(MetricSetKind::SingleStep));
// Splits one CSV line (RFC 4180 quoting) into out, reusing its strings: no
// allocation per field once the first row is read.
void split_csv_line(const std::string& line, std::vector<std::string>& out);
// Type-7 (linear interpolation) percentile, p in [0, 1], of values sorted
// ascending (NaN for none): the p5/p50/p95 of every summary.
double percentile(const std::vector<double>& sorted, double p);
// Wilson's score interval for `successes` of `n` at 95% (z = 1.959964); {0, 1} for n = 0.
std::pair<double, double> wilson_interval_95(std::uint64_t successes, std::uint64_t n);
// The same statistics, bit for bit, from a samples.csv (rows in index order),
// one column at a time: each completed metric column is spilled to an unnamed
// temporary file in the file's folder during one read, then loaded and reduced
// alone, so memory is one column of doubles, not the table.
nlohmann::ordered_json summary_statistics_csv(const std::filesystem::path& samples_csv);

// samples.csv: index, each sampled value by path, then per controller status,
// the metrics of the set (%.17g, so every double reads back exactly),
// contact_valid, reason. The first metric's name tells a reader the set.
std::string samples_csv_header(const std::vector<std::string>& value_paths, const std::vector<std::string>& controllers,
                               const MetricSet& metrics = metric_set(MetricSetKind::SingleStep));
std::string samples_csv_row(const SampleRow& row);
std::string samples_csv(const std::vector<std::string>& value_paths, const std::vector<std::string>& controllers,
                        const std::vector<SampleRow>& rows,
                        const MetricSet& metrics = metric_set(MetricSetKind::SingleStep));  // header + rows

// Reads a samples.csv row by row. Every problem throws std::invalid_argument
// naming the file, line and column: a bad header, a field count, an index that
// is not a plain integer, a number that does not parse or overflows, a
// non-finite metric of a completed run (a failed run's metrics may be NaN or
// infinite, they are never used), a contact_valid other than 0/1.
class SamplesReader {
 public:
  // tolerate_truncated_tail: a last line without its newline (a process killed
  // while writing it) is not a row and not an error; complete_bytes() then says
  // where the complete lines end.
  explicit SamplesReader(const std::filesystem::path& path, bool tolerate_truncated_tail = false);
  const std::vector<std::string>& value_paths() const { return value_paths_; }
  const std::vector<std::string>& controllers() const { return controllers_; }
  const MetricSet& metrics() const { return *metrics_; }
  const std::string& header() const { return header_; }  // the first line, without the newline
  // The next row (and its text, without the newline); false at the end.
  bool next(SampleRow& row, std::string* text = nullptr);
  std::uint64_t line_number() const { return lineno_; }
  std::uint64_t complete_bytes() const { return bytes_; }

 private:
  std::string where(std::size_t column) const;
  double number(const std::string& s, std::size_t column, bool must_be_finite) const;
  std::filesystem::path path_;
  std::ifstream in_;
  bool tolerate_tail_;
  std::string header_, line_;
  std::vector<std::string> head_, fields_, value_paths_, controllers_;
  const MetricSet* metrics_ = nullptr;
  std::uint64_t lineno_ = 1, bytes_ = 0;
};
struct SamplesTable {
  std::vector<std::string> value_paths;
  std::vector<std::string> controllers;
  std::vector<SampleRow> rows;
  const MetricSet* metrics = &metric_set(MetricSetKind::SingleStep);
};
// The whole file in memory (tests and small files; campaigns stream).
SamplesTable read_samples_csv(const std::filesystem::path& path);

// samples.csv's value columns: the sweep's key and its grid's (when there are), then each distribution's path.
std::vector<std::string> value_paths(const Campaign& c);
// The samples of a campaign of `runs` robots: runs, times the sweep's cells.
std::uint64_t sample_count(const Campaign& c, std::uint64_t runs);
// A sweep's sample `index`: its robot (index itself without a sweep), and its
// cell's values set in the scenario described by body (the problems appended; the
// values, the sweep's first, inserted at the front of *values when given).
std::uint64_t sweep_robot(const Sweep& s, std::uint64_t index);
void set_sweep_cell(const Sweep& s, std::uint64_t index, const schema::Body& body, std::vector<SampledValue>* values,
                    std::vector<std::string>& problems);
// Sets the sweep's key to value in the scenario described by body ("" when set,
// else the problem): a number, or every element of a list of numbers.
std::string set_sweep_value(const schema::Body& body, const std::string& key, double value);
// Per sweep value (samples.csv's first value column) and controller: runs,
// completed runs, successes, the success rate with its Wilson 95% interval and the p50/p95 of
// every metric over the completed runs, in the file's order of the values
// (the mildest first); per controller the robustness margin (the last value v
// of that order such that the success rate is >= 95% at v and at every value
// before it; null when the first value fails), with its interval, the first
// failing value, and the same margin on the Wilson lower bound. A grid: a row
// per cell (with its grid_value), and per controller the margin along the
// sweep's key at each grid value (`per_grid_value`).
nlohmann::ordered_json sweep_statistics_csv(const std::filesystem::path& samples_csv, const Sweep& sweep);
inline constexpr double kMarginSuccess = 0.95;
// The sweep's text table (biped mc): per controller and value the success rate,
// its interval and the p50 / p95 of the worst joint's max |e|; the margin.
std::string sweep_table_text(const nlohmann::ordered_json& sweep);
// One controller's margin in words ("0.002 (97.0% [93.2, 98.7]), first below at 0.003").
std::string margin_text(const nlohmann::ordered_json& controller_sweep);
namespace detail {
// The sweep's checks once the base is parsed (campaign_from_yaml): "campaign.sweep...: ..." into pr.
void check_sweep(const Campaign& c, std::vector<std::string>& pr);
}  // namespace detail

// SHA-256 of a file's bytes, lower-case hex (what sha256sum prints). Throws
// std::invalid_argument when the file cannot be read.
std::string file_sha256(const std::filesystem::path& path);
std::string sha256_hex(const std::string& data);

// What summary.json says about the campaign besides the statistics.
struct CampaignMeta {
  std::string file, name;
  std::string file_path;    // the resolved (absolute, canonical) campaign file
  std::string file_sha256;  // its content hash
  std::uint64_t runs = 0, seed = 0;
  std::string shard = "0/1";
  std::string status = "complete";  // "complete" or "interrupted"
  std::uint64_t samples_done = 0, samples_total = 0;
  unsigned threads = 1;
  // How the samples ran: "lanes4" or "lanes8" (robots per step, runs_in_lanes, sim/batch.hpp's batch_width()),
  // "one_robot", or "merged" (mc-merge); the rows are the same either way.
  std::string engine = "one_robot";
  double wall_time_s = 0.0;                                   // over every session of a resumed campaign
  std::vector<std::string> value_paths, value_distributions;  // path and describe(), in order
  Sweep sweep;                         // summary.json's `sweep` (sweep_statistics_csv) when active
  std::vector<std::string> overrides;  // --set path=value applied to the file (summary.json's campaign.overrides)
};
// {"campaign": {...meta, runs_per_s ...}, "build": io::build_info(), "statistics": statistics}
nlohmann::ordered_json campaign_summary_json(const CampaignMeta& meta, std::size_t controller_count,
                                             const nlohmann::ordered_json& statistics);
// A text table: per controller and metric mean, std, p5, p50, p95; failures and
// contact validity; "-" (and a note) where a statistic is not defined.
std::string statistics_table_text(const nlohmann::ordered_json& statistics);

// The files of a campaign folder. Rows are streamed into samples.partial.csv
// and renamed to samples.csv only when the campaign completes or stops
// gracefully; summary.json is written last (its campaign.status is the truth);
// resume.json, written before the first sample, holds what `biped mc --resume`
// needs.
inline constexpr const char* kSamplesFile = "samples.csv";
inline constexpr const char* kPartialSamplesFile = "samples.partial.csv";
inline constexpr const char* kSummaryFile = "summary.json";
inline constexpr const char* kResumeFile = "resume.json";

// Appends text to a file through one descriptor (no stdio buffer between a row
// and the disk once flush() returns). Throws io::OutputError naming the path.
class FileAppender {
 public:
  // Creates (truncating) path, or with keep_bytes > 0 keeps its first keep_bytes
  // bytes (a resumed file, cut after its last complete line) and appends after them.
  FileAppender(const std::filesystem::path& path, std::uint64_t keep_bytes = 0);
  ~FileAppender();
  FileAppender(const FileAppender&) = delete;
  FileAppender& operator=(const FileAppender&) = delete;
  void append(const std::string& text);  // flushes on its own past 64 KB
  void flush();
  void close();  // flush, fsync, close

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::string buf_;
};

// Removes exactly the files a campaign writes into dir (the four above and the
// figures: figures/<metric>.png/.svg/.gp), nothing else, so a new campaign never
// leaves another's results beside its own.
void clear_campaign_outputs(const std::filesystem::path& dir);

// Reads a JSON file; a syntax error names the file, line and column. Throws std::invalid_argument.
nlohmann::ordered_json read_json_file(const std::filesystem::path& path);
// The same for text already read; `file` names it in messages.
nlohmann::ordered_json parse_json_text(const std::string& text, const std::string& file);
// A member of a JSON document read from `file`, by dotted path ("campaign.seed"):
// missing or of another type throws std::invalid_argument naming the file, the key and what is there.
std::uint64_t json_u64(const nlohmann::ordered_json& root, const std::string& key, const std::string& file);
double json_double(const nlohmann::ordered_json& root, const std::string& key, const std::string& file);
std::string json_string(const nlohmann::ordered_json& root, const std::string& key, const std::string& file);
// A list of strings (absent: none) and a non-empty list of numbers, by the same rules.
std::vector<std::string> json_strings(const nlohmann::ordered_json& root, const std::string& key,
                                      const std::string& file);
std::vector<double> json_numbers(const nlohmann::ordered_json& root, const std::string& key, const std::string& file);
// The campaign.status of dir/summary.json, "" when dir has no summary.json.
std::string campaign_status(const std::filesystem::path& dir);

// The end of a campaign session (mc, mc --resume, mc-merge): statistics from
// dir/samples.partial.csv, which is then renamed to samples.csv, and summary.json
// written last. Returns the summary.
nlohmann::ordered_json finish_campaign_dir(const std::filesystem::path& dir, const CampaignMeta& meta,
                                           std::size_t controller_count);

// The meta of a new campaign of `runs` samples of c (its seed) in `shard`.
CampaignMeta campaign_meta(const Campaign& c, const std::string& file, const std::string& name, std::uint64_t runs,
                           const Shard& shard);
// The campaign's `name:` ("campaign" without one).
std::string campaign_name(const Campaign& c);
// A session of c into dir (biped mc, biped compare): the rows streamed into
// dir/samples.partial.csv (after its first keep_bytes bytes, a resumed file; 0:
// a new file with its header), run_campaign with ro (on_row is set here), meta's
// status, samples done, threads and wall time updated, and finish_campaign_dir.
struct DirSession {
  CampaignRun run;
  nlohmann::ordered_json summary;
};
DirSession run_campaign_into_dir(const Campaign& c, CampaignMeta& meta, RunOptions ro, const std::filesystem::path& dir,
                                 std::uint64_t keep_bytes);
}  // namespace biped::campaign
