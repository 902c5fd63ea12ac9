// `biped mc FILE [--runs N] [--threads K] [--seed S] [--out DIR] [--shard i/N] [--sample K] [--set p=v]...`
// and `biped mc --resume DIR`: a Monte Carlo campaign (docs/MONTE_CARLO.md).
// Every distribution is checked, sample 0 loaded and the output folder prepared
// before anything runs (exit 2 / 3 with the path). Rows are streamed into
// DIR/samples.partial.csv in index order; at the end, or at a graceful stop on
// SIGINT/SIGTERM, the statistics are computed from that file, it becomes
// DIR/samples.csv, and DIR/summary.json (campaign.status "complete" or
// "interrupted") is written last. DIR/resume.json records what --resume needs.
// With --sample K, reruns exactly sample K as a normal run (CSVs + summary.json,
// as `biped run`). Exit 0 once the campaign ran to its end (failed robots are its
// data; --fail-on-failed-sample: exit 1 then), 130/143 after a signal.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "biped/campaign/campaign.hpp"
#include "biped/campaign/campaign_figures.hpp"
#include "biped/io/output.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"
#include "stop_signals.hpp"

namespace biped::cli {

namespace {
namespace fs = std::filesystem;

struct McOpts {
  std::string file;
  std::string runs, threads, seed, sample;  // checked by parse_count (CLI11's range messages are unreadable)
  std::string out;
  std::string shard = "0/1";
  std::string resume;
  bool plots = true;
  bool fail_on_failed_sample = false;  // exit 1 when some sample's run did not complete (scripts that want it)
  std::vector<std::string> overrides;  // --set path=value, applied to the file before the campaign is parsed
};

void progress_line(std::uint64_t done, std::uint64_t total, double t, bool tty, int& last_decile, std::uint64_t skip) {
  const double rate = t > 0 ? static_cast<double>(done - skip) / t : 0.0;
  const double left = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  const double frac = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  if (tty) {
    const int w = 30, fill = static_cast<int>(frac * w);
    std::fprintf(stderr, "\r[%s%s] %llu/%llu %5.1f%%  %.1f runs/s  %.0f s left   ", std::string(fill, '#').c_str(),
                 std::string(w - fill, '-').c_str(), static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total), 100 * frac, rate, left);
    std::fflush(stderr);
    return;
  }
  const int decile = static_cast<int>(frac * 10);
  if (decile > last_decile) {
    last_decile = decile;
    std::fprintf(stderr, "biped mc: %llu/%llu samples (%.0f%%), %.1f runs/s, %.0f s left\n",
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), 100 * frac, rate, left);
  }
}

// --sample K of a walking campaign: every controller walks sample K's robot, as `biped walk` would.
int run_one_walk_sample(const campaign::Campaign& c, const McOpts& o, std::uint64_t k) {
  std::vector<campaign::SampledValue> values;
  WalkScenario sc = campaign::sample_walk_scenario(c, k, &values);
  const fs::path dir = o.out.empty() ? fs::path("out") / fmt::format("{}_sample_{}", sc.name, k) : fs::path(o.out);
  io::claim_output_dir(dir, io::FolderKind::Run, "biped mc --sample");
  sc.walk.record = true;
  std::cout << fmt::format("sample {} of {} (seed {}):\n", k, io::display_path(o.file), c.seed);
  for (const auto& v : values) std::cout << fmt::format("  {} = {}\n", v.path, v.value);
  return walk_each_controller(sc, dir, true, true, o.plots) ? kExitOk : kExitRunFailed;
}

int run_one_sample(const campaign::Campaign& c, const McOpts& o, std::uint64_t k) {
  if (c.walking) return run_one_walk_sample(c, o, k);
  std::vector<campaign::SampledValue> values;
  const Scenario sc = campaign::sample_scenario(c, k, &values);
  const fs::path dir = o.out.empty() ? fs::path("out") / fmt::format("{}_sample_{}", sc.name, k) : fs::path(o.out);
  io::claim_output_dir(dir, io::FolderKind::Run, "biped mc --sample");
  const ScenarioResult result = run_scenario(sc);
  nlohmann::ordered_json extra;
  extra["campaign_file"] = o.file;
  extra["campaign_seed"] = c.seed;
  extra["sample"] = k;
  nlohmann::ordered_json sv = nlohmann::ordered_json::object();
  for (const auto& v : values) sv[v.path] = v.value;
  extra["sampled_values"] = sv;
  extra["resolved_scenario"] = "scenario.resolved.yaml";
  io::write_file_atomic(dir / "scenario.resolved.yaml", io::scenario_to_yaml_text(sc));
  auto files = io::write_results(dir, result, extra);
  std::cout << fmt::format("sample {} of {} (seed {}):\n", k, io::display_path(o.file), c.seed);
  for (const auto& v : values) std::cout << fmt::format("  {} = {}\n", v.path, v.value);
  std::cout << "\n" << io::table2_text(result) << "\n";
  for (const auto& run : result.runs) {
    std::cout << run.spec.name << ": " << to_string(run.result.status);
    if (!run.result.ok()) std::cout << " at t = " << run.result.end_time_s << " s (" << run.result.reason << ")";
    std::cout << "\n";
  }
  std::cout << "wrote " << files.size() + 1 << " files to " << io::display_path(dir) << "/\n";
  return result.all_completed() ? kExitOk : kExitRunFailed;
}

void print_failures(const nlohmann::ordered_json& statistics) {
  for (const auto& [cname, e] : statistics["controllers"].items()) {
    const auto failures = e["failures"].get<std::uint64_t>();
    if (failures == 0) continue;
    std::cout << fmt::format("{} failed in {} samples:", cname, failures);
    std::size_t shown = 0;
    for (const auto& f : e["failed"]) {
      if (shown++ == 10) break;
      std::cout << fmt::format(" {} ({}: {})", f["index"].get<std::uint64_t>(), f["status"].get<std::string>(),
                               f["reason"].get<std::string>());
    }
    if (failures > 10)
      std::cout << fmt::format(" ... and {} more (the first {} in summary.json, every one in samples.csv)",
                               failures - 10, e["failed"].size());
    std::cout << "\n";
  }
}

// One session of a campaign into dir: from sample position `skip` of the shard
// (samples.partial.csv already holds `keep_bytes` bytes: its header and those rows).
int run_session(const campaign::Campaign& c, campaign::CampaignMeta meta, campaign::RunOptions ro, const fs::path& dir,
                std::uint64_t keep_bytes, bool plots, bool fail_on_failed_sample) {
  const bool tty = ::isatty(2) != 0;
  int last_decile = static_cast<int>(10 * ro.skip / std::max<std::uint64_t>(1, meta.samples_total));
  ro.progress = [&, skip = ro.skip](std::uint64_t d, std::uint64_t t, double el) {
    if (!StopOnSignals::stopping())
      progress_line(d, t, el, tty, last_decile, skip);  // once stopping, the end message says it
  };
  const StopOnSignals signals(
      "\nbiped mc: stopping: finishing the samples in progress, then writing what is done (again to exit at once)\n");
  ro.stop = &StopOnSignals::token();
  std::cerr << fmt::format(
      "biped mc: {} samples x {} controllers of {} (seed {}, shard {}, {} threads, {} distributions){}\n",
      meta.samples_total, c.controllers.size(), io::display_path(meta.file), meta.seed, meta.shard, ro.threads,
      c.dists.size(), ro.skip ? fmt::format(", resuming after {} done", ro.skip) : "");
  const auto [run, summary] = campaign::run_campaign_into_dir(c, meta, ro, dir, keep_bytes);
  if (tty) std::fprintf(stderr, "\n");
  if (!run.thread_error.empty())
    std::cerr << fmt::format("biped mc: warning: could start only {} of {} threads ({}); ran on {}\n", run.threads,
                             ro.threads, run.thread_error, run.threads);
  if (const int code = signals.exit_code()) {
    std::cerr << fmt::format("biped mc: {} after {} of {} samples; wrote {}/samples.csv and summary.json (status {})",
                             code == kExitTerminated ? "terminated" : "interrupted", run.done, run.total,
                             io::display_path(dir), meta.status);
    if (run.interrupted()) std::cerr << fmt::format("; continue with: biped mc --resume {}", io::display_path(dir));
    std::cerr << "\n";
    return code;
  }
  std::size_t nfig = 0;
  if (plots)
    nfig =
        campaign::render_campaign_figures(dir, meta.value_paths.size(), c.controllers, c.metrics(),
                                          [](const std::string& w) { std::cerr << "biped mc: warning: " << w << "\n"; })
            .size();
  if (plots && summary.contains("sweep"))
    nfig += campaign::render_fragility_figure(dir, summary["sweep"], [](const std::string& w) {
              std::cerr << "biped mc: warning: " << w << "\n";
            }).size();
  std::cout << campaign::statistics_table_text(summary["statistics"]);
  if (summary.contains("sweep")) std::cout << "\n" << campaign::sweep_table_text(summary["sweep"]);
  print_failures(summary["statistics"]);
  const std::uint64_t this_session = run.done - ro.skip;
  std::cout << fmt::format(
      "\n{} samples in {:.2f} s ({:.1f} samples/s, {:.1f} controller runs/s on {} threads){}; wrote {}/samples.csv, "
      "summary.json, {} figures\n",
      this_session, run.wall_time_s, run.wall_time_s > 0 ? static_cast<double>(this_session) / run.wall_time_s : 0.0,
      run.wall_time_s > 0 ? static_cast<double>(this_session * c.controllers.size()) / run.wall_time_s : 0.0,
      run.threads, ro.skip ? fmt::format(" after {} done before", ro.skip) : "", io::display_path(dir), nfig);
  // Robots that fall are the campaign's data (counted in the summary): exit 0 unless asked otherwise.
  const bool any_failed =
      std::any_of(summary["statistics"]["controllers"].begin(), summary["statistics"]["controllers"].end(),
                  [](const auto& e) { return e["failures"].template get<std::uint64_t>() > 0; });
  return any_failed && fail_on_failed_sample ? kExitRunFailed : kExitOk;
}

int run_mc(const McOpts& o) {
  if (o.file.empty()) throw std::invalid_argument("mc: a campaign FILE is required (or --resume DIR)");
  const std::string sha = campaign::file_sha256(o.file);
  campaign::Campaign c = campaign::load_campaign_file(o.file, o.overrides);  // CampaignError, ScenarioError: exit 2
  if (!o.seed.empty()) c.seed = parse_count("--seed", o.seed, 0, UINT64_MAX);
  const std::uint64_t runs = o.runs.empty() ? c.runs : parse_count("--runs", o.runs, 1, campaign::kMaxRuns);
  if (!o.sample.empty())
    return run_one_sample(c, o, parse_count("--sample", o.sample, 0, campaign::sample_count(c, runs) - 1));
  campaign::RunOptions ro;
  ro.runs = runs;
  if (!campaign::parse_shard(o.shard, ro.shard))
    throw std::invalid_argument("--shard: must be i/N with 0 <= i < N (digits only), got '" + o.shard + "'");
  if (ro.shard.size(campaign::sample_count(c, runs)) == 0)
    throw std::invalid_argument(
        c.sweep.active()
            ? fmt::format("--shard {}: holds no sample of a sweep of {} samples (i must be < samples)", o.shard,
                          campaign::sample_count(c, runs))
            : fmt::format("--shard {}: holds no sample of a campaign of {} runs (i must be < runs)", o.shard, runs));
  ro.threads = thread_count(o.threads);
  const std::string name = campaign::campaign_name(c);
  const fs::path dir = o.out.empty() ? fs::path("out") / (name + "_mc") : fs::path(o.out);
  // Before any sample: a bad folder fails now, not after the campaign. A new campaign never mixes its files
  // with another's: an unfinished campaign or another command's folder is refused (io/output_folder.hpp),
  // an earlier campaign's files are removed (other files are left alone).
  io::claim_output_dir(dir, io::FolderKind::Campaign, "biped mc");
  campaign::clear_campaign_outputs(dir);

  campaign::CampaignMeta meta = campaign::campaign_meta(c, o.file, name, runs, ro.shard);
  meta.file_path = fs::canonical(o.file).string();
  meta.file_sha256 = sha;
  meta.overrides = o.overrides;
  nlohmann::ordered_json resume;
  resume["format"] = "biped mc resume 1";
  resume["file"] = meta.file;
  resume["path"] = meta.file_path;
  resume["sha256"] = sha;
  resume["name"] = name;
  resume["runs"] = runs;
  resume["seed"] = c.seed;
  resume["shard"] = meta.shard;
  if (!o.overrides.empty()) resume["overrides"] = o.overrides;  // a resume applies them again
  io::write_file_atomic(dir / campaign::kResumeFile, io::json_text(resume) + "\n");
  return run_session(c, meta, ro, dir, 0, o.plots, o.fail_on_failed_sample);
}

// --resume DIR: the campaign file (its hash checked), seed, runs and shard come
// from DIR/resume.json; the rows done are those of samples.partial.csv (a hard
// stop; a cut last line is dropped) or of samples.csv (a graceful stop).
int resume_mc(const McOpts& o) {
  for (const auto& [opt, v] : {std::pair{"--runs", o.runs},
                               {"--seed", o.seed},
                               {"--sample", o.sample},
                               {"--out", o.out},
                               {"--set", o.overrides.empty() ? std::string() : o.overrides.front()}})
    if (!v.empty())
      throw std::invalid_argument(fmt::format("--resume: {} cannot be given: the campaign's settings come from {}", opt,
                                              io::display_path(fs::path(o.resume) / campaign::kResumeFile)));
  if (o.shard != "0/1")
    throw std::invalid_argument("--resume: --shard cannot be given: the shard comes from " +
                                io::display_path(fs::path(o.resume) / campaign::kResumeFile));
  const fs::path dir(o.resume);
  const std::string rfile = io::display_path(dir / campaign::kResumeFile);
  io::require_folder_kind(dir, io::FolderKind::Campaign, "biped mc --resume", "--resume " + io::display_path(dir));
  if (!fs::exists(dir / campaign::kResumeFile))
    throw std::invalid_argument(fmt::format("--resume {}: no {} there: not a folder written by biped mc",
                                            io::display_path(dir), campaign::kResumeFile));
  const auto rec = campaign::read_json_file(dir / campaign::kResumeFile);
  const std::string path = o.file.empty() ? campaign::json_string(rec, "path", rfile) : o.file;
  const std::string want_sha = campaign::json_string(rec, "sha256", rfile);
  const std::string sha = campaign::file_sha256(path);
  if (sha != want_sha)
    throw std::invalid_argument(fmt::format(
        "{}: changed since the campaign in {} started (sha256 {} then, {} now): restore it, or start a new campaign in "
        "another folder",
        io::display_path(path), io::display_path(dir), want_sha, sha));
  const std::vector<std::string> overrides = campaign::json_strings(rec, "overrides", rfile);
  campaign::Campaign c = campaign::load_campaign_file(path, overrides);
  c.seed = campaign::json_u64(rec, "seed", rfile);
  campaign::RunOptions ro;
  ro.runs = campaign::json_u64(rec, "runs", rfile);
  if (ro.runs < 1 || ro.runs > campaign::kMaxRuns ||
      !campaign::parse_shard(campaign::json_string(rec, "shard", rfile), ro.shard))
    throw std::invalid_argument(rfile + ": runs or shard out of range");
  ro.threads = thread_count(o.threads);
  campaign::CampaignMeta meta = campaign::campaign_meta(c, campaign::json_string(rec, "file", rfile),
                                                        campaign::json_string(rec, "name", rfile), ro.runs, ro.shard);
  meta.file_path = fs::canonical(path).string();
  meta.file_sha256 = sha;
  meta.overrides = overrides;

  const fs::path partial = dir / campaign::kPartialSamplesFile, samples = dir / campaign::kSamplesFile;
  for (const fs::path& f : {partial, samples}) {  // a device or pipe under their names is no campaign's rows
    std::error_code ec;
    const auto st = fs::symlink_status(f, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
      throw std::invalid_argument(io::display_path(f) +
                                  ": is not a regular file (a link, device or pipe cannot be a campaign's rows)");
  }
  const std::string status = campaign::campaign_status(dir);
  if (!fs::exists(partial)) {
    if (status == "complete") {
      std::cout << fmt::format("{}: the campaign is complete ({} samples): nothing to resume\n", io::display_path(dir),
                               meta.samples_total);
      return kExitOk;
    }
    if (fs::exists(samples) && ::rename(samples.c_str(), partial.c_str()) != 0)
      throw io::OutputError(partial, "cannot move samples.csv back to continue it", errno);
  }
  if (status == "interrupted")  // the time of the sessions so far (one stopped hard wrote no summary)
    meta.wall_time_s = campaign::json_double(campaign::read_json_file(dir / campaign::kSummaryFile),
                                             "campaign.wall_time_s", io::display_path(dir / campaign::kSummaryFile));
  // The rows done: exactly this shard's first samples, in order, under this campaign's header.
  const std::string header = campaign::samples_csv_header(meta.value_paths, c.controllers, c.metrics());
  std::uint64_t keep = 0;
  if (fs::exists(partial) && fs::file_size(partial) > header.size()) {
    campaign::SamplesReader in(partial, /*tolerate_truncated_tail=*/true);
    if (in.header() + "\n" != header)
      throw std::invalid_argument(io::display_path(partial) + ":1: the columns differ from this campaign's");
    for (campaign::SampleRow r; in.next(r); ++ro.skip)
      if (r.index != ro.shard.index(ro.skip))
        throw std::invalid_argument(
            fmt::format("{}:{}: sample {} where sample {} was expected (rows of shard {} in order)",
                        io::display_path(partial), in.line_number(), r.index, ro.shard.index(ro.skip), meta.shard));
    keep = in.complete_bytes();
  }
  return run_session(c, meta, ro, dir, keep, o.plots, o.fail_on_failed_sample);
}
}  // namespace

int run_campaign_file(const std::string& file, const std::string& out, bool plots) {
  McOpts o;
  o.file = file;
  o.out = out;
  o.plots = plots;
  return run_mc(o);
}

Command register_mc(CLI::App& root) {
  auto* app =
      root.add_subcommand("mc", "Monte Carlo campaign over a scenario file with distributions (docs/MONTE_CARLO.md)");
  auto o = std::make_shared<McOpts>();
  app->add_option("file", o->file, "campaign YAML file (a scenario file + distributions + campaign: {runs, seed})");
  app->add_option("--runs", o->runs, "number of samples, 1..1000000000 (default campaign.runs)");
  app->add_option("--threads", o->threads, "worker threads, 1..256 (default: hardware threads)");
  app->add_option("--seed", o->seed, "campaign seed, 0..2^64-1 (default campaign.seed)");
  app->add_option("--out", o->out, "output directory (default out/<name>_mc)");
  app->add_option("--shard", o->shard, "run only samples with index % N == i (default 0/1)");
  app->add_option("--sample", o->sample, "rerun only sample K as a normal run (CSVs + summary.json)");
  app->add_option("--resume", o->resume, "continue the interrupted campaign in DIR (its file, seed, runs and shard)");
  app->add_flag("!--no-plots", o->plots, "skip the figures");
  app->add_option("--set", o->overrides,
                  "override path=value in the campaign file, as for `biped run` (repeatable; recorded in "
                  "summary.json and resume.json, compared by mc-merge)");
  app->add_flag("--fail-on-failed-sample", o->fail_on_failed_sample,
                "exit 1 when some sample's run did not complete (default: 0 once the campaign ran to its end)");
  return {app, [o]() { return o->resume.empty() ? run_mc(*o) : resume_mc(*o); }};
}

}  // namespace biped::cli
