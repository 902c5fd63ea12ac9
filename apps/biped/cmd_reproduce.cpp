// `biped reproduce` (also `biped` with no arguments): the paper's experiment.
#include <iostream>

#include <fmt/format.h>

#include "biped/control/hybrid_smc.hpp"
#include "biped/control/registry.hpp"
#include "biped/scenario/results.hpp"
#include "biped/sim/scenario.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
struct ReproduceOpts {
  std::string mode = "continuous";
  std::string out;
  bool json = false;
  bool plots = true;
};
// The equal-bandwidth row: CTC at the classical SMC's boundary-layer gains on
// the same plant (scenarios/paper_matched.yaml), printed beside Table 2 and not
// written (the output files are the paper's experiment).
std::string matched_row(const Scenario& paper) {
  Scenario sc = paper;
  const ControllerSpec* smc = nullptr;
  for (const auto& c : paper.controllers)
    if (c.kind == "smc") smc = &c;
  if (!smc) return "";
  ControllerSpec matched = ControllerSpec::of_kind("ctc", "ctc_matched");
  const CtcParams gains = boundary_layer_equivalent_ctc(smc->params_as<SmcParams>());
  matched.params = gains;
  sc.controllers = {matched};
  sc.sim.record = false;
  const ScenarioResult r = run_scenario(sc);
  const RunMetrics& m = r.runs.at(0).metrics;
  return io::table2_row("ctc_matched", m.max_abs_error.data(),
                        fmt::format("{} (CTC at the SMC's boundary-layer gains: Kp {:.0f}, Kd {:.0f}, Ki {:.0f}; "
                                    "not written)",
                                    to_string(r.runs[0].result.status), gains.kp[0], gains.kd[0], gains.ki[0]));
}
}  // namespace

int run_reproduce(const std::string& mode, const std::string& out_dir, bool json, bool plots) {
  Scenario sc = Scenario::paper();
  if (!sim_mode_from_string(mode, sc.sim.mode))
    throw std::invalid_argument("--mode: must be continuous or sampled, got '" + mode + "'");
  const std::filesystem::path dir = out_dir.empty() ? "out/reproduce-" + mode : out_dir;
  // Before the computing: an unwritable folder fails at once (exit 3), another command's folder is refused (exit 2).
  io::claim_output_dir(dir, io::FolderKind::Run, "biped reproduce");
  const ScenarioResult result = run_scenario(sc);
  io::start_outputs(dir, io::result_files(result));
  const auto files = io::write_results(dir, result);
  if (json) {
    std::cout << io::json_text(io::summary_json(result)) << "\n";
  } else {
    std::cout << io::table2_text(result) << matched_row(sc) << "\n";
    for (const auto& run : result.runs) {
      const RunMetrics& m = run.metrics;
      std::cout << run.spec.name << ": contact "
                << (m.contact_valid ? "valid"
                                    : "VIOLATED from t = " + std::to_string(m.first_contact_violation_t) + " s")
                << " (min normal force " << m.min_normal_force << " N, max |Fx|/Fy " << m.max_friction_ratio << ", mu "
                << sc.sim.contact.mu << ")";
      if (!run.result.ok()) std::cout << "; run ended: " << run.result.reason;
      std::cout << "; " << io::swing_foot_text(run.metrics, sc.sim.contact.swing_foot_tolerance_m) << "\n";
    }
    std::cout << "\nwrote " << files.size() << " files to " << io::display_path(dir / "") << " (wall time "
              << static_cast<int>(result.wall_time_s * 1e3 + 0.5) << " ms)\n";
  }
  const bool figures_ok = !plots || render_figures_cli(dir, !json);
  return result.all_completed() && figures_ok ? kExitOk : kExitRunFailed;
}

Command register_reproduce(CLI::App& root) {
  auto* app =
      root.add_subcommand("reproduce", "Run the paper's experiment (CTC, SMC, hybrid WNN-SMC): Table 2, Figs. 4-7");
  auto o = std::make_shared<ReproduceOpts>();
  app->add_option("--mode", o->mode, "continuous (controller inside every RK4 stage) or sampled (1 kHz, held)")
      ->check(CLI::IsMember({"continuous", "sampled"}))
      ->capture_default_str();
  app->add_option("--out", o->out, "output directory (default out/reproduce-<mode>)");
  app->add_flag("--json", o->json, "print summary.json to stdout instead of the table");
  app->add_flag("!--no-plots", o->plots, "skip the PNG/SVG figures");
  return {app, [o]() { return run_reproduce(o->mode, o->out, o->json, o->plots); }};
}

}  // namespace biped::cli
