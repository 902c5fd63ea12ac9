#include "biped/sim/scenario.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <set>
#include <stdexcept>

namespace biped {

Scenario Scenario::paper() {
  Scenario s;
  s.name = "paper";
  s.description = "Kim et al.: CTC vs classical SMC vs hybrid WNN-SMC, paper's uncertainty, one step";
  s.uncertainty = UncertaintyLaw::paper(s.gait.period_s);
  s.sim.duration_s = s.gait.period_s;
  s.controllers = {ControllerSpec::make("ctc", "ctc", CtcParams{}),
                   ControllerSpec::make("smc", "smc", SmcParams::classical()),
                   ControllerSpec::make("hybrid_smc", "hybrid_smc", SmcParams::paper_hybrid())};
  return s;
}

std::vector<std::string> Scenario::problems() const {
  std::vector<std::string> out;
  auto add = [&](std::vector<std::string> v) { out.insert(out.end(), v.begin(), v.end()); };
  add(model.problems("model."));
  add(uncertainty.problems("uncertainty."));
  add(gait.problems("gait."));
  add(sim.problems("sim."));
  for (std::size_t i = 0; i < sim.pushes.size(); ++i)  // a single step has no steps to count
    if (sim.pushes[i].step >= 0 || sim.pushes[i].phase >= 0.0)
      add({fmt::format("environment.pushes[{}].step: walking only (single support: start_s is the time)", i)});
  if (out.empty()) {
    // Reachability of the gait and validity of the true robot need valid numbers first.
    try {
      ClockGait g(gait, model);
    } catch (const std::exception& e) {
      out.push_back(e.what());
    }
    try {
      TruePlant p(model, uncertainty);
    } catch (const std::exception& e) {
      out.push_back(e.what());
    }
  }
  if (!initial_q_offset.allFinite()) out.push_back("initial.q_offset: must be finite");
  if (!initial_dq_offset.allFinite()) out.push_back("initial.dq_offset: must be finite");
  if (trials < 1 || trials > 100000) out.push_back(fmt::format("trials: must lie in 1..100000, got {}", trials));
  if (controllers.empty()) out.push_back("controllers: at least one controller is required");
  std::set<std::string> names;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const auto& c = controllers[i];
    const std::string path = fmt::format("controllers[{}].", i);
    if (c.name.empty())
      out.push_back(path + "name: must not be empty");
    else if (!names.insert(c.name).second)
      out.push_back(fmt::format("{}name: duplicate name '{}'", path, c.name));
    const ControllerType* type = find_controller_type(c.kind);
    if (!type)
      out.push_back(fmt::format("{}kind: unknown controller kind '{}'", path, c.kind));
    else
      add(c.problems(path + type->params_key + "."));
  }
  return out;
}

bool ScenarioResult::all_completed() const {
  for (const auto& r : runs)
    if (!r.result.ok()) return false;
  return true;
}

const ReferenceTable& ReferenceCache::table_for(const Scenario& sc, const ClockGait& gait) {
  const auto steps = static_cast<std::size_t>(std::llround(sc.sim.duration_s / sc.sim.dt_s));
  const bool midpoints = sc.sim.mode == SimMode::Continuous;
  if (!table_ || !(gait_ == sc.gait) || !(model_ == sc.model) || table_->dt_s() != sc.sim.dt_s ||
      table_->steps() != steps || table_->has_midpoints() != midpoints) {
    table_ = std::make_unique<ReferenceTable>(gait, sc.sim.dt_s, steps, midpoints);
    gait_ = sc.gait;
    model_ = sc.model;
    ++builds_;
  }
  return *table_;
}

ScenarioResult run_scenario(const Scenario& sc, ReferenceCache* cache) {
  const auto pr = sc.problems();
  if (!pr.empty()) {
    std::string msg =
        fmt::format("scenario '{}' is invalid ({} problem{}):", sc.name, pr.size(), pr.size() == 1 ? "" : "s");
    for (const auto& p : pr) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Model nominal(sc.model);
  const TruePlant plant(sc.model, sc.uncertainty);
  const ClockGait gait(sc.gait, sc.model);
  InitialState x0 = initial_state_on_reference(gait);
  x0.q += sc.initial_q_offset;
  x0.dq += sc.initial_dq_offset;
  ReferenceCache local;
  const ReferenceTable& table = (cache ? *cache : local).table_for(sc, gait);
  ScenarioResult out;
  out.scenario = sc.name;
  out.mode = sc.sim.mode;
  for (const auto& spec : sc.controllers) {
    const auto ctrl = spec.build();
    ControllerRun run{spec, {}, {}, {}};
    std::vector<double> warm;
    for (int k = 0; k < sc.trials; ++k) {
      ClosedLoopSetup setup{&nominal, &plant, &gait, ctrl.get(), warm, &table};
      run.result = simulate(setup, x0, sc.sim);
      run.metrics = run.result.metrics;  // accumulated at every step, whatever was recorded
      run.trial_metrics.push_back(run.metrics);
      if (!run.result.ok()) break;
      warm = run.result.final_controller_state;
    }
    out.runs.push_back(std::move(run));
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace biped
