// `biped design FILE --out DIR`: a periodic walking gait designed by hybrid zero
// dynamics (docs/DESIGN.md). Writes DIR/gait.yaml (the Bezier gait), DIR/walk.yaml
// (a ready walk of it with the file's controllers) and DIR/summary.json; a file with
// a sweep: section, those of each value in DIR/<key>_<value>/ and the sweep's own
// sweep.csv, summary.json and figure. Exit 1 when IPOPT did not converge (the worst
// violated constraint and where on the step are named; the files are still
// written), 2 for a bad file or folder.
#include <fmt/format.h>

#include <optional>
#include <iostream>

#include "biped/design/design_scenario.hpp"
#include "biped/design/design_sweep.hpp"
#include "biped/io/output.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {

namespace fs = std::filesystem;

void print_design(const std::string& name, const DesignResult& r) {
  const DesignSummary& s = r.summary;
  std::cout << fmt::format("{}: {} after {} IPOPT iterations in {:.3f} s (derivatives {:.3f} s, {} evaluations)\n",
                           name, r.status, r.iterations, r.time_s, r.derivative_time_s, r.derivative_evaluations);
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
}

// gait.yaml, walk.yaml and summary.json of one design in `dir` (already started).
void write_design(const fs::path& dir, const std::string& file, const DesignScenario& sc, const DesignResult& r,
                  const MultistartDesign* starts = nullptr) {
  io::write_file_atomic(dir / "gait.yaml", gait_yaml_text(r.gait));
  io::write_file_atomic(dir / "walk.yaml", "# Written by biped design from " + io::display_path(file) +
                                               ": run it with `biped run " + io::display_path(dir / "walk.yaml") +
                                               "`.\n" + walk_scenario_to_yaml_text(designed_walk(sc, r)));
  io::write_file_atomic(dir / "summary.json", design_summary_json(sc, r, starts));
}

// A sweep: DIR/<key>_<value>/ per value (gait.yaml, walk.yaml, summary.json), then DIR/sweep.csv,
// DIR/summary.json and DIR/figures/sweep.png.
int design_sweep(const DesignScenario& sc, const std::string& file, const fs::path& dir, bool cold) {
  std::vector<std::string> planned = {"sweep.csv", "summary.json"};
  for (std::size_t i = 0; i < sc.sweep.values.size(); ++i) planned.push_back(sweep_folder_name(sc.sweep, i) + "/");
  for (const auto& f : sweep_figure_files()) planned.push_back(f);
  io::start_outputs(dir, planned);
  std::cout << fmt::format("{}: {} designs along design.{} ({})\n", sc.name, sc.sweep.values.size(), sc.sweep.key,
                           cold ? "each from the fitted start, --cold" : "each from the previous one's solution");
  const SweepDesigns s = design_sweep(sc, !cold, [&](std::size_t i, const DesignResult& r) {
    const DesignSummary& m = r.summary;
    std::cout << fmt::format(
        "  {} = {:<8g} {} {:>4} iterations {:>7.3f} s  step {:.4f} m in {:.4f} s  cost of transport {:.4f}  slope "
        "{:.4f}{}\n",
        sc.sweep.key, sc.sweep.values[i], r.converged ? "converged" : "FAILED   ", r.iterations, r.time_s,
        m.step_length_m, m.step_time_s, m.cost_of_transport, m.zd.slope,
        r.converged ? "" : "  (" + (r.worst.empty() ? r.status : r.worst) + ")");
    DesignScenario one = sc;
    one.name = sc.name + "_" + sweep_folder_name(sc.sweep, i);
    one.spec = sweep_spec(sc.spec, sc.sweep, i);
    one.sweep = DesignSweep{};
    const fs::path sub = dir / sweep_folder_name(sc.sweep, i);
    io::prepare_output_dir(sub);
    io::start_outputs(sub, {"gait.yaml", "walk.yaml", "summary.json"});
    write_design(sub, file, one, r);
  });
  io::write_file_atomic(dir / "sweep.csv", sweep_csv(sc, s));
  bool figure_ok = true;
  try {
    render_sweep_figure(dir, sc, s);
  } catch (const io::OutputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    std::cerr << "biped design: warning: " << e.what() << "\n";
    figure_ok = false;
  }
  io::write_file_atomic(dir / "summary.json", sweep_summary_json(sc, s));
  int converged = 0, iterations = 0;
  for (const auto& r : s.results) converged += r.converged ? 1 : 0, iterations += r.iterations;
  std::cout << fmt::format(
      "{} of {} converged, {} IPOPT iterations in {:.3f} s; wrote {}/: sweep.csv, summary.json, "
      "figures/sweep.png and a folder per value\n",
      converged, s.results.size(), iterations, s.time_s, io::display_path(dir));
  return s.all_converged() && figure_ok ? kExitOk : kExitRunFailed;
}

int design_file(const std::string& file, const std::string& out_arg, bool cold, const std::vector<std::string>& sets) {
  const DesignScenario sc = load_design_scenario(file, sets);
  const fs::path dir = out_arg.empty() ? fs::path("out") / sc.name : fs::path(out_arg);
  if (cold && !sc.sweep.active())
    throw std::invalid_argument("--cold: applies to a design file with a sweep: section (none in " +
                                io::display_path(file) + ")");
  io::claim_output_dir(dir, io::FolderKind::Design, "biped design");
  if (sc.sweep.active()) return design_sweep(sc, file, dir, cold);
  std::optional<MultistartDesign> ms;
  if (sc.starts.active()) {
    std::cout << fmt::format("{}: {} starts (design.start and {} drawn, seed {})\n", sc.name, sc.starts.count + 1,
                             sc.starts.count, sc.starts.seed);
    ms = design_multistart(sc.spec, sc.starts, [](int k, const StartOutcome& o) {
      if (!o.solved) {
        std::cout << fmt::format("  start {:>3}: torso {:+.4f} rad, hip {:.4f} m: refused ({})\n", k,
                                 o.start.torso_angle_rad, o.start.hip_height_m, o.problem);
        return;
      }
      const DesignResult& r = o.result;
      std::cout << fmt::format(
          "  start {:>3}: torso {:+.4f} rad, hip {:.4f} m: {} {:>4} iterations {:>7.3f} s  cost "
          "{:.6g}  slope {:.4f}\n",
          k, o.start.torso_angle_rad, o.start.hip_height_m, r.converged ? "converged" : "FAILED   ", r.iterations,
          r.time_s, r.summary.cost, r.summary.zd.slope);
    });
    std::cout << fmt::format("  best: start {}\n", ms->best);
  }
  const DesignResult r = ms ? ms->best_result() : design_gait(sc.spec);
  print_design(sc.name, r);
  io::start_outputs(dir, {"gait.yaml", "walk.yaml", "summary.json"});
  write_design(dir, file, sc, r, ms ? &*ms : nullptr);
  for (const char* f : {"gait.yaml", "walk.yaml", "summary.json"})
    std::cout << "wrote " << io::display_path(dir / f) << "\n";
  return r.converged ? kExitOk : kExitRunFailed;
}

}  // namespace

Command register_design(CLI::App& root) {
  auto* app = root.add_subcommand("design", "Design a periodic walking gait by hybrid zero dynamics (docs/DESIGN.md)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto cold = std::make_shared<bool>(false);
  auto sets = std::make_shared<std::vector<std::string>>();
  app->add_option("file", *file, "design YAML (a `design:` section)")->required();
  app->add_option("--out", *out,
                  "write gait.yaml, walk.yaml, summary.json here (default out/<name>); a sweep: one folder per "
                  "value, sweep.csv, summary.json and its figure");
  app->add_flag("--cold", *cold,
                "a sweep: start every value from the fitted start gait instead of the previous value's solution "
                "(the warm start's baseline)");
  app->add_option("--set", *sets,
                  "override path=value in the design file, as for `biped run` (repeatable; e.g. "
                  "design.step_length_m=0.35)");
  return {app, [=]() { return design_file(*file, *out, *cold, *sets); }};
}

}  // namespace biped::cli
