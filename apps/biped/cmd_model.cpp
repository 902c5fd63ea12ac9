// `biped model`: the dynamics at one state, as JSON.
#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "biped/io/json_util.hpp"
#include "biped/model/relative.hpp"
#include "biped/plant/true_plant.hpp"
#include "biped/scenario/scenario_yaml.hpp"
#include "biped/io/output.hpp"
#include "commands.hpp"

namespace biped::cli {

Command register_model(CLI::App& root) {
  auto* app =
      root.add_subcommand("model", "Print H, B, G (absolute and relative), hip, swing foot and energy at a state");
  struct Opts {
    std::string theta, dtheta = "0,0,0,0,0", plant = "nominal", model = "paper";
    std::vector<std::string> sets;
    double t = 0.0;
  };
  auto opts = std::make_shared<Opts>();
  app->add_option("--theta", opts->theta, "absolute angles theta1..theta5 (rad), comma-separated")->required();
  app->add_option("--dtheta", opts->dtheta, "absolute angular velocities (rad/s), comma-separated");
  app->add_option("--model", opts->model,
                  "the robot, as a scenario's `model:` names it: paper (Table 1), rabbit (Chevallereau et al. 2003) "
                  "or rabbit_book (Westervelt et al. 2007 / FROST); docs/MODEL.md §1")
      ->check(CLI::IsMember(ModelParams::preset_names()));
  app->add_option("--set", opts->sets,
                  "change the robot: model.<key>=value, as `biped run --set` (e.g. --set "
                  "model.rotor.inertia_kgm2=3.32e-4 --set model.rotor.gear_ratio=50; repeatable)");
  app->add_option("--plant", opts->plant, "nominal (the robot above) or true (the paper's uncertain plant on it)")
      ->check(CLI::IsMember({"nominal", "true"}));
  app->add_option("--t", opts->t, "time (s), for the true plant's time-varying torso mass");
  return {
      app, [opts]() {
        const auto th = parse_doubles("--theta", opts->theta, 5);
        const auto dth = parse_doubles("--dtheta", opts->dtheta, 5);
        // The torso law's phase 2 pi t / P must stay finite and exact enough to mean a time.
        if (!(std::abs(opts->t) <= 1e9))
          throw std::invalid_argument(fmt::format("--t: must lie in [-1e9, 1e9] s, got {}", opts->t));
        const Vec5 theta = Eigen::Map<const Vec5>(th.data());
        const Vec5 dtheta = Eigen::Map<const Vec5>(dth.data());
        // The scenario loader's `model:` reader and --set (io::model_from_yaml): its keys, checks and messages.
        const ModelParams nominal = io::model_from_yaml(YAML::Node(opts->model), opts->sets, "biped model");
        const Model model =
            opts->plant == "true" ? TruePlant(nominal, UncertaintyLaw::paper()).model_at(opts->t) : Model(nominal);
        const Dynamics d = model.dynamics(theta, dtheta);
        RelativeDynamics r;
        to_relative(d, r);
        const double kinetic = model.kinetic_energy(theta, dtheta);
        // Velocities near sqrt(DBL_MAX) overflow B and the energy: say so rather than print nulls.
        if (!d.B.allFinite() || !std::isfinite(kinetic))
          throw std::invalid_argument(fmt::format(
              "--dtheta: the velocity terms overflow (B or the kinetic energy is not finite) at '{}'", opts->dtheta));
        nlohmann::ordered_json j;
        j["plant"] = opts->plant;
        j["t"] = opts->t;
        j["theta"] = io::to_json_vector(theta);
        j["dtheta"] = io::to_json_vector(dtheta);
        j["H"] = io::to_json_rows(d.H);
        j["B"] = io::to_json_vector(d.B);
        j["G"] = io::to_json_vector(d.G);
        j["relative"] = {{"q", io::to_json_vector(to_relative(theta))},
                         {"dq", io::to_json_vector(to_relative(dtheta))},
                         {"H", io::to_json_rows(r.H)},
                         {"B", io::to_json_vector(r.B)},
                         {"G", io::to_json_vector(r.G)}};
        j["hip"] = io::to_json_vector(model.position(Point::Hip, theta));
        j["swing_foot"] = io::to_json_vector(model.position(Point::SwingFoot, theta));
        j["energy"] = {{"kinetic", kinetic}, {"potential", model.potential_energy(theta)}};
        std::cout << io::json_text(j) << "\n";
        return kExitOk;
      }};
}

}  // namespace biped::cli
