// `biped compare FILE... --out DIR [--runs N] [--seed S] [--threads K]`: every
// controller of the given scenarios under the same metrics: DIR/benchmark.md,
// benchmark.json and the figures (docs/BENCHMARK.md). A single-step file runs as
// `biped run` runs it, a walking file as `biped walk` walks it, and a campaign
// as `biped mc` runs it (into DIR/<name>_mc/, its samples.csv and summary.json);
// --runs/--seed/--threads override the campaigns' own, as for biped mc.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <variant>

#include "biped/campaign/benchmark_campaign.hpp"
#include "biped/campaign/campaign.hpp"
#include "biped/io/json_util.hpp"
#include "biped/io/output.hpp"
#include "biped/scenario/benchmark.hpp"
#include "biped/scenario/benchmark_walk.hpp"
#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
namespace fs = std::filesystem;

struct CompareOpts {
  std::vector<std::string> files;
  std::string out;
  std::string runs, seed, threads;  // checked by parse_count, as biped mc's
  bool plots = true;
  std::vector<std::string> overrides;  // --set path=value, applied to every file
};

struct Input {
  std::string file, name;
  std::variant<Scenario, WalkScenario, campaign::Campaign> what;
};

// Every file is loaded and checked, and the options against them, before anything runs or is written.
std::vector<Input> load_inputs(const CompareOpts& o, std::uint64_t& runs_of_campaigns) {
  std::vector<Input> in;
  for (const auto& f : o.files) {
    const YAML::Node root = io::load_yaml_file(f);
    if (root.IsMap() && root["tune"])
      throw std::invalid_argument(
          fmt::format("{}: a tune file (it has tune:): tune it with `biped tune {}`, then compare "
                      "its best.yaml (docs/TUNING.md)",
                      io::display_path(f), io::display_path(f)));
    Input i{f, "", Scenario{}};
    if (root.IsMap() && root["campaign"]) {
      campaign::Campaign c = campaign::load_campaign_file(f, o.overrides);
      if (!o.seed.empty()) c.seed = parse_count("--seed", o.seed, 0, UINT64_MAX);
      i.name = campaign::campaign_name(c);
      i.what = std::move(c);
    } else if (is_walking_scenario(root)) {
      WalkScenario w = load_walk_scenario(f, o.overrides);
      i.name = w.name;
      i.what = std::move(w);
    } else {
      Scenario s = io::load_scenario_file(f, o.overrides);
      s.sim.record = false;  // metrics stream; nothing else is kept
      i.name = s.name;
      i.what = std::move(s);
    }
    for (const auto& prev : in)
      if (prev.name == i.name)
        throw std::invalid_argument(
            fmt::format("{}: named '{}', as {} is: the rows would not tell them apart (rename one)",
                        io::display_path(f), i.name, io::display_path(prev.file)));
    in.push_back(std::move(i));
  }
  const bool any_campaign = std::any_of(
      in.begin(), in.end(), [](const Input& i) { return std::holds_alternative<campaign::Campaign>(i.what); });
  for (const auto& [opt, v] : {std::pair{"--runs", o.runs}, {"--seed", o.seed}, {"--threads", o.threads}})
    if (!v.empty() && !any_campaign) {
      std::string files;
      for (const auto& i : in) files += (files.empty() ? "" : ", ") + io::display_path(i.file);
      throw std::invalid_argument(
          fmt::format("{}: applies to campaign files (a `campaign:` section), and none of {} is one", opt, files));
    }
  runs_of_campaigns = o.runs.empty() ? 0 : parse_count("--runs", o.runs, 1, campaign::kMaxRuns);
  (void)thread_count(o.threads);  // a bad value fails now
  return in;
}

std::vector<campaign::CampaignBenchmarkRow> run_campaign_rows(const Input& i, const campaign::Campaign& c,
                                                              std::uint64_t runs, const CompareOpts& o,
                                                              const fs::path& sub) {
  campaign::RunOptions ro;
  ro.runs = runs ? runs : c.runs;
  ro.threads = thread_count(o.threads);
  campaign::CampaignMeta meta = campaign::campaign_meta(c, i.file, i.name, ro.runs, ro.shard);
  meta.file_path = fs::canonical(i.file).string();
  meta.file_sha256 = campaign::file_sha256(i.file);
  meta.overrides = o.overrides;
  std::cerr << fmt::format("biped compare: {}: {} samples x {} controllers (seed {}, {} threads)\n",
                           io::display_path(i.file), ro.runs, c.controllers.size(), c.seed, ro.threads);
  const auto session = campaign::run_campaign_into_dir(c, meta, ro, sub, 0);
  return campaign::campaign_benchmark_rows(session.summary, i.name, i.file, sub.string());
}

int run_compare(const CompareOpts& o) {
  std::uint64_t runs = 0;
  const std::vector<Input> inputs = load_inputs(o, runs);
  const fs::path dir = o.out;
  io::claim_output_dir(dir, io::FolderKind::Compare, "biped compare");
  std::vector<std::string> planned{"benchmark.md", "benchmark.json"};
  bool any_campaign = false, any_figure_point = false;
  for (const auto& i : inputs) {
    if (std::holds_alternative<campaign::Campaign>(i.what)) {
      planned.push_back(i.name + "_mc/");
      any_campaign = true;
    } else {
      any_figure_point = true;
    }
  }
  if (o.plots) {
    if (any_figure_point)
      for (const char* f : {"error_vs_chattering.dat", "error_vs_chattering.gp", "error_vs_chattering.png"})
        planned.emplace_back(f);
    if (any_campaign)
      for (const char* f : {"campaign_success.dat", "campaign_success.gp", "campaign_success.png"})
        planned.emplace_back(f);
  }
  // Every campaign's folder is claimed before any is cleared: an unfinished campaign of biped mc, or another
  // command's outputs, under one of their names stops the comparison with nothing removed.
  for (const auto& i : inputs)
    if (std::holds_alternative<campaign::Campaign>(i.what))
      io::claim_output_dir(dir / (i.name + "_mc"), io::FolderKind::Campaign, "biped compare");
  for (const auto& i : inputs)
    if (std::holds_alternative<campaign::Campaign>(i.what)) campaign::clear_campaign_outputs(dir / (i.name + "_mc"));
  io::start_outputs(dir, planned);

  std::vector<BenchmarkRow> single;
  std::vector<WalkBenchmarkRow> walks;
  std::vector<campaign::CampaignBenchmarkRow> campaigns;
  for (const auto& i : inputs) {
    if (const auto* sc = std::get_if<Scenario>(&i.what)) {
      const auto r = benchmark_rows(run_scenario(*sc), *sc, i.file);
      single.insert(single.end(), r.begin(), r.end());
    } else if (const auto* w = std::get_if<WalkScenario>(&i.what)) {
      for (std::size_t k = 0; k < w->controllers.size(); ++k) walks.push_back(walk_benchmark_row(*w, k, i.file));
    } else {
      const auto r = run_campaign_rows(i, std::get<campaign::Campaign>(i.what), runs, o, dir / (i.name + "_mc"));
      campaigns.insert(campaigns.end(), r.begin(), r.end());
    }
  }

  std::string md;
  auto section = [&](const std::string& title, const std::string& table) {
    if (!table.empty()) md += (md.empty() ? "" : "\n") + ("## " + title + "\n\n") + table;
  };
  section("Single step", single.empty() ? "" : benchmark_markdown(single));
  section("Walking", walks.empty() ? "" : walk_benchmark_markdown(walks));
  section("Monte Carlo", campaign::campaign_benchmark_markdown(campaigns));
  io::write_file_atomic(dir / "benchmark.md", md);
  nlohmann::ordered_json j = benchmark_json(single);
  j.erase("build");
  j["walking_rows"] = walk_benchmark_json(walks);
  j["campaign_rows"] = campaign::campaign_benchmark_json(campaigns);
  if (!o.overrides.empty()) j["overrides"] = o.overrides;  // --set, applied to every file
  j["build"] = io::build_info();
  io::write_file_atomic(dir / "benchmark.json", io::json_text(j) + "\n");
  std::cout << md << "\nwrote " << io::display_path(dir / "benchmark.md") << ", "
            << io::display_path(dir / "benchmark.json");
  for (const auto& i : inputs)
    if (std::holds_alternative<campaign::Campaign>(i.what))
      std::cout << ", " << io::display_path(dir / (i.name + "_mc")) << "/";
  bool ok = true;
  auto figure = [&](const std::function<fs::path()>& draw) {
    try {
      std::cout << ", " << io::display_path(draw());
    } catch (const std::runtime_error& e) {
      std::cerr << "biped compare: warning: " << e.what() << "\n";
      ok = false;
    }
  };
  if (o.plots && any_figure_point) {
    std::vector<ChatteringPoint> points = chattering_points(single);
    for (const auto& w : walks) points.push_back({w.scenario + "/" + w.controller, w.chattering_Nm, w.max_abs_y_rad});
    figure([&] { return write_benchmark_figure(dir, points); });
  }
  if (o.plots && any_campaign) figure([&] { return campaign::write_campaign_success_figure(dir, campaigns); });
  std::cout << "\n";
  bool all_completed = true;
  for (const auto& r : single) all_completed = all_completed && r.status == "completed";
  for (const auto& r : walks) all_completed = all_completed && r.status == "completed";
  for (const auto& r : campaigns) all_completed = all_completed && r.completed == r.runs;
  return all_completed && ok ? kExitOk : kExitRunFailed;
}
}  // namespace

Command register_compare(CLI::App& root) {
  auto* app = root.add_subcommand("compare",
                                  "Every controller of several scenarios, walks and campaigns under the same "
                                  "metrics: benchmark.md, benchmark.json and figures (docs/BENCHMARK.md)");
  auto o = std::make_shared<CompareOpts>();
  app->add_option("files", o->files, "scenario YAML files: single-step, walking or campaign")->required();
  app->add_option("--out", o->out, "output directory")->required();
  app->add_option("--runs", o->runs, "samples of every campaign (default: each file's campaign.runs)");
  app->add_option("--seed", o->seed, "seed of every campaign (default: each file's campaign.seed)");
  app->add_option("--threads", o->threads, "worker threads of the campaigns (default: all hardware threads)");
  app->add_option("--set", o->overrides,
                  "override path=value in every file, as for `biped run` (repeatable; recorded in benchmark.json)");
  app->add_flag("!--no-plots", o->plots, "skip the figures");
  return {app, [o]() { return run_compare(*o); }};
}

}  // namespace biped::cli
