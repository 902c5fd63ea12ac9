// `biped design FILE --out DIR`: a periodic walking gait designed by hybrid zero
// dynamics (docs/DESIGN.md). Writes DIR/gait.yaml (the Bezier gait), DIR/walk.yaml
// (a ready walk of it with the file's controllers) and DIR/summary.json. Exit 1
// when IPOPT did not converge (the worst violated constraint and where on the
// step are named; the files are still written), 2 for a bad file or folder.
#include <fmt/format.h>
#include <iostream>

#include "biped/design/design_scenario.hpp"
#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {

int design_file(const std::string& file, const std::string& out_arg) {
  const DesignScenario sc = load_design_scenario(file);
  const std::filesystem::path dir =
      out_arg.empty() ? std::filesystem::path("out") / sc.name : std::filesystem::path(out_arg);
  io::claim_output_dir(dir, io::FolderKind::Design, "biped design");
  const DesignResult r = design_gait(sc.spec);
  const DesignSummary& s = r.summary;
  std::cout << fmt::format("{}: {} after {} IPOPT iterations in {:.3f} s (derivatives {:.3f} s, {} evaluations)\n",
                           sc.name, r.status, r.iterations, r.time_s, r.derivative_time_s, r.derivative_evaluations);
  std::cout << fmt::format(
      "  step {:.4f} m in {:.4f} s ({:.4f} m/s); int |u|^2 dt / L = {:.2f}; peak |u| = {:.1f} N m; cost of transport "
      "{:.4f}\n",
      s.step_length_m, s.step_time_s, s.speed_mps, s.torque_sq_per_m, s.peak_torque_Nm, s.cost_of_transport);
  std::cout << fmt::format(
      "  min F_y = {:.1f} N, max |F_x|/F_y = {:.3f}; impact: impulse F_y = {:.3f} N s, |F_x|/F_y = {:.3f}, old foot "
      "lifts at {:.3f} m/s\n",
      s.min_normal_force_N, s.max_friction_ratio, s.impact_impulse_y_Ns, s.impact_friction_ratio, s.old_foot_lift_mps);
  std::cout << fmt::format(
      "  restricted Poincare map: fixed point zeta- = {:.6g}, slope {:.6f}; between nodes: worst {} ({:.3g})\n",
      s.zd.zeta_minus, s.zd.slope, s.max_violation_where, s.max_violation);
  if (!r.converged)
    std::cout << "  NOT CONVERGED" << (r.worst.empty() ? "" : ": worst violated constraint " + r.worst) << "\n";
  io::start_outputs(dir, {"gait.yaml", "walk.yaml", "summary.json"});
  io::write_file_atomic(dir / "gait.yaml", gait_yaml_text(r.gait));
  io::write_file_atomic(dir / "walk.yaml", "# Written by biped design from " + io::display_path(file) +
                                               ": run it with `biped run " + io::display_path(dir / "walk.yaml") +
                                               "`.\n" + walk_scenario_to_yaml_text(designed_walk(sc, r)));
  io::write_file_atomic(dir / "summary.json", design_summary_json(sc, r));
  for (const char* f : {"gait.yaml", "walk.yaml", "summary.json"})
    std::cout << "wrote " << io::display_path(dir / f) << "\n";
  return r.converged ? kExitOk : kExitRunFailed;
}

}  // namespace

Command register_design(CLI::App& root) {
  auto* app = root.add_subcommand("design", "Design a periodic walking gait by hybrid zero dynamics (docs/DESIGN.md)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  app->add_option("file", *file, "design YAML (a `design:` section)")->required();
  app->add_option("--out", *out, "write gait.yaml, walk.yaml, summary.json here (default out/<name>)");
  return {app, [=]() { return design_file(*file, *out); }};
}

}  // namespace biped::cli
