// `biped walk FILE`: a walking run (single support + impacts), per-step table and status.
#include <fmt/format.h>
#include <iostream>

#include "biped/walk/walk_output.hpp"
#include "commands.hpp"

namespace biped::cli {

Command register_walk(CLI::App& root) {
  auto* app = root.add_subcommand("walk", "Walk N steps with impacts (scenario YAML, see docs/WALKING.md)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto steps = std::make_shared<int>(0);
  auto kind = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  app->add_option("file", *file, "walk scenario YAML")->required();
  app->add_option("--out", *out, "write run.csv, steps.csv, summary.json here");
  app->add_option("--steps", *steps, "number of steps (overrides walk.steps)");
  app->add_option("--controller", *kind, "ctc, smc or hybrid_smc (overrides controller.kind)");
  app->add_flag("--quiet", *quiet, "summary only, no per-step table");
  return {app, [=]() {
            WalkScenario sc = load_walk_scenario(*file);
            if (*steps != 0) {
              if (*steps < 1) throw std::invalid_argument(fmt::format("--steps: must be >= 1, got {}", *steps));
              sc.walk.max_steps = *steps;
            }
            if (!kind->empty() && !tracking_law_from_string(*kind, sc.controller.law))
              throw std::invalid_argument(fmt::format("--controller: must be ctc, smc or hybrid_smc, got '{}'", *kind));
            sc.walk.record = !out->empty();
            const WalkRun run = run_walk(sc);
            const WalkResult& r = run.result;
            if (!*quiet) {
              std::cout << fmt::format("{:>4} {:>8} {:>8} {:>7} {:>7} {:>9} {:>9} {:>8} {:>10} {:>5}\n", "step",
                                       "t0 (s)", "T (s)", "L (m)", "v (m/s)", "Fx (N s)", "Fy (N s)", "dE (J)",
                                       "max|y|late", "valid");
              for (const auto& s : r.steps)
                std::cout << fmt::format("{:>4} {:>8.4f} {:>8.5f} {:>7.4f} {:>7.4f} {:>9.4f} {:>9.4f} {:>8.4f} {:>10.2e} "
                                         "{:>5}{}\n",
                                         s.index, s.t_start_s, s.duration_s, s.length_m, s.speed_mps, s.impulse[0],
                                         s.impulse[1], s.ke_before_J - s.ke_after_J, s.max_abs_y_late,
                                         s.impact_valid ? "yes" : "NO", s.scuffed ? " scuff" : "");
            }
            std::cout << fmt::format(
                "{} [{} / {} reference / uncertainty {}]: {} after {} step(s), t = {:.3f} s, distance {:.3f} m, mean "
                "speed {:.4f} m/s, scuffs {}{}\n",
                sc.name, to_string(sc.controller.law), to_string(sc.reference), sc.uncertainty_preset,
                to_string(r.status), r.steps.size(), r.end_time_s, r.distance_m(), r.mean_speed_mps(),
                r.scuff_count, r.reason.empty() ? "" : " (" + r.reason + ")");
            if (!out->empty()) {
              for (const auto& p : write_walk_results(*out, sc, r)) std::cout << "wrote " << p.string() << "\n";
            }
            return r.ok() ? kExitOk : kExitRunFailed;
          }};
}

}  // namespace biped::cli
