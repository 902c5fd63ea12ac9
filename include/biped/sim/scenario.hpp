#pragma once
// A whole single-support experiment as plain data: the nominal robot, the true
// plant's uncertainty, the reference gait, the initial state, the controllers
// and the simulation options. `Scenario::paper()` is the paper's experiment;
// scenario files (io/scenario_yaml) map onto this struct key for key.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "biped/control/ctc.hpp"
#include "biped/control/hybrid_smc.hpp"
#include "biped/control/registry.hpp"
#include "biped/gait/clock_gait.hpp"
#include "biped/plant/uncertainty.hpp"
#include "biped/sim/closed_loop.hpp"
#include "biped/sim/metrics.hpp"

namespace biped {

struct Scenario {
  std::string name = "paper";
  std::string description;
  ModelParams model = ModelParams::paper();
  UncertaintyLaw uncertainty = UncertaintyLaw::paper();
  GaitParams gait{};
  // Added to the reference's start: q(0) = q_d(0) + q_offset, dq(0) = dq_d(0) + dq_offset.
  Vec5 initial_q_offset = Vec5::Zero();
  Vec5 initial_dq_offset = Vec5::Zero();
  SimOptions sim{};  // includes torque limits and the contact model
  // Repeated-step learning: run the step this many times, each from t = 0 and the
  // same initial state (the disturbance, the torso-mass law and the ankle restart
  // too), each controller keeping its adaptive state (integral of e, WNN weights,
  // E_hat) from one repetition to the next: a repetitive-learning protocol, not
  // walking (no impacts, no continuous clock). 1 = the paper's single step.
  int trials = 1;
  std::vector<ControllerSpec> controllers;

  // The paper's experiment: CTC, classical SMC and the hybrid WNN-SMC on the
  // paper's uncertain plant, one 0.6 s step, continuous mode, h = 1 ms.
  static Scenario paper();

  // Every problem (empty when valid), each "path: message, got value".
  std::vector<std::string> problems() const;
};

struct ControllerRun {
  ControllerSpec spec;
  RunResult result;                       // the last trial
  RunMetrics metrics;                     // of the last trial
  std::vector<RunMetrics> trial_metrics;  // one per trial, in order (size trials)
};

struct ScenarioResult {
  std::string scenario;
  SimMode mode = SimMode::Continuous;
  std::vector<ControllerRun> runs;
  double wall_time_s = 0.0;
  bool all_completed() const;
};

// The reference table of the last scenario run with it, reused by the next
// run_scenario call whose gait, nominal model, step, duration and mode are the
// same (Monte Carlo samples that randomise the true plant, the initial state or
// the gains): one per thread, not shared between threads.
class ReferenceCache {
 public:
  const ReferenceTable& table_for(const Scenario& sc, const ClockGait& gait);
  int builds() const { return builds_; }  // tables built so far (for tests)

 private:
  GaitParams gait_{};    // what table_ was sampled from (its step, length and
  ModelParams model_{};  // midpoints are the table's own)
  std::unique_ptr<ReferenceTable> table_;
  int builds_ = 0;
};

// Builds the plant, reference and controllers and runs each controller on the
// same plant (and the same reference table). Throws std::invalid_argument
// listing every problem when invalid.
ScenarioResult run_scenario(const Scenario& sc, ReferenceCache* cache = nullptr);

}  // namespace biped
