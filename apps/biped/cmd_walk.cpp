// `biped walk FILE`: a walking run (single support + impacts), per-step table and status.
#include <fmt/format.h>
#include <filesystem>
#include <iostream>

#include "biped/io/output.hpp"
#include "biped/io/gnuplot.hpp"
#include "biped/scenario/walk_output.hpp"
#include "biped/scenario/walk_steps_figure.hpp"
#include "biped/io/output_folder.hpp"
#include "commands.hpp"

namespace biped::cli {

namespace {
void print_wrote(const std::filesystem::path& p) { std::cout << "wrote " << io::display_path(p) << "\n"; }

void report_walk(const WalkScenario& c, const WalkResult& r, bool quiet) {
  if (!quiet) {
    std::cout << fmt::format("{:>4} {:>8} {:>8} {:>7} {:>7} {:>9} {:>9} {:>8} {:>10} {:>5} {:>9} {:>9} {:>7}\n", "step",
                             "t0 (s)", "T (s)", "L (m)", "v (m/s)", "Fx (N s)", "Fy (N s)", "dE (J)", "max|y|late",
                             "valid", "minFy (N)", "max Fx/Fy", "contact");
    for (const auto& s : r.steps)
      std::cout << fmt::format(
          "{:>4} {:>8.4f} {:>8.5f} {:>7.4f} {:>7.4f} {:>9.4f} {:>9.4f} {:>8.4f} {:>10.2e} {:>5} {:>9.1f} "
          "{:>9.3f} {:>7}{}\n",
          s.index, s.t_start_s, s.duration_s, s.length_m, s.speed_mps, s.impulse[0], s.impulse[1],
          s.ke_before_J - s.ke_after_J, s.max_abs_y_late, s.impact_valid ? "yes" : "NO", s.min_normal_force_N,
          s.max_friction_ratio, s.contact_valid ? "ok" : "LOST", s.scuffed ? " scuff" : "");
    // With double support, each foot over the step's double-support phase (minFy and
    // max Fx/Fy above are the stance foot in single support and the rear foot in double
    // support together).
    if (walk_has_double_support(c)) {
      std::cout << fmt::format("{:>4} {:>8} {:>10} {:>10} {:>10} {:>10} {:>11} {:>5} {:>9} {:>6} {:>9} {:>15}\n",
                               "step", "DS T (s)", "rear minFy", "rear Fx/Fy", "frnt minFy", "frnt Fx/Fy",
                               "rear |P| Ns", "hops", "apex m", "slides", "slid m", "lift-off");
      for (const auto& s : r.steps) {
        if (!s.double_support) {
          std::cout << fmt::format("{:>4} swap touchdown: {}\n", s.index, s.touchdown_problem);
          continue;
        }
        std::cout << fmt::format(
            "{:>4} {:>8.4f} {:>10.1f} {:>10.3f} {:>10.1f} {:>10.3f} {:>11.2e} {:>5} {:>9.2e} {:>6} {:>9.2e} {:>15}{}\n",
            s.index, s.ds_duration_s, s.ds_rear.min_normal_force_N, s.ds_rear.max_friction_ratio,
            s.ds_front.min_normal_force_N, s.ds_front.max_friction_ratio, s.rear_impulse.norm(), s.micro_flights,
            s.micro_flight_max_height_m, s.micro_slides, s.micro_slide_dist_m, s.liftoff_cause,
            s.liftoff_valid ? "" : " INVALID");
      }
    }
  }
  std::cout << fmt::format(
      "{} [{} / {} reference / uncertainty {} / post-impact blend {}]: {} after {} step(s), t = {:.3f} s, "
      "distance {:.3f} m, mean speed {:.4f} m/s, scuffs {}{}\n",
      c.name, c.controllers.front().name, to_string(c.reference), c.uncertainty_preset,
      c.walk.post_impact_blend_tau > 0.0 ? fmt::format("{} (tau)", c.walk.post_impact_blend_tau) : "off",
      to_string(r.status), r.steps.size(), r.end_time_s, r.distance_m(), r.mean_speed_mps(), r.scuff_count,
      r.reason.empty() ? "" : " (" + r.reason + ")");
  std::cout << "  stance contact: " << walk_contact_verdict(r, c.walk.mu) << "\n";
  if (walk_has_double_support(c)) {
    const WalkDoubleSupport d = r.double_support();
    std::cout << fmt::format(
        "  double support: {} of {} step(s), {:.1f} % of the time, transitions {}; rear foot min "
        "F_y = {:.1f} N, max |F_x|/F_y = {:.3f}; front foot min F_y = {:.1f} N, max |F_x|/F_y = "
        "{:.3f}{}\n",
        d.steps, r.steps.size(), 100.0 * d.time_fraction, d.transitions_valid ? "valid" : "INVALID",
        d.rear.min_normal_force_N, d.rear.max_friction_ratio, d.front.min_normal_force_N, d.front.max_friction_ratio,
        d.swap_touchdowns > 0 ? fmt::format("; {} swap touchdown(s)", d.swap_touchdowns) : "");
  }
  std::cout << "  tracking: " << walk_tracking_line(r, c.controllers.front().observer_seed().has_value()) << "\n";
}
}  // namespace

bool walk_each_controller(const WalkScenario& sc, const std::filesystem::path& d, bool write, bool quiet, bool plots) {
  // One controller: its files in DIR. Several: DIR/<name>/ each, every one walked
  // on the same robot from the same state, and their per-step comparison in DIR.
  const std::size_t n = sc.controllers.size();
  const bool comparing = n > 1 && write;
  if (comparing) {
    std::vector<std::string> planned;
    for (const auto& c : sc.controllers) planned.push_back(c.name + "/");
    if (plots)
      for (const auto& f : walk_steps_figure_files()) planned.push_back(f);
    io::start_outputs(d, planned);
    for (const auto& c : sc.controllers) io::prepare_output_dir(d / c.name);
  }
  bool all_ok = true;
  std::vector<WalkResult> results;  // the steps of each walk, for the comparison
  for (std::size_t i = 0; i < n; ++i) {
    const WalkScenario one = sc.only(i);
    WalkRun run = run_walk(one);
    report_walk(one, run.result, quiet);
    all_ok = all_ok && run.result.ok();
    if (write)
      for (const auto& p : write_walk_results(comparing ? d / one.controllers.front().name : d, one, run.result))
        print_wrote(p);
    if (comparing) {
      run.result.rows = {};
      results.push_back(std::move(run.result));
    }
  }
  if (comparing && plots) {
    std::vector<WalkCurve> curves;
    for (std::size_t i = 0; i < n; ++i)
      curves.push_back({sc.controllers[i].name, sc.controllers[i].observer_seed().has_value(), &results[i]});
    try {
      print_wrote(write_walk_steps_figure(
          d, curves, fmt::format("{}: {} steps, uncertainty {}", sc.name, sc.walk.max_steps, sc.uncertainty_preset)));
    } catch (const io::OutputError&) {
      throw;
    } catch (const std::exception& e) {
      // Without gnuplot the walks' data is complete and says so; a figure gnuplot failed on is a failure.
      const bool missing = !io::gnuplot::available();
      std::cerr << "biped: " << (missing ? "warning: " : "") << "figure not drawn: " << e.what() << "\n";
      all_ok = all_ok && missing;
    }
  }
  return all_ok;
}

int walk_file(const WalkArgs& a) {
  // The options first (a wrong value must not be silently ignored), then the file.
  if (a.steps && *a.steps < 1) throw std::invalid_argument(fmt::format("--steps: must be >= 1, got {}", *a.steps));
  if (a.blend && !(*a.blend >= 0.0 && *a.blend <= 1.0))
    throw std::invalid_argument(
        fmt::format("--post-impact-blend: must be a phase length in [0, 1] (0 = off), got {}", *a.blend));
  const bool comparing = a.compare.has_value();
  if (comparing && !(*a.compare > 0.0 && *a.compare <= 1.0))
    throw std::invalid_argument(
        fmt::format("--compare-blend: must be a phase length in (0, 1] (the blend's duration), got {}", *a.compare));
  if (comparing && a.out.empty() && !a.out_by_name)
    throw std::invalid_argument("--compare-blend needs --out DIR (both runs and the figure go there)");
  WalkScenario sc = load_walk_scenario(a.file, a.overrides);
  if (a.steps) sc.walk.max_steps = *a.steps;
  if (!a.kind.empty() && !set_walk_controller_kind(sc, a.kind))
    throw std::invalid_argument(
        fmt::format("--controller: must be one of {}, got '{}'", io::yaml::list_of(controller_kinds()), a.kind));
  if (a.blend) sc.walk.post_impact_blend_tau = *a.blend;
  const auto pr = sc.problems();
  if (!pr.empty()) throw std::invalid_argument(pr.front());
  if (comparing && sc.controllers.size() > 1)
    throw std::invalid_argument(
        fmt::format("--compare-blend: compares one controller and {} lists {}; pick one with "
                    "--controller KIND",
                    io::display_path(a.file), sc.controllers.size()));
  const std::string out = a.out_by_name && a.out.empty() ? (std::filesystem::path("out") / sc.name).string() : a.out;
  sc.walk.record = !out.empty();
  WalkScenario before = sc, after = sc;  // --compare-blend: without the blend (the paper's approach) and with it
  if (comparing) {
    before.walk.post_impact_blend_tau = 0.0;
    after.walk.post_impact_blend_tau = *a.compare;
    if (const auto p = after.problems(); !p.empty()) throw std::invalid_argument("--compare-blend: " + p.front());
  }
  // Before the computing: an unwritable folder fails at once (exit 3), another command's is refused (exit 2).
  const std::filesystem::path d(out);
  if (!out.empty()) io::claim_output_dir(d, io::FolderKind::Run, "biped walk");
  if (comparing) {
    io::prepare_output_dir(d / "before");
    io::prepare_output_dir(d / "after");
  }
  auto report = [&](const WalkScenario& c, const WalkResult& r) { report_walk(c, r, a.quiet); };
  if (comparing) {
    const WalkRun rb = run_walk(before), ra = run_walk(after);
    report(before, rb.result);
    report(after, ra.result);
    std::vector<std::string> planned{"before/", "after/"};
    if (a.plots)
      for (const auto& f : walk_contact_figure_files()) planned.push_back(f);
    io::start_outputs(d, planned);
    for (const auto& p : write_walk_results(d / "before", before, rb.result)) print_wrote(p);
    for (const auto& p : write_walk_results(d / "after", after, ra.result)) print_wrote(p);
    const std::string law = sc.controllers.front().type().display_name;
    const ContactFigureText text{
        fmt::format("{}, {} uncertainty, {} steps: stance contact without / with the post-impact blend", law,
                    sc.uncertainty_preset, sc.walk.max_steps),
        "paper approach (no blend)", fmt::format("post-impact blend over {} of the phase", *a.compare)};
    if (a.plots) print_wrote(write_walk_contact_figure(d, rb.result, ra.result, text, sc.walk.mu));
    return rb.result.ok() && ra.result.ok() ? kExitOk : kExitRunFailed;
  }
  return walk_each_controller(sc, d, !out.empty(), a.quiet, a.plots) ? kExitOk : kExitRunFailed;
}

Command register_walk(CLI::App& root) {
  auto* app = root.add_subcommand("walk", "Walk N steps with impacts (scenario YAML, see docs/WALKING.md)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto steps = std::make_shared<int>(0);
  auto kind = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto blend = std::make_shared<double>(0.0);
  auto compare = std::make_shared<double>(0.0);
  auto overrides = std::make_shared<std::vector<std::string>>();
  app->add_option("file", *file, "walk scenario YAML")->required();
  app->add_option("--out", *out, "write run.csv, steps.csv, summary.json here");
  auto* steps_opt = app->add_option("--steps", *steps, "number of steps, >= 1 (overrides walk.steps)");
  app->add_option("--controller", *kind,
                  "walk only this controller kind: ctc, smc, hybrid_smc, ... (the listed one of that kind, else the "
                  "first made that kind)");
  app->add_flag("--quiet", *quiet, "summary only, no per-step table");
  auto plots = std::make_shared<bool>(true);
  app->add_flag("!--no-plots", *plots, "skip the figures (the per-step comparison of several controllers)");
  app->add_option("--set", *overrides,
                  "override path=value, as for `biped run` (e.g. walk.steps=10, "
                  "controllers[0].smc.phi=0.05; repeatable)");
  auto* blend_opt =
      app->add_option("--post-impact-blend", *blend,
                      "blend the reference from the post-impact state back to the gait over this phase length "
                      "(overrides walk.post_impact_blend_tau; 0 = off)");
  auto* compare_opt =
      app->add_option("--compare-blend", *compare,
                      "run twice, without the blend and with it over this phase length; write DIR/before, DIR/after "
                      "and DIR/contact_before_after.png (needs --out)");
  return {app, [=]() {
            WalkArgs a;
            a.file = *file;
            a.out = *out;
            a.kind = *kind;
            a.quiet = *quiet;
            a.overrides = *overrides;
            a.plots = *plots;
            if (steps_opt->count() > 0) a.steps = *steps;
            if (blend_opt->count() > 0) a.blend = *blend;
            if (compare_opt->count() > 0) a.compare = *compare;
            return walk_file(a);
          }};
}

}  // namespace biped::cli
