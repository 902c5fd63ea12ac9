// `biped run FILE [--set path=value ...] [--out DIR] [--json] [--no-plots]`:
// a walking scenario (docs/WALKING.md) runs as `biped walk FILE --out DIR`, a
// campaign (docs/MONTE_CARLO.md) as `biped mc FILE --out DIR`; otherwise
// load a scenario strictly (nothing runs when it is invalid: exit 2), run every
// controller, write DIR/scenario.resolved.yaml, DIR/summary.json and one CSV per
// controller (docs/OUTPUTS.md), then the figures. Exit 1 when a controller's run
// ended early (what it recorded up to then is still written) or a figure could
// not be drawn; exit 3 when the output folder cannot be written (checked first).
#include <fmt/format.h>
#include <iostream>

#include "biped/scenario/results.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
struct RunOpts {
  std::string file;
  std::vector<std::string> overrides;
  std::string out;
  bool json = false;
  bool plots = true;
};

// "valid" or where the pinned-foot assumption broke, from the run's metrics.
std::string contact_verdict(const ControllerRun& run, double mu) {
  const RunMetrics& m = run.metrics;
  if (m.contact_valid)
    return fmt::format("valid (min F_y = {:.1f} N, max |F_x|/F_y = {:.3f} <= mu = {})", m.min_normal_force,
                       m.max_friction_ratio, mu);
  std::string what;
  if (m.time_normal_violated > 0.0) what += fmt::format("F_y < 0 for {:.3f} s", m.time_normal_violated);
  if (m.time_friction_violated > 0.0)
    what += fmt::format("{}|F_x| > mu F_y for {:.3f} s", what.empty() ? "" : ", ", m.time_friction_violated);
  return fmt::format("VIOLATED from t = {:.4f} s ({}; min F_y = {:.1f} N, max |F_x|/F_y = {:.3f}, mu = {})",
                     m.first_contact_violation_t, what.empty() ? "at one sample" : what, m.min_normal_force,
                     m.max_friction_ratio, mu);
}

// A walking scenario runs as `biped walk FILE --out DIR` does (DIR default out/<name>).
int run_walking_file(const RunOpts& o) {
  if (o.json)
    throw std::invalid_argument("--json: not for a walking scenario (its summary.json is in the output folder)");
  WalkArgs a;
  a.file = o.file;
  a.out = o.out;
  a.out_by_name = true;
  a.overrides = o.overrides;
  a.plots = o.plots;
  return walk_file(a);
}

// A campaign file (campaign:, as best.yaml of biped tune) runs as `biped mc FILE --out DIR`.
int run_campaign(const RunOpts& o) {
  if (o.json) throw std::invalid_argument("--json: not for a campaign (its summary.json is in the output folder)");
  if (!o.overrides.empty())
    throw std::invalid_argument(
        "--set: not for a campaign file (edit the file, or rerun one sample with biped mc --sample K)");
  return run_campaign_file(o.file, o.out, o.plots);
}

int run_file(const RunOpts& o) {
  const YAML::Node root = io::load_yaml_file(o.file);
  if (root.IsMap() && root["tune"])
    throw std::invalid_argument(io::display_path(o.file) + ": a tune file (it has tune:): run it with biped tune " +
                                io::display_path(o.file) + " (docs/TUNING.md)");
  if (root.IsMap() && root["campaign"]) return run_campaign(o);
  if (is_walking_scenario(root)) return run_walking_file(o);
  // Loading throws io::ScenarioError (an std::invalid_argument): exit 2, nothing written.
  const Scenario sc = io::load_scenario_file(o.file, o.overrides);
  const std::filesystem::path dir =
      o.out.empty() ? std::filesystem::path("out") / sc.name : std::filesystem::path(o.out);
  // Before the computing: an unwritable folder fails at once (exit 3), another command's folder is refused (exit 2).
  io::claim_output_dir(dir, io::FolderKind::Run, "biped run");
  const ScenarioResult result = run_scenario(sc);

  nlohmann::ordered_json extra;
  extra["scenario_file"] = o.file;
  extra["overrides"] = o.overrides;
  nlohmann::ordered_json seeds = nlohmann::ordered_json::object();
  for (const auto& c : sc.controllers)
    if (const auto seed = c.observer_seed()) seeds[c.name] = *seed;
  extra["wnn_seeds"] = seeds;
  extra["resolved_scenario"] = "scenario.resolved.yaml";

  auto planned = io::result_files(result);
  planned.push_back("scenario.resolved.yaml");
  io::start_outputs(dir, planned);
  io::write_file_atomic(dir / "scenario.resolved.yaml", io::scenario_to_yaml_text(sc));
  auto files = io::write_results(dir, result, extra);
  files.push_back(dir / "scenario.resolved.yaml");

  if (o.json) {
    auto j = io::summary_json(result);
    for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
    std::cout << io::json_text(j) << "\n";
  } else {
    std::cout << "scenario " << sc.name << " (" << io::display_path(o.file) << ")";
    if (!o.overrides.empty()) {
      std::cout << " with";
      for (const auto& s : o.overrides) std::cout << " " << s;
    }
    std::cout << ", " << to_string(sc.sim.mode) << " mode\n\n";
    std::cout << io::table2_text(result) << "\n";
    for (const auto& run : result.runs) {
      std::cout << run.spec.name << ": " << to_string(run.result.status);
      if (!run.result.ok()) std::cout << " at t = " << run.result.end_time_s << " s (" << run.result.reason << ")";
      if (run.result.integrator != Integrator::Rk4) {
        const IntegratorStats& s = run.result.integrator_stats;
        std::cout << "\n  integrator: " << to_string(run.result.integrator) << ", " << s.steps << " steps ("
                  << s.rejected << " rejected), " << s.rhs_evaluations << " evaluations, " << s.jacobians
                  << " Jacobians";
      }
      std::cout << "\n  contact: " << contact_verdict(run, sc.sim.contact.mu) << "\n  "
                << io::swing_foot_text(run.metrics, sc.sim.contact.swing_foot_tolerance_m) << "\n";
    }
    std::cout << "\nwrote " << files.size() << " files to " << io::display_path(dir / "") << " (wall time "
              << static_cast<int>(result.wall_time_s * 1e3 + 0.5) << " ms)\n";
  }
  const bool figures_ok = !o.plots || render_figures_cli(dir, false);
  return result.all_completed() && figures_ok ? kExitOk : kExitRunFailed;
}
}  // namespace

Command register_run(CLI::App& root) {
  auto* app = root.add_subcommand("run", "Run a scenario file (docs/SCENARIO.md); outputs in docs/OUTPUTS.md");
  auto o = std::make_shared<RunOpts>();
  app->add_option("file", o->file, "scenario YAML file")->required();
  app->add_option("--set", o->overrides,
                  "override a key before loading: path=value, e.g. --set sim.mode=sampled "
                  "--set controllers[2].smc.phi=0.05 --set sim.torque_limit=[50,50,50,50] (repeatable)")
      ->allow_extra_args(false);
  app->add_option("--out", o->out, "output directory (default out/<scenario name>)");
  app->add_flag("--json", o->json, "print summary.json to stdout instead of the table");
  app->add_flag("!--no-plots", o->plots, "skip the figures");
  return {app, [o]() { return run_file(*o); }};
}

}  // namespace biped::cli
