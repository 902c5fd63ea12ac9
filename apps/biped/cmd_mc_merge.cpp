// `biped mc-merge DIR... --out DIR`: merge the shards of a campaign (each DIR
// written by `biped mc --shard i/N`). Every DIR needs its summary.json (status
// complete) and samples.csv; the shards must come from the same campaign file
// (content hash), seed, runs and N, each a different i, each holding exactly
// its samples in index order. The rows are merged as a stream (one row per
// shard in memory) into the index order of an unsharded run, and the summary is
// recomputed from the merged file exactly as that run gives it. Exit 2 on
// mismatched or malformed inputs (the message names the file, line and column).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "biped/campaign/campaign.hpp"
#include "biped/campaign/campaign_figures.hpp"
#include "biped/campaign/shard_summary.hpp"
#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
namespace fs = std::filesystem;

struct MergeOpts {
  std::vector<std::string> dirs;
  std::string out;
  bool plots = true;
};

// One shard being read: its next row waits here.
struct ShardInput {
  std::string dir;
  campaign::Shard shard;
  std::unique_ptr<campaign::SamplesReader> rows;
  campaign::SampleRow row;
  std::string text;
  bool has_row = false;
  std::uint64_t count = 0;
  void advance() { has_row = rows->next(row, &text); }
};

// Reads dir/summary.json into meta (the first shard) or checks it against meta.
campaign::Shard check_summary(const std::string& dir, campaign::CampaignMeta& meta, const std::string& first_dir) {
  const fs::path path = fs::path(dir) / campaign::kSummaryFile;
  const std::string file = io::display_path(path);
  const campaign::ShardSummary s = campaign::read_shard_summary(path);  // a shard without its summary cannot be checked
  if (s.status != "complete")
    throw std::invalid_argument(
        fmt::format("{}: campaign.status is '{}', not 'complete': finish the shard first (biped mc --resume {})", file,
                    s.status, io::display_path(dir)));
  campaign::Shard shard;
  if (!campaign::parse_shard(s.shard, shard))
    throw std::invalid_argument(
        fmt::format("{}: campaign.shard: must be i/N (a shard written by biped mc --shard), got '{}'", file, s.shard));
  const std::string& sha = s.file_sha256;
  const std::uint64_t seed = s.seed, runs = s.runs;
  const double wall = s.wall_time_s;
  if (first_dir.empty()) {
    meta.file = s.file;
    meta.file_path = s.file_path;
    meta.file_sha256 = sha;
    meta.name = s.name;
    meta.seed = seed;
    meta.runs = runs;
    meta.shard = "merged";
    meta.value_paths = s.value_paths;
    meta.value_distributions = s.value_distributions;
    meta.sweep = {s.sweep_key, s.sweep_values, s.sweep_grid_key, s.sweep_grid_values};
    meta.overrides = s.overrides;
  } else {
    auto differ = [&](const char* what, const std::string& a, const std::string& b) {
      if (a != b)
        throw std::invalid_argument(fmt::format("{}: {} {} differs from {} in {}: shards of different campaigns", file,
                                                what, a, b, io::display_path(first_dir)));
    };
    differ("campaign.file_sha256 (the campaign file's content)", sha, meta.file_sha256);
    differ("campaign.seed", std::to_string(seed), std::to_string(meta.seed));
    differ("campaign.runs", std::to_string(runs), std::to_string(meta.runs));
    differ("sweep.values", fmt::format("{}", fmt::join(s.sweep_values, ",")),
           fmt::format("{}", fmt::join(meta.sweep.values, ",")));
    differ("campaign.overrides (--set)", fmt::format("[{}]", fmt::join(s.overrides, ", ")),
           fmt::format("[{}]", fmt::join(meta.overrides, ", ")));
    differ("sweep.grid.values", fmt::format("{}", fmt::join(s.sweep_grid_values, ",")),
           fmt::format("{}", fmt::join(meta.sweep.grid_values, ",")));
  }
  meta.wall_time_s += wall;  // total over shards
  return shard;
}

// --out must not be one of the inputs (it would be cleared before being read).
void check_out_is_not_an_input(const MergeOpts& o) {
  const fs::path out = fs::weakly_canonical(o.out);
  for (const auto& d : o.dirs) {
    std::error_code ec;
    const fs::path in = fs::canonical(d, ec);
    if (ec)
      throw std::invalid_argument(
          fmt::format("{}: cannot read the shard folder ({})", io::display_path(d), ec.message()));
    if (in == out)
      throw std::invalid_argument(fmt::format("--out {}: is the input shard {}: choose another folder",
                                              io::display_path(o.out), io::display_path(d)));
  }
}

std::vector<ShardInput> open_shards(const MergeOpts& o, campaign::CampaignMeta& meta) {
  std::vector<ShardInput> in;
  for (const auto& d : o.dirs) {
    ShardInput s;
    s.dir = d;
    s.shard = check_summary(d, meta, in.empty() ? std::string() : in.front().dir);
    if (!in.empty() && s.shard.n != in.front().shard.n)
      throw std::invalid_argument(fmt::format("{}: shard {} is one of {}, {} one of {}: shards of different splits",
                                              io::display_path(d), s.shard.text(), s.shard.n,
                                              io::display_path(in.front().dir), in.front().shard.n));
    for (const auto& prev : in)
      if (prev.shard.i == s.shard.i)
        throw std::invalid_argument(fmt::format("{} and {} are both shard {}", io::display_path(prev.dir),
                                                io::display_path(d), s.shard.text()));
    s.rows = std::make_unique<campaign::SamplesReader>(fs::path(d) / campaign::kSamplesFile);
    if (!in.empty() && s.rows->header() != in.front().rows->header())
      throw std::invalid_argument(fmt::format("{}: columns differ from {}",
                                              io::display_path(fs::path(d) / "samples.csv"),
                                              io::display_path(fs::path(in.front().dir) / "samples.csv")));
    s.advance();
    if (!s.has_row)
      throw std::invalid_argument(fmt::format("{}: no samples (an empty shard cannot be merged)",
                                              io::display_path(fs::path(d) / "samples.csv")));
    in.push_back(std::move(s));
  }
  return in;
}

// The campaign's samples: its runs, times a sweep's cells (campaign.hpp, Sweep).
std::uint64_t sample_total(const campaign::CampaignMeta& meta) {
  return meta.sweep.active() ? meta.runs * meta.sweep.cells() : meta.runs;
}

// The rows of all shards in index order into out; each shard must hold exactly
// its own samples i, i+N, ... in order. Returns the rows written.
std::uint64_t merge_rows(std::vector<ShardInput>& in, const campaign::CampaignMeta& meta, campaign::FileAppender& out) {
  out.append(in.front().rows->header() + "\n");
  std::uint64_t written = 0;
  for (;;) {
    ShardInput* next = nullptr;
    for (auto& s : in)
      if (s.has_row && (!next || s.row.index < next->row.index)) next = &s;
    if (!next) break;
    const std::uint64_t want = next->shard.index(next->count);
    if (next->row.index != want)
      throw std::invalid_argument(
          fmt::format("{}/samples.csv:{}: sample {} where {} was expected (shard {} holds {}, {}, ... in order)",
                      next->dir, next->rows->line_number(), next->row.index, want, next->shard.text(), next->shard.i,
                      next->shard.i + next->shard.n));
    out.append(next->text + "\n");
    ++next->count;
    ++written;
    next->advance();
  }
  const std::uint64_t total = sample_total(meta);
  for (const auto& s : in)
    if (s.count != s.shard.size(total))
      throw std::invalid_argument(fmt::format("{}/samples.csv: {} samples, shard {} of a {}-sample campaign has {}",
                                              s.dir, s.count, s.shard.text(), total, s.shard.size(total)));
  return written;
}

int run_merge(const MergeOpts& o) {
  check_out_is_not_an_input(o);
  campaign::CampaignMeta meta;
  meta.threads = 0;
  meta.engine = "merged";  // each shard's summary.json says how its samples ran
  std::vector<ShardInput> in = open_shards(o, meta);
  const fs::path dir(o.out);
  io::claim_output_dir(dir, io::FolderKind::Campaign, "biped mc-merge");
  campaign::clear_campaign_outputs(dir);
  std::uint64_t rows = 0;
  {
    campaign::FileAppender out(dir / campaign::kPartialSamplesFile);
    try {
      rows = merge_rows(in, meta, out);
      out.close();
    } catch (...) {
      fs::remove(dir / campaign::kPartialSamplesFile);
      throw;
    }
  }
  const std::size_t ncontrollers = in.front().rows->controllers().size();
  if (meta.value_paths != in.front().rows->value_paths()) {
    meta.value_paths = in.front().rows->value_paths();
    meta.value_distributions.assign(meta.value_paths.size(), "");
  }
  meta.samples_done = rows;
  meta.samples_total = sample_total(meta);
  // Shards missing: a labelled preview, not the campaign's result.
  meta.status = rows == meta.samples_total ? "complete" : "partial";
  if (rows != meta.samples_total)
    std::cerr << fmt::format("biped mc-merge: warning: {} of the campaign's {} samples present (status partial)\n",
                             rows, meta.samples_total);
  const std::vector<std::string> controllers = in.front().rows->controllers();
  const campaign::MetricSet& metrics = in.front().rows->metrics();
  in.clear();
  const auto summary = campaign::finish_campaign_dir(dir, meta, ncontrollers);
  std::size_t nfig = 0;
  if (o.plots)
    nfig =
        campaign::render_campaign_figures(dir, meta.value_paths.size(), controllers, metrics, [](const std::string& w) {
          std::cerr << "biped mc-merge: warning: " << w << "\n";
        }).size();
  if (o.plots && summary.contains("sweep"))
    nfig += campaign::render_fragility_figure(dir, summary["sweep"], [](const std::string& w) {
              std::cerr << "biped mc-merge: warning: " << w << "\n";
            }).size();
  std::cout << campaign::statistics_table_text(summary["statistics"]);
  if (summary.contains("sweep")) std::cout << "\n" << campaign::sweep_table_text(summary["sweep"]);
  std::cout << fmt::format("\nmerged {} samples from {} shards into {}/ ({} figures)\n", rows, o.dirs.size(),
                           io::display_path(dir), nfig);
  return kExitOk;
}
}  // namespace

Command register_mc_merge(CLI::App& root) {
  auto* app = root.add_subcommand("mc-merge", "Merge the shards of a Monte Carlo campaign (docs/MONTE_CARLO.md)");
  auto o = std::make_shared<MergeOpts>();
  app->add_option("dirs", o->dirs, "shard output directories (each with samples.csv and summary.json)")->required();
  app->add_option("--out", o->out, "output directory")->required();
  app->add_flag("!--no-plots", o->plots, "skip the figures");
  return {app, [o]() { return run_merge(*o); }};
}

}  // namespace biped::cli
