// `biped gait-analysis FILE`: Poincaré map at impact, fixed point, eigenvalues.
#include <fmt/format.h>
#include <iostream>

#include "biped/io/json_util.hpp"
#include "biped/walk/poincare.hpp"
#include "biped/scenario/walk_scenario.hpp"
#include "biped/io/output.hpp"
#include "commands.hpp"

namespace biped::cli {

Command register_gait_analysis(CLI::App& root) {
  auto* app = root.add_subcommand("gait-analysis",
                                  "Fixed point of the walking return map at impact and its eigenvalues (stability)");
  auto file = std::make_shared<std::string>();
  auto warmup = std::make_shared<int>(20);
  auto kind = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto max_iter = std::make_shared<int>(12);
  app->add_option("file", *file, "walk scenario YAML")->required();
  app->add_option("--max-iter", *max_iter, "Newton iterations at most, 1..100 (each walks 19 steps)")
      ->capture_default_str();
  app->add_option("--warmup", *warmup, "steps walked first to get near the limit cycle")->capture_default_str();
  app->add_option("--controller", *kind,
                  "study only this controller kind: ctc, smc, hybrid_smc, ... (the listed one of that kind, else the "
                  "first made that kind)");
  app->add_flag("--json", *json, "print JSON");
  return {app, [=]() {
            WalkScenario sc = load_walk_scenario(*file);
            if (!kind->empty() && !set_walk_controller_kind(sc, *kind))
              throw std::invalid_argument(fmt::format("--controller: must be one of {}, got '{}'",
                                                      io::yaml::list_of(controller_kinds()), *kind));
            if (sc.controllers.size() > 1)
              throw std::invalid_argument(
                  fmt::format("{}: lists {} controllers; gait-analysis studies one: pick it "
                              "with --controller KIND",
                              io::display_path(*file), sc.controllers.size()));
            if (*warmup < 1) throw std::invalid_argument(fmt::format("--warmup: must be >= 1, got {}", *warmup));
            if (*max_iter < 1 || *max_iter > 100)
              throw std::invalid_argument(fmt::format("--max-iter: must lie in 1..100, got {}", *max_iter));
            const WalkRig rig(sc);
            WalkSetup setup = rig.setup();
            setup.reference = sc.reference;
            Vec5 q, dq;
            initial_state_for_walk(setup, sc.initial_phase_rate_per_s, q, dq);
            WalkOptions o = sc.walk;
            o.max_steps = *warmup;
            o.record = false;
            const WalkResult warm = simulate_walk(setup, q, dq, o);
            if (warm.steps.empty()) {
              std::cout << "no step completed in the warm-up: " << to_string(warm.status) << " " << warm.reason << "\n";
              return kExitRunFailed;
            }
            ReturnMap map{&setup, sc.walk};
            const auto& last = warm.steps.back();
            const FixedPointResult fp = find_fixed_point(map, ReturnMap::project(last.q_plus, last.dq_plus), *max_iter);
            if (*json) {
              nlohmann::ordered_json j;
              j["converged"] = fp.converged;
              j["iterations"] = fp.iterations;
              j["residual"] = fp.residual;
              j["fixed_point"] = io::to_json_vector(fp.z);
              nlohmann::ordered_json ev = nlohmann::ordered_json::array();
              for (int i = 0; i < 9; ++i) ev.push_back({fp.eigenvalues[i].real(), fp.eigenvalues[i].imag()});
              j["eigenvalues"] = ev;
              j["spectral_radius"] = fp.spectral_radius;
              j["stable"] = fp.stable();
              j["step"] = {{"duration_s", fp.step.duration_s},
                           {"length_m", fp.step.length_m},
                           {"speed_mps", fp.step.speed_mps},
                           {"impulse_Ns", io::to_json_vector(fp.step.impulse)},
                           {"energy_lost_J", fp.step.ke_before_J - fp.step.ke_after_J}};
              j["message"] = fp.message;
              std::cout << io::json_text(j) << "\n";
            } else {
              std::cout << fmt::format("{} [{} / {} reference / uncertainty {}], warm-up {} steps ({})\n", sc.name,
                                       sc.controllers.front().name, to_string(sc.reference), sc.uncertainty_preset,
                                       warm.steps.size(), to_string(warm.status));
              std::cout << fmt::format("Newton: {} after {} iteration(s), |P(z*) - z*| = {:.3e}{}\n",
                                       fp.converged ? "converged" : "NOT converged", fp.iterations, fp.residual,
                                       fp.message.empty() ? "" : " (" + fp.message + ")");
              std::cout << "fixed point z* = (q1..q4, dq0..dq4) post-impact:\n ";
              for (int i = 0; i < 9; ++i) std::cout << fmt::format(" {:.6f}", fp.z[i]);
              std::cout << fmt::format(
                  "\nperiodic step: T = {:.5f} s, L = {:.5f} m, v = {:.5f} m/s, impulse = ({:.4f}, "
                  "{:.4f}) N s, energy lost {:.4f} J\n",
                  fp.step.duration_s, fp.step.length_m, fp.step.speed_mps, fp.step.impulse[0], fp.step.impulse[1],
                  fp.step.ke_before_J - fp.step.ke_after_J);
              std::cout << "eigenvalues of dP/dz:\n";
              for (int i = 0; i < 9; ++i)
                std::cout << fmt::format("  {:+.6e} {:+.6e}i   |{:.6e}|\n", fp.eigenvalues[i].real(),
                                         fp.eigenvalues[i].imag(), std::abs(fp.eigenvalues[i]));
              std::cout << fmt::format("|lambda|max = {:.6f}: {}\n", fp.spectral_radius,
                                       fp.stable() ? "STABLE limit cycle" : "not stable");
            }
            return fp.stable() ? kExitOk : kExitRunFailed;
          }};
}

}  // namespace biped::cli
